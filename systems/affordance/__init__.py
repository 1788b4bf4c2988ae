"""Situated affordances: the networks that tell the learner which actions a state affords.

Cores: ``dmlp`` (the paper's network, Levenberg-Marquardt), ``onehot`` (our factored
classifier), ``common`` (the 368 pairs and the predictor interface), ``models`` (the
predictors by name and their shipped weights). System: ``predictor.AffordancePredictor``.
Training tools (not used by a Diagram): ``training``.
"""
