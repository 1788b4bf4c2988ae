import numpy as np
import pytest

from apprentice.systems.speech import audio, speech_decoder
from apprentice.systems.speech.instructions import load_instructions
from apprentice.systems.speech.phonetic_matcher import PhoneticMatcher
from apprentice.systems.speech.speech_decoder import SpeechDecoder
from apprentice.systems.speech.voices import Synthesizer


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
    keys = {SpeechDecoder(instructions, lm).settings_key for lm in ("generic", "grammar", "domain")}
    keys.add(SpeechDecoder(instructions, nbest=5).settings_key)
    assert len(keys) == 4


@pytest.mark.parametrize(
    "language_model, generator", [("grammar", "_jsgf"), ("domain", "_arpa_bigram")]
)
def test_settings_key_changes_with_the_generated_model(
    instructions, monkeypatch, language_model, generator
):
    generic = SpeechDecoder(instructions).settings_key
    before = SpeechDecoder(instructions, language_model).settings_key
    original = getattr(speech_decoder, generator)
    monkeypatch.setattr(speech_decoder, generator, lambda sentences: original(sentences) + "\n")
    assert SpeechDecoder(instructions, language_model).settings_key != before
    assert SpeechDecoder(instructions).settings_key == generic


def test_generic_settings_key_is_the_one_of_the_shipped_cache(instructions):
    """The generic model's key does not depend on any generated model: every recognition of
    the shipped cache (generic ones only) is still found under it."""
    from apprentice.systems.speech.speech_cache import SpeechCache

    keys = {key.split("/", 1)[0] for key in SpeechCache.load().recognitions}
    assert keys == {SpeechDecoder(instructions).settings_key}


def _parse_arpa(text):
    """Unigram log10 probabilities and back-off weights, bigram log10 probabilities."""
    unigram, backoff, bigram, section = {}, {}, {}, None
    for line in text.splitlines():
        line = line.strip()
        if not line or line.startswith("ngram ") or line in ("\\data\\", "\\end\\"):
            continue
        if line.endswith("-grams:"):
            section = int(line[1])
            continue
        fields = line.split()
        if section == 1:
            unigram[fields[1]] = float(fields[0])
            backoff[fields[1]] = float(fields[2]) if len(fields) > 2 else 0.0
        else:
            bigram[fields[1], fields[2]] = float(fields[0])
    return unigram, backoff, bigram


def _conditional(model, word, history):
    unigram, backoff, bigram = model
    if (history, word) in bigram:
        return 10 ** bigram[history, word]
    return 10 ** (backoff[history] + unigram[word])


@pytest.mark.parametrize("sentences", [None, ("a b", "b a", "a a", "b")])
def test_domain_model_sums_to_one_for_every_history(instructions, sentences):
    """Back-off normalised: P(.|h) sums to 1 over the words (``<s>`` is never predicted),
    for every history, including one seen before every word (``a`` in the small set)."""
    text = speech_decoder._arpa_bigram(sentences or instructions.sentences)
    model = _parse_arpa(text)
    unigram, _, bigram = model
    vocabulary = [w for w in unigram if w != "<s>"]
    assert sum(10 ** unigram[w] for w in vocabulary) == pytest.approx(1, abs=1e-5)
    histories = {h for h, _ in bigram}
    assert len(histories) >= 3 and "<s>" in histories
    unseen_somewhere = 0
    for history in histories:
        total = sum(_conditional(model, w, history) for w in vocabulary)
        assert total == pytest.approx(1, abs=1e-5), history
        unseen_somewhere += any((history, w) not in bigram for w in vocabulary)
    assert unseen_somewhere >= 1


def test_audio_at_another_rate_is_resampled_before_decoding(instructions, spoken):
    from scipy.signal import resample_poly

    at_22k = resample_poly(spoken.astype(np.float64), 441, 320)
    recognition = SpeechDecoder(instructions).decode(at_22k, rate=22_050)
    match = PhoneticMatcher(instructions).match(recognition.hypotheses)
    assert instructions.sentences[match.sentence] == "move to the left side"


@pytest.fixture(scope="module")
def captured(instructions):
    """Three sentences as the Pro1 hears them at 1 m (noisy audio, where the decoder's
    adaptation between utterances showed)."""
    from apprentice.systems.speech.microphone_model import MicrophoneModel, noise_generator

    synthesizer, microphone = Synthesizer(instructions), MicrophoneModel("pro1", "1m")
    return [
        microphone.capture(synthesizer.render(sentence, "flite:slt"), noise_generator(i))
        for i, sentence in enumerate(instructions.sentences[:3])
    ]


@pytest.mark.parametrize("language_model", ["generic", "grammar"])
def test_a_recognition_does_not_depend_on_what_was_decoded_before(
    instructions, captured, language_model
):
    """Issue 11.2: the same audio gives the same 10-best first, third, and after other audio,
    and what a fresh decoder gives."""
    decoder = SpeechDecoder(instructions, language_model)
    first = decoder.decode(captured[0])
    again = decoder.decode(captured[0])
    for other in captured[1:]:
        decoder.decode(other)
    after_others = decoder.decode(captured[0])
    fresh = SpeechDecoder(instructions, language_model).decode(captured[0])
    assert first.hypotheses  # something was heard
    assert first == again == after_others == fresh
