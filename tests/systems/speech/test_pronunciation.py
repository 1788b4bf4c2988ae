import pytest

from apprentice.systems.speech.pronunciation import (
    PHONEMES,
    letter_to_sound,
    pronounce,
    pronunciation_source,
    sentence_phonemes,
)


def test_cmudict_words_lose_their_stress_marks():
    assert pronounce("sponge") == ("S", "P", "AH", "N", "JH")
    assert pronunciation_source("Sponge") == "cmudict"


@pytest.mark.parametrize(
    "word, phonemes",
    [
        ("grasp", ("G", "R", "AE", "S", "P")),
        ("home", ("HH", "OW", "M")),
        ("wipe", ("W", "AY", "P")),
        ("change", ("CH", "AE", "N", "JH")),
        ("little", ("L", "IH", "T", "AH", "L")),
        ("knight", ("N", "AY", "T")),
        ("city", ("S", "IH", "T", "IY")),
    ],
)
def test_letter_to_sound_rules(word, phonemes):
    assert letter_to_sound(word) == phonemes


def test_rules_pronounce_words_cmudict_lacks_with_known_phonemes():
    word = "spongeworthy"
    assert pronunciation_source(word) == "rules"
    assert set(pronounce(word)) <= set(PHONEMES)


def test_unpronounceable_word_is_an_error_naming_it():
    with pytest.raises(ValueError, match="r2d2"):
        pronounce("r2d2")


def test_sentence_phonemes_skip_recogniser_fillers():
    assert sentence_phonemes("<sil> go home [NOISE]") == sentence_phonemes("go home")


def test_every_cmudict_word_gives_known_phonemes():
    # Some CMUdict lines end in a comment ("# foreign"); none may leak into a pronunciation.
    from apprentice.systems.speech.pronunciation import _cmudict

    known = set(PHONEMES)
    assert all(set(pronounce(word)) <= known for word in _cmudict())
