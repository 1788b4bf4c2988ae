import pytest

from apprentice.systems.speech.instructions import load_instructions
from apprentice.systems.speech.phonetic_matcher import PhoneticMatcher
from apprentice.systems.task.task_model import ACTIONS


@pytest.fixture(scope="module")
def instructions():
    return load_instructions()


def test_exact_sentence_has_confidence_one(instructions):
    match = PhoneticMatcher(instructions).match(["go to the left"])
    assert instructions.sentences[match.sentence] == "go to the left"
    assert ACTIONS[match.action] == "go left"
    assert match.confidence == pytest.approx(1.0)


def test_misrecognised_words_are_fitted_by_sound(instructions):
    hypotheses = ["the couple spawned", "pick up the spawns"]
    match = PhoneticMatcher(instructions).match(hypotheses)
    assert instructions.sentences[match.sentence] == "pick up the sponge"
    assert match.hypothesis == 1 and 0.5 < match.confidence < 1.0


def test_ties_go_to_the_better_ranked_hypothesis(instructions):
    match = PhoneticMatcher(instructions).match(["go right", "go left"])
    assert ACTIONS[match.action] == "go right" and match.hypothesis == 0


def test_rejection_threshold_hears_nothing(instructions):
    matcher = PhoneticMatcher(instructions, rejection_threshold=0.9)
    match = matcher.match(["whoa this slump"])
    assert match.rejected and match.action == -1 and match.confidence < 0.9


def test_no_hypotheses_no_match(instructions):
    assert PhoneticMatcher(instructions).match([]).action == -1


@pytest.mark.parametrize("heard", ["clean", "wipe", "scrub"])
def test_length_normalisation_keeps_a_truncated_hypothesis_in_its_class(instructions, heard):
    # In plain edits a one-word hypothesis is nearest to the shortest sentences ("go home");
    # divided by the longer length it stays with the sentences that share its sounds.
    plain = PhoneticMatcher(instructions, distance="plain").match([heard])
    normalized = PhoneticMatcher(instructions).match([heard])
    assert ACTIONS[normalized.action] == "clean"
    assert ACTIONS[plain.action] != "clean"


def test_alignment_lists_every_phoneme(instructions):
    matcher = PhoneticMatcher(instructions)
    rows = matcher.alignment("go light", instructions.sentences.index("go right"))
    assert ("replace", "L", "R") in rows
    assert [op for op, _, _ in rows].count("equal") == len(rows) - 1


def test_winning_rank_counts_unpronounceable_hypotheses_too(instructions):
    # "42" has no phonemes; the winner is still named by its place in the list as given.
    match = PhoneticMatcher(instructions).match(["42", "go home"])
    assert match.hypothesis == 1 and instructions.sentences[match.sentence] == "go home"


def test_recogniser_fillers_are_not_pronounced(instructions):
    matcher = PhoneticMatcher(instructions)
    assert matcher.hypothesis_string("<sil> go home [NOISE]") == matcher.hypothesis_string(
        "go home"
    )
    assert matcher.hypothesis_string("go(2) home") == matcher.hypothesis_string("go home")
