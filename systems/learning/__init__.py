"""The learner and its teacher (the paper's control module and artificial trainer).

Cores -> systems: ``sarsa`` (the learner's protocol) and ``learning_rules`` (SARSA, the paper's
Algorithm 1, Q-learning, expected SARSA, or a rule of one's own) -> ``learner.Learner``;
``advise`` -> ``teacher.Teacher`` (the advise teacher, L and C); ``policy_driver.PolicyDriver``
(a fixed policy in the learner's place).
"""
