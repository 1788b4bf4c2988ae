"""docs/ARCHITECTURE.md "Event timing": with the symbolic robot, the learner's half-period
offset changes only simulated time. Moved to the robot's instant (offset 0), each system reads
the other's output from before that instant, so every action takes two periods instead of one;
the learner still acts once on each fresh observation and the table once on each fresh
command, so episodes, Q-tables and advice are the same."""

import dataclasses

import numpy as np
import pytest

from apprentice.diagrams import cleaning_diagram
from apprentice.diagrams.config import load_config
from apprentice.systems.learning.learner import Learner


def _learn(cleaning):
    """(learner state, simulated time at the end) of one Diagram run to the end."""
    times = [0.0]
    state = cleaning_diagram.SimulateUntilDone(
        cleaning, on_step=lambda context: times.append(context.get_time())
    )
    return state, times[-1]


@pytest.mark.parametrize("setup", ["rl", "irl_pro1_1m"])
def test_updates_at_the_same_instant_change_only_simulated_time(monkeypatch, setup):
    config = load_config(overrides=["episodes=8", "seed=3", "hearing.mode=channel"])
    offset_learner, offset_end = _learn(
        cleaning_diagram.MakeCleaningDiagram(config, setup, range(4))
    )

    def learner_at_the_robots_instant(*args, **kwargs):
        return Learner(*args, **{**kwargs, "offset": 0.0})

    monkeypatch.setattr(cleaning_diagram, "Learner", learner_at_the_robots_instant)
    # The wiring check refuses this timing (it doubles the time taken); here it is built anyway.
    monkeypatch.setattr(cleaning_diagram, "CheckWiring", lambda diagram, *args, **kwargs: diagram)
    same = cleaning_diagram.MakeCleaningDiagram(config, setup, range(4))
    same_learner, same_end = _learn(dataclasses.replace(same, time_bound=2 * same.time_bound))
    assert np.array_equal(same_learner.episode_actions, offset_learner.episode_actions)
    assert np.array_equal(same_learner.q, offset_learner.q)
    assert np.array_equal(same_learner.advice_followed, offset_learner.advice_followed)
    # One period per decision with the offset (each episode's actions and its reset), two
    # without: the end comes twice as late.
    decisions = int(offset_learner.episode_actions.sum(axis=1).max()) + config.episodes
    assert decisions - 1 <= offset_end <= decisions
    assert same_end == pytest.approx(2 * offset_end, abs=1.0)
