"""Learning rules: the small plain-Python cores a learner's protocol calls to choose and to learn.

The protocol (``sarsa.decide_fresh``) is the same for every rule. A rule decides two things,
vectorised over the runs that have a fresh observation: ``choose``, the learner's own choice a'
among the afforded actions (epsilon-greedy by default; heard advice then replaces it, for every
rule), and ``next_value``, the V(s') the one-step update Q(s, a) += alpha (r + gamma V(s') -
Q(s, a)) bootstraps on (V = 0 at a terminal observation, whatever the rule). The rules here are
``Sarsa`` (the paper's Algorithm 1), ``QLearning`` and ``ExpectedSarsa``.

A rule of your own subclasses ``LearningRule``, registered with ``register_learning_rule`` so
that ``learner.algorithm`` can name it, or is given to ``Learner(rule=...)``; it must be a pure
function of its arguments and draw its random numbers from ``counter_rng`` with the run keys and
observation steps it is given. Each rule's V(s') and the contract in full:
docs/learning_rules.md.
"""

from __future__ import annotations

import numpy as np

from apprentice.systems.errors import ParameterError
from apprentice.systems.task import counter_rng

# Streams of counter_rng used by the learner at each observation step.
STREAM_EXPLORE = 0
STREAM_RANDOM_ACTION = 1
STREAM_TIE_BREAK = 2


def epsilon_greedy(
    q_rows: np.ndarray, afforded: np.ndarray, keys: np.ndarray, steps: np.ndarray, epsilon: float
) -> np.ndarray:
    """One epsilon-greedy choice per run among its afforded actions.

    ``q_rows`` (n, 8) are the Q-values of each run's current state, ``afforded`` (n, 8) the
    predicted affordances. With probability epsilon a uniformly random afforded action, else a
    greedy one, ties broken uniformly at random. A run with no afforded action gets -1.
    """
    u_explore, u_random, u_tie = counter_rng.uniform_streams(
        keys, steps, (STREAM_EXPLORE, STREAM_RANDOM_ACTION, STREAM_TIE_BREAK)
    )
    explore = u_explore < epsilon
    random_pick = counter_rng.choose_among(afforded, u_random)
    masked = np.where(afforded, q_rows, -np.inf)
    best = afforded & (masked == masked.max(axis=1, keepdims=True))
    greedy_pick = counter_rng.choose_among(best, u_tie)
    return np.where(explore, random_pick, greedy_pick)


class LearningRule:
    """The base of every learning rule (see the module docstring for the protocol around it).

    Arguments, for the n runs with a fresh observation: ``q_next`` (n, 8) the Q-values of their
    next state s', ``afforded`` (n, 8) bool the actions predicted afforded in s', ``params``
    the learner's ``SarsaParameters`` (alpha, gamma, epsilon, ...).
    """

    name = ""
    """The name ``learner.algorithm`` gives the rule (set by ``register_learning_rule``)."""

    def choose(
        self,
        q_next: np.ndarray,
        afforded: np.ndarray,
        keys: np.ndarray,
        steps: np.ndarray,
        params,
    ) -> np.ndarray:
        """(n,) the learner's own next action a' per run (-1 where nothing is afforded);
        ``keys`` and ``steps`` key the random numbers (``counter_rng``). Epsilon-greedy."""
        return epsilon_greedy(q_next, afforded, keys, steps, params.epsilon)

    def next_value(
        self, q_next: np.ndarray, afforded: np.ndarray, next_action: np.ndarray, params
    ) -> np.ndarray:
        """(n,) V(s'), the value the update bootstraps on; ``next_action`` is the action the
        learner takes next (its choice, or the heard advice it follows; -1: none afforded).
        Only the runs continuing their episode use it."""
        raise NotImplementedError(f"{type(self).__name__} must define next_value")


class Sarsa(LearningRule):
    """SARSA (the paper's Algorithm 1): V(s') = Q(s', a'), the next action actually taken."""

    def next_value(self, q_next, afforded, next_action, params):
        return q_next[np.arange(len(q_next)), np.maximum(next_action, 0)]


class QLearning(LearningRule):
    """Q-learning: V(s') = the largest Q(s', a) over the afforded actions (0 if none)."""

    def next_value(self, q_next, afforded, next_action, params):
        best = np.where(afforded, q_next, -np.inf).max(axis=1)
        return np.where(np.isfinite(best), best, 0.0)


class ExpectedSarsa(LearningRule):
    """Expected SARSA: V(s') = the expected Q(s', .) under the epsilon-greedy policy over the
    afforded actions (epsilon shared evenly among them, 1 - epsilon among the best)."""

    def next_value(self, q_next, afforded, next_action, params):
        masked = np.where(afforded, q_next, -np.inf)
        best = afforded & (masked == masked.max(axis=1, keepdims=True))
        n_afforded = np.maximum(afforded.sum(axis=1, keepdims=True), 1)
        n_best = np.maximum(best.sum(axis=1, keepdims=True), 1)
        policy = params.epsilon * afforded / n_afforded + (1.0 - params.epsilon) * best / n_best
        return (policy * np.where(afforded, q_next, 0.0)).sum(axis=1)


LEARNING_RULES: dict[str, type[LearningRule]] = {}
"""The rules ``learner.algorithm`` can name, by name."""


def register_learning_rule(name: str, rule: type[LearningRule]) -> None:
    """Make ``rule`` (a ``LearningRule`` subclass) available as ``learner.algorithm: name``.

    A rule registered in the process that runs the experiment is seen by ``reproduce`` and by
    sweeps on the local pool (its workers are forked); register it again in Ray's workers.
    """
    if not (isinstance(rule, type) and issubclass(rule, LearningRule)):
        raise ParameterError(f"learning rule {name!r}: {rule!r} is not a LearningRule subclass")
    if not name or not name.replace("_", "").isalnum():
        raise ParameterError(f"learning rule name {name!r} must be letters, digits and '_'")
    rule.name = name
    LEARNING_RULES[name] = rule


def MakeLearningRule(name: str) -> LearningRule:
    """A new instance of the rule registered as ``name``, or a ParameterError listing them."""
    try:
        return LEARNING_RULES[name]()
    except KeyError:
        known = ", ".join(LEARNING_RULES)
        raise ParameterError(
            f"unknown learning rule {name!r}; the rules are: {known} "
            f"(add your own with register_learning_rule)"
        ) from None


register_learning_rule("sarsa", Sarsa)
register_learning_rule("q_learning", QLearning)
register_learning_rule("expected_sarsa", ExpectedSarsa)
