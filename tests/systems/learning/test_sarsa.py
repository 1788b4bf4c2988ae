"""SARSA as Algorithm 1: choices among afforded actions, advice, the update rules."""

import numpy as np
import pytest

from apprentice.systems.learning.learning_rules import epsilon_greedy
from apprentice.systems.learning.sarsa import SarsaParameters, SarsaState, sarsa_decide
from apprentice.systems.task import task_model as task
from apprentice.systems.task.counter_rng import run_keys
from apprentice.systems.task.messages import (
    NO_ACTION,
    RESET,
    AffordanceMask,
    HeardInstruction,
    Observation,
)

TRUE_AFFORDANCES = task.TRANSITIONS


def observe(state, step, reward=0.0, terminated=False):
    n = len(state)
    return Observation(
        state=np.asarray(state),
        reward=np.full(n, reward),
        terminated=np.full(n, terminated),
        succeeded=np.ones(n, bool),
        step=np.asarray(step),
    )


def affordances(state):
    nxt = TRUE_AFFORDANCES[np.asarray(state)]
    return AffordanceMask(afforded=nxt >= 0, predicted_next=nxt)


def heard(action, step, correct=True):
    n = len(action)
    return HeardInstruction(
        action=np.asarray(action),
        confidence=np.ones(n),
        failure=np.zeros(n, np.int64),
        correct=np.full(n, correct),
        step=np.asarray(step),
    )


def test_choices_are_always_afforded_and_explore_at_rate_epsilon():
    runs = 4000
    keys = run_keys(0, "t", range(runs))
    state = np.full(runs, task.START)
    q = np.zeros((runs, 8))
    q[:, task.GET_SPONGE] = 1.0  # the greedy choice at START
    chosen = epsilon_greedy(q, affordances(state).afforded, keys, np.zeros(runs), 0.2)
    assert task.AFFORDED[task.START, chosen].all()
    # START affords get sponge, go left, go right: exploration picks each with 0.2 / 3.
    other = np.mean(chosen != task.GET_SPONGE)
    assert other == pytest.approx(0.2 * 2 / 3, abs=0.02)


def test_greedy_ties_are_broken_at_random():
    runs = 3000
    keys = run_keys(1, "t", range(runs))
    chosen = epsilon_greedy(
        np.zeros((runs, 8)),
        affordances(np.full(runs, task.START)).afforded,
        keys,
        np.zeros(runs),
        0.0,
    )
    counts = np.bincount(chosen, minlength=8)
    assert set(np.flatnonzero(counts)) == {task.GET_SPONGE, task.GO_LEFT, task.GO_RIGHT}
    assert counts.min(initial=runs, where=counts > 0) > runs / 3 - 150


def test_episode_start_update_and_terminal_update():
    params = SarsaParameters(alpha=0.5, gamma=0.9, epsilon=0.0, episodes=2)
    learner = SarsaState.initial(run_keys(0, "t", [0]), params.episodes)
    # Episode start: a_0 chosen, no update, teacher ignored.
    sarsa_decide(
        learner,
        params,
        observe([task.START], [0]),
        affordances([task.START]),
        heard([task.GO_RIGHT], [0]),
    )
    assert learner.in_episode[0] and learner.q.sum() == 0.0 and learner.advice_heard[0] == 0
    s0, a0 = learner.state[0], learner.action[0]
    # A continuing step: Q(s0,a0) += alpha (0 + gamma Q(s1,a1) - Q(s0,a0)) = 0 with Q = 0.
    s1 = int(task.TRANSITIONS[s0, a0])
    learner.q[0, s1, :] = 2.0
    sarsa_decide(learner, params, observe([s1], [1]), affordances([s1]), heard([NO_ACTION], [1]))
    a1 = learner.action[0]
    assert learner.q[0, s0, a0] == pytest.approx(0.5 * 0.9 * 2.0)
    # A terminal observation: Q(s1,a1) += alpha (r - Q(s1,a1)), then a reset is commanded.
    sarsa_decide(
        learner,
        params,
        observe([task.FINAL], [2], reward=1.0, terminated=True),
        affordances([task.FINAL]),
        heard([NO_ACTION], [2]),
    )
    assert learner.q[0, s1, a1] == pytest.approx(2.0 + 0.5 * (1.0 - 2.0))
    assert learner.command_action[0] == RESET and not learner.in_episode[0]
    assert learner.episode[0] == 1 and learner.episode_actions[0, 0] == 2
    assert learner.episode_rewards[0, 0] == 1.0


