"""The learner and its teacher (the paper's control module and artificial trainer).

Cores -> systems: ``sarsa`` -> ``learner.Learner`` (SARSA over afforded actions, Algorithm 1);
``advise`` -> ``teacher.Teacher`` (the advise teacher, L and C); ``policy_driver.PolicyDriver``
(a fixed policy in the learner's place).
"""
