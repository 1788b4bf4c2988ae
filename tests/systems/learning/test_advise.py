"""The advise teacher: probabilities L and C, both readings of inconsistency."""

import numpy as np
import pytest

from apprentice.systems.learning.advise import AdviseParameters, advise
from apprentice.systems.task import task_model as task
from apprentice.systems.task.counter_rng import run_keys
from apprentice.systems.task.messages import NO_ACTION, Observation

RUNS = 20_000


def observations(state=None):
    state = np.random.default_rng(0).integers(0, task.FINAL, RUNS) if state is None else state
    return Observation(
        state=state,
        reward=np.zeros(RUNS),
        terminated=state == task.FINAL,
        succeeded=np.ones(RUNS, bool),
        step=np.arange(RUNS),
    )


KEYS = run_keys(0, "teacher", [0]).repeat(RUNS)


def test_consistent_advice_is_optimal_at_rate_L_times_C():
    obs = observations()
    advice = advise(AdviseParameters(0.2, 0.9, "silent"), KEYS, obs)
    spoken = advice.action != NO_ACTION
    assert spoken.mean() == pytest.approx(0.18, abs=0.01)
    assert task.OPTIMAL_ACTIONS[obs.state[spoken], advice.action[spoken]].all()
    assert advice.correct[spoken].all() and not advice.correct[~spoken].any()


def test_wrong_advice_reading():
    obs = observations()
    advice = advise(AdviseParameters(1.0, 0.6, "wrong_advice"), KEYS, obs)
    assert (advice.action != NO_ACTION).all()
    optimal = task.OPTIMAL_ACTIONS[obs.state, advice.action]
    assert optimal.mean() == pytest.approx(0.6, abs=0.015)
    assert np.array_equal(optimal, advice.correct)


def test_ties_between_optimal_actions_are_broken_at_random():
    tied = [s for s in range(task.FINAL) if task.OPTIMAL_ACTIONS[s].sum() > 1]
    assert tied, "the task has states with two shortest paths"
    obs = observations(np.full(RUNS, tied[0]))
    advice = advise(AdviseParameters(1.0, 1.0), KEYS, obs)
    assert set(advice.action) == set(np.flatnonzero(task.OPTIMAL_ACTIONS[tied[0]]))


def test_silent_in_final_and_when_disabled():
    obs = observations(np.full(RUNS, task.FINAL))
    assert (advise(AdviseParameters(1.0, 1.0), KEYS, obs).action == NO_ACTION).all()
    disabled = AdviseParameters(1.0, 1.0, enabled=False)
    assert (advise(disabled, KEYS, observations()).action == NO_ACTION).all()


def test_unknown_reading_is_rejected():
    with pytest.raises(ValueError, match="inconsistency"):
        AdviseParameters(inconsistency="sometimes")