def test_heard_advice_replaces_the_choice_only_when_afforded():
    params = SarsaParameters(epsilon=0.0, episodes=1)
    state = task.STATES.index(task.TaskState("home", "sponge", "left", "both dirty"))
    for advice, expect_follow in ((task.GO_RIGHT, True), (task.GET_CUP, False)):
        learner = SarsaState.initial(run_keys(0, "t", [0]), 1)
        learner.in_episode[:] = True
        learner.state[:], learner.action[:] = task.START, task.GET_SPONGE
        sarsa_decide(
            learner, params, observe([state], [5]), affordances([state]), heard([advice], [5])
        )
        assert learner.advice_heard[0] == 1
        assert learner.advice_followed[0] == int(expect_follow)
        assert (learner.action[0] == advice) == expect_follow
        assert task.AFFORDED[state, learner.action[0]]


def test_advice_about_an_older_observation_is_ignored():
    params = SarsaParameters(epsilon=0.0, episodes=1)
    learner = SarsaState.initial(run_keys(0, "t", [0]), 1)
    learner.in_episode[:] = True
    sarsa_decide(
        learner,
        params,
        observe([task.START], [5]),
        affordances([task.START]),
        heard([task.GO_LEFT], [4]),
    )
    assert learner.advice_heard[0] == 0


def test_truncation_resets_without_a_terminal_update():
    params = SarsaParameters(episodes=1, max_actions=13)
    learner = SarsaState.initial(run_keys(0, "t", [0]), 1)
    learner.in_episode[:] = True
    learner.actions_in_episode[:] = 13
    sarsa_decide(
        learner,
        params,
        observe([task.START], [20]),
        affordances([task.START]),
        heard([NO_ACTION], [20]),
    )
    assert learner.command_action[0] == RESET and learner.q.sum() == 0.0
    assert learner.episode_actions[0, 0] == 13 and learner.episode_rewards[0, 0] == 0.0
    assert learner.done[0]


def test_stale_observations_and_finished_runs_are_not_acted_on():
    params = SarsaParameters(episodes=1)
    learner = SarsaState.initial(run_keys(0, "t", [0, 1]), 1)
    sarsa_decide(
        learner, params, observe([0, 0], [0, 0]), affordances([0, 0]), heard([-1, -1], [0, 0])
    )
    sequence = learner.command_sequence.copy()
    acted = sarsa_decide(
        learner, params, observe([0, 0], [0, 0]), affordances([0, 0]), heard([-1, -1], [0, 0])
    )
    assert acted.size == 0 and np.array_equal(sequence, learner.command_sequence)


def _walk(learner, params, steps):
    """Drive ``learner`` through ``steps`` fresh observations of the start state."""
    state = np.full(len(learner.keys), task.START)
    for step in range(steps):
        sarsa_decide(
            learner,
            params,
            observe(state, np.full(len(state), step)),
            affordances(state),
            heard(np.full(len(state), -1), np.zeros(len(state))),
        )


@pytest.mark.parametrize("built", ["initial", "field by field"])
def test_a_copy_and_its_original_never_see_each_others_writes(built):
    import copy

    params = SarsaParameters(episodes=3)
    learner = SarsaState.initial(run_keys(0, "t", range(3)), 3)
    if built == "field by field":  # no counter block: make_writable copies every field
        learner = SarsaState(
            **{name: getattr(learner, name).copy() for name in learner.__dataclass_fields__}
        )
    _walk(learner, params, 2)
    twin = copy.deepcopy(learner)
    frozen = {name: getattr(learner, name).copy() for name in learner.__dataclass_fields__}
    _walk(twin, params, 4)  # writes to the copy leave the original alone ...
    for name, value in frozen.items():
        assert np.array_equal(getattr(learner, name), value), name
    again = copy.deepcopy(learner)
    _walk(learner, params, 4)  # ... and writes to the original leave a copy alone
    assert np.array_equal(again.command_sequence, frozen["command_sequence"])
    assert np.array_equal(learner.command_sequence, twin.command_sequence)
    assert np.array_equal(learner.q, twin.q)
