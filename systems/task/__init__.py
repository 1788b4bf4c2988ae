"""The cleaning task: states, actions and rules, the messages on the ports, keyed randomness.

Cores: ``task_model`` (the 46-state task), ``counter_rng`` (random numbers keyed by seed, run and
step), ``messages`` (the typed port messages), ``symbolic_robot`` (actions by table look-up).
Systems: ``symbolic_table.SymbolicTable`` wraps ``symbolic_robot``: the robot without physics;
``message_vectors.ObservationToVector``: the observation as a vector port (for ``LogVectorOutput``).
"""
