"""The learning rules: each one's V(s'), a rule of one's own through the config, and each rule
through the Diagram equal to the plain reference loop."""

import numpy as np
import pytest

from apprentice.systems.errors import ParameterError
from apprentice.systems.learning.learning_rules import (
    LEARNING_RULES,
    ExpectedSarsa,
    LearningRule,
    MakeLearningRule,
    QLearning,
    Sarsa,
    register_learning_rule,
)
from apprentice.systems.learning.sarsa import SarsaParameters

Q_NEXT = np.array([[1.0, 5.0, 3.0, 3.0, 0.0, 0.0, 0.0, 9.0], [2.0, 2.0, 0, 0, 0, 0, 0, 0]])
AFFORDED = np.zeros((2, 8), bool)
AFFORDED[0, [0, 2, 3]] = True  # the best afforded are 2 and 3 (5 and 9 are not afforded)
AFFORDED[1, [0, 1]] = True  # a tie: both best
PARAMS = SarsaParameters(epsilon=0.3)


def test_sarsa_bootstraps_on_the_next_action_q_learning_on_the_best_afforded():
    assert Sarsa().next_value(Q_NEXT, AFFORDED, np.array([2, 0]), PARAMS).tolist() == [3.0, 2.0]
    assert QLearning().next_value(Q_NEXT, AFFORDED, np.array([0, 0]), PARAMS).tolist() == [3, 2]


def test_expected_sarsa_is_the_epsilon_greedy_mean_over_afforded_actions():
    value = ExpectedSarsa().next_value(Q_NEXT, AFFORDED, np.array([0, 0]), PARAMS)
    # Row 0: epsilon / 3 on each of 1, 3, 3 and (1 - epsilon) / 2 on each best (3, 3).
    assert value[0] == pytest.approx(0.3 / 3 * (1 + 3 + 3) + 0.7 * 3)
    assert value[1] == pytest.approx(2.0)


def test_nothing_afforded_gives_zero():
    none = np.zeros((2, 8), bool)
    for rule in (QLearning(), ExpectedSarsa()):
        assert rule.next_value(Q_NEXT, none, np.array([-1, -1]), PARAMS).tolist() == [0, 0]


def test_an_unknown_rule_is_refused_by_name():
    with pytest.raises(ParameterError, match="'dqn'.*sarsa, q_learning, expected_sarsa"):
        MakeLearningRule("dqn")
    with pytest.raises(ParameterError, match="not a LearningRule"):
        register_learning_rule("bad", dict)


def test_the_config_names_the_rule_and_refuses_an_unknown_one():
    from apprentice.diagrams.config import ConfigError, load_config

    assert load_config().learner.algorithm == "sarsa"
    with pytest.raises(ConfigError, match="learner.algorithm = 'dqn'"):
        load_config(overrides=["learner.algorithm=dqn"])


class Pessimist(LearningRule):
    """A rule of one's own: bootstraps on the worst afforded action."""

    def next_value(self, q_next, afforded, next_action, params):
        worst = np.where(afforded, q_next, np.inf).min(axis=1)
        return np.where(np.isfinite(worst), worst, 0.0)


@pytest.fixture
def pessimist():
    register_learning_rule("pessimist", Pessimist)
    yield
    del LEARNING_RULES["pessimist"]


@pytest.mark.parametrize("algorithm", ["sarsa", "q_learning", "expected_sarsa", "pessimist"])
def test_each_rule_through_the_diagram_equals_the_reference_loop(algorithm, pessimist):
    from apprentice.diagrams.cleaning_diagram import MakeCleaningDiagram, SimulateUntilDone
    from apprentice.diagrams.config import load_config
    from apprentice.reference_loop import RunReferenceLoop

    config = load_config(
        overrides=["episodes=6", "hearing.mode=channel", f"learner.algorithm={algorithm}"]
    )
    cleaning = MakeCleaningDiagram(config, "irl_pro1_1m", range(3))
    assert type(cleaning.learner.rule) is LEARNING_RULES[algorithm]
    diagram = SimulateUntilDone(cleaning)
    reference = RunReferenceLoop(config, "irl_pro1_1m", range(3))
    assert np.array_equal(diagram.q, reference.q)
    assert np.array_equal(diagram.episode_actions, reference.episode_actions)


def test_the_rules_learn_differently_from_the_same_random_numbers():
    from apprentice.diagrams.cleaning_diagram import MakeCleaningDiagram, SimulateUntilDone
    from apprentice.diagrams.config import load_config

    q = {}
    for algorithm in ("sarsa", "q_learning", "expected_sarsa"):
        config = load_config(
            overrides=["episodes=10", "hearing.mode=channel", f"learner.algorithm={algorithm}"]
        )
        q[algorithm] = SimulateUntilDone(MakeCleaningDiagram(config, "rl", range(3))).q
    assert not np.array_equal(q["sarsa"], q["q_learning"])
    assert not np.array_equal(q["q_learning"], q["expected_sarsa"])
    assert not np.array_equal(q["sarsa"], q["expected_sarsa"])
