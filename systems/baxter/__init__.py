"""The physical robot: a simulated Baxter arm that carries out the learner's actions.

``skill_executor`` (the skill state machine: command in, arm commands, suction and the
observation out), ``skills`` (each action's steps), ``arm_planner`` (IK goals, OMPL paths),
``differential_ik`` (tip poses to joint commands, in the loop), ``suction_cup`` (the vacuum cup:
seal, hold by the plant's weld, let go above vacuum x lip area), ``dirt_wiper`` (dirt on the
zones, wiped under the sponge's contact patch while it presses and slips),
``task_state_estimator`` (the scene read back into the symbolic state the
learner sees), ``tip_command`` (the executor's pose message), ``free_body`` (an object's
pose and velocity read from the plant's state), ``vector_math`` (plain-numpy rotation and
cross-product helpers for the per-step code), ``baxter_face`` (the eyes and status line on the
robot's display, in Meshcat).
"""
