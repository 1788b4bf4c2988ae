import numpy as np
import pytest

from apprentice.systems import audio
from apprentice.systems.instructions import load_instructions
from apprentice.systems.phonetic_matcher import PhoneticMatcher
from apprentice.systems.speech_decoder import SpeechDecoder
from apprentice.systems.voices import Synthesizer


@pytest.fixture(scope="module")
def instructions():
    return load_instructions()


@pytest.fixture(scope="module")
def spoken(instructions):
    return Synthesizer(instructions).render("move to the left side", "piper:joe")


def test_generic_model_gives_ten_distinct_hypotheses_that_match(instructions, spoken):
    recognition = SpeechDecoder(instructions).decode(spoken)
    assert recognition.failure == audio.FAILURE_NONE
    assert len(recognition.hypotheses) == 10
    assert len(set(recognition.hypotheses)) == 10
    match = PhoneticMatcher(instructions).match(recognition.hypotheses)
    assert instructions.sentences[match.sentence] == "move to the left side"


def test_grammar_decodes_only_whole_sentences(instructions, spoken):
    recognition = SpeechDecoder(instructions, "grammar").decode(spoken)
    assert recognition.hypotheses[0] == "move to the left side"
    assert set(recognition.hypotheses) <= set(instructions.sentences)


def test_domain_language_model_decodes(instructions, spoken):
    recognition = SpeechDecoder(instructions, "domain").decode(spoken)
    assert recognition.hypotheses[0] == "move to the left side"


def test_bad_audio_is_reported_not_decoded(instructions):
    decoder = SpeechDecoder(instructions)
    assert decoder.decode(np.zeros(16_000)).failure == audio.FAILURE_SILENT
    noise = np.random.default_rng(1).standard_normal(16_000) * 0.2
    assert decoder.decode(noise).failure == audio.FAILURE_NOISE
    assert decoder.decode(np.full(16_000, np.inf)).failure == audio.FAILURE_INVALID_SAMPLES
    assert decoder._decoder is None  # nothing was decoded


def test_settings_key_changes_with_what_changes_recognition(instructions):
    keys = {SpeechDecoder(instructions, lm).settings_key for lm in ("generic", "grammar")}
    keys.add(SpeechDecoder(instructions, nbest=5).settings_key)
    assert len(keys) == 3


def test_audio_at_another_rate_is_resampled_before_decoding(instructions, spoken):
    from scipy.signal import resample_poly

    at_22k = resample_poly(spoken.astype(np.float64), 441, 320)
    recognition = SpeechDecoder(instructions).decode(at_22k, rate=22_050)
    match = PhoneticMatcher(instructions).match(recognition.hypotheses)
    assert instructions.sentences[match.sentence] == "move to the left side"
