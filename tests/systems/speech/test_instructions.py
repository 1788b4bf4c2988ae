import pytest

from apprentice.systems.speech.instructions import InstructionsError, load_instructions
from apprentice.systems.task.task_model import ACTIONS

PAPER_GET_SPONGE = {
    "get the sponge",
    "pick up the sponge",
    "take the sponge",
    "grasp the sponge",
    "lift the sponge",
}


def test_shipped_sentences_match_table_ii_granularity():
    instructions = load_instructions()
    assert len(instructions.sentences) == 33
    assert instructions.word_count == 114
    assert set(instructions.classes) == set(range(len(ACTIONS)))
    get_sponge = {instructions.sentences[i] for i in instructions.by_class[0]}
    assert get_sponge == PAPER_GET_SPONGE


def _write(tmp_path, text):
    path = tmp_path / "instructions.yaml"
    path.write_text(text)
    return path


def _valid_lines(skip=None):
    return "".join(f"{a}:\n  - {a} now\n" for a in ACTIONS if a != skip)


def test_missing_class_is_named(tmp_path):
    with pytest.raises(InstructionsError, match="'clean' is missing"):
        load_instructions(_write(tmp_path, _valid_lines(skip="clean")))


def test_duplicate_sentence_is_named(tmp_path):
    text = _valid_lines() + "  - go home now\n"
    with pytest.raises(InstructionsError, match="'go home now' appears twice"):
        load_instructions(_write(tmp_path, text))


def test_unknown_class_is_named(tmp_path):
    with pytest.raises(InstructionsError, match="unknown action class 'dance'"):
        load_instructions(_write(tmp_path, _valid_lines() + "dance:\n  - dance\n"))


def test_word_without_pronunciation_is_named(tmp_path):
    text = _valid_lines().replace("go left now", "go left 2day")
    with pytest.raises(InstructionsError, match="'2day'"):
        load_instructions(_write(tmp_path, text))
