"""The physical robot: a simulated Baxter arm that carries out the learner's actions.

``arm_planner`` (IK goals, OMPL paths, differential-IK strokes), ``action_executor``
(actions to motions), ``joint_trajectory_source``, ``dirt_wiper`` (dirt on the zones),
``task_state_estimator`` (the scene read back into the symbolic state the learner sees).
"""
