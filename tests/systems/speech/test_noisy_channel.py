"""The recognition channel: right class with probability S, another class otherwise."""

import numpy as np
import pytest

from apprentice.systems.speech.noisy_channel import hear_through_channel
from apprentice.systems.task.counter_rng import run_keys
from apprentice.systems.task.messages import NO_ACTION, Advice

RUNS = 40_000
KEYS = run_keys(0, "channel", [0]).repeat(RUNS)


def spoken(action):
    return Advice(action=action, correct=action >= 0, step=np.arange(RUNS))


def test_accuracy_and_uniform_confusions():
    said = np.full(RUNS, 3)
    heard = hear_through_channel(0.7, KEYS, spoken(said))
    assert (heard.action == 3).mean() == pytest.approx(0.7, abs=0.01)
    confusions = np.bincount(heard.action[heard.action != 3], minlength=8)
    assert confusions[3] == 0
    assert np.all(np.abs(np.delete(confusions, 3) / confusions.sum() - 1 / 7) < 0.02)
    assert np.array_equal(heard.correct, heard.action == 3)


def test_silence_stays_silent_and_bounds():
    heard = hear_through_channel(0.5, KEYS, spoken(np.full(RUNS, NO_ACTION)))
    assert (heard.action == NO_ACTION).all() and not heard.correct.any()
    perfect = hear_through_channel(1.0, KEYS, spoken(np.arange(RUNS) % 8))
    assert np.array_equal(perfect.action, np.arange(RUNS) % 8)
    with pytest.raises(ValueError, match="between 0 and 1"):
        hear_through_channel(1.5, KEYS, spoken(np.full(RUNS, 1)))
