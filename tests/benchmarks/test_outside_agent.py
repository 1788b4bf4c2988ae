"""``benchmarks/outside_agent.py``'s tabular SARSA, an agent that knows only the Gymnasium env:
it follows the heard advice, learns, and counts the steps to the 13-action optimum."""

import sys
from pathlib import Path

import numpy as np

from apprentice.systems.task import task_model

sys.path.insert(0, str(Path(__file__).resolve().parents[2] / "benchmarks"))
from outside_agent import OPTIMUM, greedy_length, make_env, run_sarsa  # noqa: E402


def test_with_a_teacher_who_always_speaks_every_action_after_the_first_is_optimal():
    env = make_env({"teacher": {"L": 1.0, "C": 1.0}, "hearing": "perfect"})
    for run in range(3):
        lengths, to_optimum = run_sarsa(env, run, episodes=4)
        # The first action is the agent's own (Algorithm 1 takes no advice for it); from then
        # on it follows the teacher: the episode is one action plus a shortest path.
        shortest_after_first = (
            1
            + task_model.DISTANCE_TO_FINAL[
                task_model.TRANSITIONS[task_model.START][task_model.AFFORDED[task_model.START]]
            ]
        )
        assert set(lengths) <= set(shortest_after_first.tolist())
        assert OPTIMUM in shortest_after_first


def test_without_a_teacher_sarsa_learns_and_its_steps_to_the_optimum_are_counted():
    env = make_env({})
    lengths, to_optimum = run_sarsa(env, 0, episodes=60)
    assert np.mean(lengths[-10:]) < np.mean(lengths[:10])
    assert to_optimum is None or OPTIMUM <= to_optimum <= sum(lengths)


def test_greedy_length_follows_the_argmax_of_afforded_actions():
    q = np.zeros((task_model.NUM_STATES, task_model.NUM_ACTIONS))
    assert greedy_length(q, limit=30) == 30  # all ties: the lowest action, which loops
    q[task_model.OPTIMAL_ACTIONS] = 1.0
    assert greedy_length(q) == OPTIMUM
