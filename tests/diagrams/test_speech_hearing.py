"""The speech path in the cleaning Diagram: the same episodes as the plain loop over the same
cores, cached and live, and S_acc read from the shipped speech cache."""

import numpy as np
import pytest

from apprentice.diagrams.cleaning_diagram import MakeCleaningDiagram, SimulateUntilDone
from apprentice.diagrams.config import load_config
from apprentice.diagrams.speech_settings import measured_sentence_accuracy
from apprentice.reference_loop import RunReferenceLoop
from apprentice.systems.speech.speech_cache import SpeechCacheError

SPEECH = ["hearing.mode=speech"]


@pytest.mark.parametrize("setup", ["irl_pro1_1m", "irl_snowflake_1m"])
def test_cached_speech_diagram_matches_the_reference_loop(setup):
    config = load_config(overrides=SPEECH + ["episodes=10", "seed=3"])
    diagram = SimulateUntilDone(MakeCleaningDiagram(config, setup, range(5)))
    reference = RunReferenceLoop(config, setup, range(5))
    assert np.array_equal(diagram.episode_actions, reference.episode_actions)
    assert np.array_equal(diagram.q, reference.q)
    assert diagram.advice_followed.sum() > 0


def test_cached_speech_run_does_not_depend_on_its_batch():
    config = load_config(overrides=SPEECH + ["episodes=5"])
    together = SimulateUntilDone(MakeCleaningDiagram(config, "irl_pro1_1m", [0, 1, 2]))
    alone = SimulateUntilDone(MakeCleaningDiagram(config, "irl_pro1_1m", [1]))
    assert np.array_equal(together.episode_actions[1], alone.episode_actions[0])


def test_live_speech_diagram_decodes_in_the_loop_like_the_reference_loop():
    config = load_config(
        overrides=SPEECH
        + [
            "hearing.speech=live",
            "hearing.voices=[piper:joe]",
            "episodes=1",
            "max_actions_per_episode=13",
            "teacher.feedback_probability=0.5",
            "teacher.consistency=1.0",
        ]
    )
    setup = config.setups[2]  # Snowflake at 1 m
    diagram = SimulateUntilDone(MakeCleaningDiagram(config, setup.name, [0]))
    reference = RunReferenceLoop(config, setup.name, [0])
    assert np.array_equal(diagram.episode_actions, reference.episode_actions)
    assert np.array_equal(diagram.q, reference.q)
    assert np.array_equal(diagram.advice_heard, reference.advice_heard)
    assert diagram.advice_heard.sum() + diagram.hearing_failures.sum() >= 3


@pytest.mark.slow
def test_live_speech_run_does_not_depend_on_its_batch():
    """Issue 11.2: with live decoding, a run gives the same episodes whether it shares its
    task (and its recogniser) with another run or not (runs_per_task 2 and 1)."""
    config = load_config(
        overrides=SPEECH
        + [
            "hearing.speech=live",
            "hearing.voices=[flite:slt]",
            "episodes=1",
            "max_actions_per_episode=40",
            "teacher.feedback_probability=1.0",
        ]
    )
    together = SimulateUntilDone(MakeCleaningDiagram(config, "irl_pro1_1m", [0, 1]))
    alone = SimulateUntilDone(MakeCleaningDiagram(config, "irl_pro1_1m", [1]))
    assert together.advice_heard[1].sum() + together.hearing_failures[1].sum() >= 20
    assert np.array_equal(together.advice_heard[1], alone.advice_heard[0])
    assert np.array_equal(together.episode_actions[1], alone.episode_actions[0])
    assert np.array_equal(together.q[1], alone.q[0])


def test_sentence_accuracy_is_measured_from_the_cache():
    config = load_config(overrides=SPEECH)
    for setup in config.setups[1:]:
        accuracy = measured_sentence_accuracy(config, setup)
        assert 0.0 < accuracy < 1.0


def test_a_pool_missing_from_the_cache_says_how_to_build_it(tmp_path):
    config = load_config(overrides=SPEECH + [f"hearing.speech_cache={tmp_path / 'c.json.gz'}"])
    with pytest.raises(SpeechCacheError, match="apprentice build-speech-cache"):
        MakeCleaningDiagram(config, "irl_pro1_1m", [0])
