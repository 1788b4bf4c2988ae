"""Free understanding of instructions: the tuning set, refusals and their reasons, the audio
rule over n-best lists, and the set files."""

from pathlib import Path

import numpy as np
import pytest

from apprentice.systems.speech.instructions import load_instructions, normalise
from apprentice.systems.speech.understanding import (
    FreeInstructionsError,
    InstructionUnderstanding,
    load_free_instructions,
    misheard,
    typo,
)
from apprentice.systems.task.task_model import ACTIONS

TUNING = Path(__file__).parent / "free_instructions_tuning.yaml"
TEST_SET = Path(__file__).parents[3] / "benchmarks" / "data" / "free_instructions_test.yaml"


@pytest.fixture(scope="module")
def understanding():
    return InstructionUnderstanding(load_instructions())


def test_every_tuning_text_gets_its_class_or_is_refused(understanding):
    wrong = []
    for text, action in load_free_instructions(TUNING):
        result = understanding.understand_text(text)
        assert 0.0 <= result.confidence <= 1.0 and result.reason
        if result.action != action:
            wrong.append((text, action, result))
    assert not wrong


def test_the_held_out_test_set_is_kept_apart_from_the_tuning_set():
    tuning = {normalise(t) for t, _ in load_free_instructions(TUNING)}
    test = {normalise(t) for t, _ in load_free_instructions(TEST_SET)}
    assert len(test) == 210 and not tuning & test


def test_the_instruction_sentences_are_understood_with_confidence_one(understanding):
    instructions = load_instructions()
    for sentence, action in zip(instructions.sentences, instructions.classes):
        result = understanding.understand_text(sentence.upper() + "!")
        assert (result.action, result.confidence) == (action, 1.0)


@pytest.mark.parametrize(
    "text, reason",
    [
        ("where did you put the mug?", "question"),
        ("don't pick up the cup", "negated"),
        ("the left side looks clean", "statement"),
        ("I think I will go left", "themselves"),
        ("go to the bathroom", "'bathroom' is not a place"),
        ("pick up the keys", "'keys' is not an object"),
        ("halt", "steers the session"),
        ("grab it", "names no object"),
        ("go left, no", "correction"),
    ],
)
def test_refusals_say_why(understanding, text, reason):
    result = understanding.understand_text(text)
    assert result.action is None and reason in result.reason


def test_a_self_correction_counts_only_what_follows_it(understanding):
    assert understanding.understand_text("go left, no, I mean right").action_name == "go right"
    assert understanding.understand_text("sorry, wipe it").action_name == "clean"


def test_a_second_different_action_lowers_the_confidence(understanding):
    one = understanding.understand_text("take the cup")
    two = understanding.understand_text("take the cup and put it on the right")
    assert one.action == two.action == ACTIONS.index("get cup")
    assert two.confidence < one.confidence and "first of two" in two.reason


def test_typing_mistakes_are_corrected_at_a_cost_and_unknown_words_cost_too(understanding):
    fixed = understanding.understand_text("grab the sponje")
    assert fixed.action_name == "get sponge" and fixed.confidence < 0.95
    assert typo("sponje") == "sponge" and typo("light") is None  # not "right"
    unknown = understanding.understand_text("grab the sponge quantumly")
    assert unknown.action_name == "get sponge" and "quantumly" in unknown.reason
    assert understanding.understand_text("zorp blub flarp left").action is None  # unsure


def test_misheard_words_are_read_as_the_task_word_they_sound_like():
    assert misheard("spunge") == "sponge"
    assert misheard("write") == "right"
    assert misheard("banana") is None


def test_audio_rule_phonetic_match_first_then_free_understanding(understanding):
    close = understanding.understand_hypotheses(["go to the right", "go to the light"])
    assert close.action_name == "go right" and "sounds like" in close.reason
    free = understanding.understand_hypotheses(
        ["could you please grab me that sponge", "could you police grab me that sponge"]
    )
    assert free.action_name == "get sponge" and "free understanding" in free.reason
    phrasing = understanding.understand_hypotheses(["grab the mob"])
    assert phrasing.action_name == "get cup" and "phrasing 'grab the mug'" in phrasing.reason
    refused = understanding.understand_hypotheses(["what time is it", "what time is its"])
    assert refused.action is None and "question" in refused.reason
    assert understanding.understand_hypotheses([]).reason == "nothing heard"


def test_a_bad_set_file_names_the_file_and_the_entry(tmp_path):
    bad = tmp_path / "set.yaml"
    bad.write_text("fly away:\n  - go up\n")
    with pytest.raises(FreeInstructionsError, match="fly away"):
        load_free_instructions(bad)
    bad.write_text("go left: go left\n")
    with pytest.raises(FreeInstructionsError, match="list of non-empty texts"):
        load_free_instructions(bad)
    with pytest.raises(FreeInstructionsError, match="does not exist"):
        load_free_instructions(tmp_path / "missing.yaml")


def test_spoken_free_instructions_through_the_headset(understanding):
    from apprentice.systems.speech.microphone_model import MicrophoneModel, noise_generator
    from apprentice.systems.speech.voices import Synthesizer

    synthesizer = Synthesizer(load_instructions())
    headset = MicrophoneModel("headset", "normal")
    heard = {}
    for text in (
        "please pick up the sponge now",
        "could you wipe the table for me",
        "what a lovely day",
    ):
        audio = headset.capture(
            synthesizer.render(text, "piper:joe"), noise_generator("test", text, 0)
        )
        heard[text] = understanding.understand_audio(audio, 16_000)
    assert heard["please pick up the sponge now"].action_name == "get sponge"
    assert heard["could you wipe the table for me"].action_name == "clean"
    assert heard["what a lovely day"].action is None
    silent = understanding.understand_audio(np.zeros(16_000, np.float32), 16_000)
    assert silent.action is None and "silence" in silent.reason
