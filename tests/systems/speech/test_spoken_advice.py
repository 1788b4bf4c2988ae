import numpy as np
import pytest

from apprentice.systems.speech import audio
from apprentice.systems.speech.instructions import load_instructions
from apprentice.systems.speech.phonetic_matcher import PhoneticMatcher
from apprentice.systems.speech.speech_cache import ReplayTable
from apprentice.systems.speech.speech_decoder import SpeechDecoder
from apprentice.systems.speech.spoken_advice import Utterance, hear_cached, hear_live, speak
from apprentice.systems.task.counter_rng import run_keys
from apprentice.systems.task.messages import Advice


@pytest.fixture(scope="module")
def instructions():
    return load_instructions()


def _advice(actions, step=5):
    actions = np.asarray(actions)
    return Advice(action=actions, correct=actions >= 0, step=np.full(len(actions), step))


def test_speak_says_a_sentence_of_the_advised_class(instructions):
    keys = run_keys(0, "t", range(4))
    utterance = speak(instructions, 3, 2, keys, _advice([0, -1, 7, 4]))
    assert utterance.sentence[1] == -1
    for run in (0, 2, 3):
        assert instructions.classes[utterance.sentence[run]] == utterance.intended[run]
        assert 0 <= utterance.voice[run] < 3 and 0 <= utterance.draw[run] < 2
    again = speak(instructions, 3, 2, keys, _advice([0, -1, 7, 4]))
    assert np.array_equal(utterance.sentence, again.sentence)


def test_speak_varies_sentences_over_steps(instructions):
    keys = run_keys(0, "t", range(1))
    said = {
        int(speak(instructions, 1, 1, keys, _advice([0], step)).sentence[0]) for step in range(40)
    }
    assert said == set(instructions.by_class[0])


def test_hear_cached_looks_every_run_up(instructions):
    shape = (len(instructions.sentences), 2, 1)
    action = np.broadcast_to(np.asarray(instructions.classes)[:, None, None], shape).copy()
    action[:, 1, :] = 3  # the second voice is always heard as "drop cup"
    table = ReplayTable(
        sentence=np.zeros(shape, int),
        action=action,
        confidence=np.full(shape, 0.7),
        failure=np.zeros(shape, int),
        hypotheses=np.empty(shape, object),
        intended=np.asarray(instructions.classes),
    )
    utterance = Utterance(
        sentence=np.array([0, 5, -1]),
        voice=np.array([0, 1, -1]),
        draw=np.array([0, 0, -1]),
        intended=np.array([0, 1, -1]),
        correct=np.array([True, True, False]),
        step=np.array([1, 1, 1]),
        audio=(None,) * 3,
    )
    heard = hear_cached(table, utterance)
    assert heard.action.tolist() == [0, 3, -1]
    assert heard.correct.tolist() == [True, False, False]
    assert heard.confidence[2] == 0.0


def test_hear_live_reports_bad_audio_and_goes_on(instructions):
    utterance = Utterance(
        sentence=np.array([0, 1]),
        voice=np.array([0, 0]),
        draw=np.array([-1, -1]),
        intended=np.array([0, 0]),
        correct=np.array([True, True]),
        step=np.array([2, 2]),
        audio=(np.full(16_000, np.nan), np.zeros(16_000)),
    )
    heard = hear_live(SpeechDecoder(instructions), PhoneticMatcher(instructions), utterance)
    assert heard.action.tolist() == [-1, -1]
    assert heard.failure.tolist() == [audio.FAILURE_INVALID_SAMPLES, audio.FAILURE_SILENT]
