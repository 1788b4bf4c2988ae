"""Understanding instructions beyond the 33 sentences: a typed text or an utterance -> one of
the 8 action classes with a confidence, or a refusal with its reason.

API (``apprentice teach`` and ``apprentice recognize --text`` build on it):

- ``Understanding(text, action, confidence, reason)``: ``action`` is a ``task_model.ACTIONS``
  index, None when refused; ``confidence`` in [0, 1] (for a refusal, that of the best guess
  there was, 0 when none); ``reason`` says why, in words; ``text`` is what was typed, or for
  audio the hypothesis that decided.
- ``InstructionUnderstanding(instructions)``: cheap to build (the recogniser is loaded on the
  first utterance). ``understand_text(text)``, ``understand_audio(samples, sample_rate)`` and
  ``understand_hypotheses(hypotheses)`` (a recogniser's n-best list, best first).

Text: an instruction sentence (after ``instructions.normalise``) is understood with confidence
1, anything else by free understanding (``free_text``). Audio: the phonetic matcher first, then
free understanding of the 10-best, the lexicon's phrasings, a lower phonetic floor, else nothing
(the five steps and their thresholds: docs/speech.md, "Understanding beyond the 33 sentences").
"""

from __future__ import annotations

import dataclasses
import functools
from collections.abc import Sequence
from pathlib import Path

import numpy as np
from rapidfuzz.distance import OSA, Levenshtein

from apprentice.systems.speech import lexicon, phrasings
from apprentice.systems.speech.free_text import FreeText
from apprentice.systems.speech.instructions import Instructions, InstructionsError, normalise
from apprentice.systems.task.task_model import ACTIONS, action_code

PHONETIC_ACCEPT = 0.7
MIN_VOTE = 0.3
PHRASING_ACCEPT = 0.6
PHONETIC_FLOOR = 0.4
"""The audio rule's thresholds (docs/speech.md), chosen on the tuning set's
utterances (``tests/systems/speech/free_instructions_tuning.yaml`` and the 33 sentences, five
voices, headset at normal distance): the 33 sentences as well understood as by the phonetic
matcher alone, then as many free instructions right and not-instructions refused as could be."""
NOT_AN_INSTRUCTION = "not an instruction"


class FreeInstructionsError(InstructionsError):
    """A file of free instructions is missing or malformed; the message names the file and
    the entry."""


@dataclasses.dataclass(frozen=True)
class Understanding:
    """What a text was understood as: ``action`` (an index into ``task_model.ACTIONS``, None
    when refused), a ``confidence`` in [0, 1] and the ``reason`` in words; ``text`` is the
    typed text, or the recognised hypothesis that decided."""

    text: str
    action: int | None
    confidence: float
    reason: str

    @property
    def action_name(self) -> str | None:
        return None if self.action is None else ACTIONS[self.action]


def typo(word: str) -> str | None:
    """A task word one edit (or one swap of neighbours) away from a typed ``word`` of at least
    five letters with the same first letter ("sponje" -> "sponge"), or None."""
    if len(word) < 5:
        return None
    near = [w for w in lexicon.CONTENT if w[0] == word[0] and OSA.distance(word, w) <= 1]
    return near[0] if len(near) == 1 else None


@functools.lru_cache(maxsize=1)
def _heard_phonemes() -> tuple[tuple[str, str], ...]:
    from apprentice.systems.speech.phonetic_matcher import phoneme_string
    from apprentice.systems.speech.pronunciation import sentence_phonemes

    return tuple((w, phoneme_string(sentence_phonemes(w))) for w in sorted(lexicon.HEARD))


MISHEARD_DISTANCE = 0.4
"""The largest normalised phoneme distance at which a recognised word is read as a task word."""


@functools.lru_cache(maxsize=4096)
def misheard(word: str) -> str | None:
    """The task word pronounced most like a recognised ``word`` (normalised phoneme distance
    at most ``MISHEARD_DISTANCE``, same first phoneme), or None."""
    from apprentice.systems.speech.phonetic_matcher import phoneme_string
    from apprentice.systems.speech.pronunciation import sentence_phonemes

    try:
        heard = phoneme_string(sentence_phonemes(word))
    except ValueError:
        return None
    if not heard:
        return None
    best, distance = None, MISHEARD_DISTANCE
    for candidate, phonemes in _heard_phonemes():
        if phonemes[0] != heard[0]:
            continue
        d = Levenshtein.normalized_distance(heard, phonemes)
        if d <= distance:
            best, distance = candidate, d
    return best


class InstructionUnderstanding:
    """Understands texts and utterances for one instruction set (plain Python, no Drake)."""

    def __init__(self, instructions: Instructions, language_model: str = "generic"):
        self.instructions = instructions
        self.language_model = language_model
        self._exact = dict(zip(instructions.sentences, instructions.classes))
        self._typed = FreeText(correct=typo)
        self._spoken = FreeText(correct=misheard)
        self._decoder = None

    @functools.cached_property
    def matcher(self):
        """The phonetic matcher of the instruction sentences (the first stage for audio)."""
        from apprentice.systems.speech.phonetic_matcher import PhoneticMatcher

        return PhoneticMatcher(self.instructions)

    @functools.cached_property
    def phrasing_matcher(self):
        """The phonetic matcher of the lexicon's phrasings (``phrasings``)."""
        from apprentice.systems.speech.phonetic_matcher import PhoneticMatcher

        return PhoneticMatcher(phrasings.phrasings())

    def understand_text(self, text: str) -> Understanding:
        """A typed text: an instruction sentence, or free understanding."""
        sentence = normalise(text)
        if sentence in self._exact:
            return Understanding(
                text, self._exact[sentence], 1.0, "one of the instruction sentences"
            )
        reading = self._typed.read(text)
        return Understanding(text, reading.action, reading.confidence, reading.reason)

    def understand_hypotheses(self, hypotheses: Sequence[str]) -> Understanding:
        """A recogniser's n-best list (best first), by the rule of docs/speech.md."""
        hypotheses = [h for h in hypotheses if h.strip()]
        if not hypotheses:
            return Understanding("", None, 0.0, "nothing heard")

        def matched(m, reason: str) -> Understanding:
            """What a phonetic match ``m`` of ``hypotheses`` says, for ``reason``."""
            return Understanding(hypotheses[m.hypothesis], m.action, round(m.confidence, 4), reason)

        match = self.matcher.match(hypotheses)
        sentence = self.instructions.sentences[match.sentence] if match.sentence >= 0 else None
        if sentence is not None and match.confidence >= PHONETIC_ACCEPT:
            return matched(match, f"sounds like the sentence {sentence!r}")
        readings = [self._spoken.read(h) for h in hypotheses]
        votes: dict[int, float] = {}
        for rank, reading in enumerate(readings):
            if reading.action is not None:
                votes[reading.action] = votes.get(reading.action, 0.0) + reading.confidence / (
                    1 + rank
                )
        if votes and max(votes.values()) >= MIN_VOTE:
            action = max(votes, key=votes.get)
            rank = next(r for r, reading in enumerate(readings) if reading.action == action)
            return Understanding(
                hypotheses[rank],
                action,
                readings[rank].confidence,
                f"free understanding of hypothesis {rank + 1}: {readings[rank].reason}",
            )
        cores = [phrasings.core(h) for h in hypotheses]
        if any(cores):
            near = self.phrasing_matcher.match([c or "-" for c in cores])
            if near.action >= 0 and near.confidence >= PHRASING_ACCEPT:
                said = phrasings.phrasings().sentences[near.sentence]
                return matched(near, f"sounds like the phrasing {said!r}")
        if sentence is not None and match.confidence >= PHONETIC_FLOOR:
            return matched(match, f"nearest sentence {sentence!r} (no free reading)")
        return Understanding(
            hypotheses[0],
            None,
            round(match.confidence, 4),
            f"not understood: {readings[0].reason}; nearest sentence "
            f"{sentence!r} only at {match.confidence:.2f}",
        )

    def understand_audio(self, samples: np.ndarray, sample_rate: int) -> Understanding:
        """An utterance (mono samples at ``sample_rate``): decoded to its 10-best list, then
        ``understand_hypotheses``; bad audio is refused with its failure."""
        from apprentice.systems.speech.audio import FAILURE_NAMES, FAILURE_NONE
        from apprentice.systems.speech.speech_decoder import SpeechDecoder

        if self._decoder is None:
            self._decoder = SpeechDecoder(self.instructions, self.language_model)
        recognition = self._decoder.decode(np.asarray(samples, dtype=np.float32), sample_rate)
        if recognition.failure != FAILURE_NONE:
            return Understanding(
                "", None, 0.0, f"no speech understood: {FAILURE_NAMES[recognition.failure]}"
            )
        return self.understand_hypotheses(recognition.hypotheses)


def load_free_instructions(path: str | Path) -> list[tuple[str, int | None]]:
    """A set file of free instructions: action class -> texts, and ``not an instruction`` ->
    texts to refuse; as (text, action index or None) pairs in file order."""
    from apprentice.systems.yaml_file import read_yaml_file

    data = read_yaml_file(path, FreeInstructionsError, "free instruction file")
    if not isinstance(data, dict):
        raise FreeInstructionsError(f"{path}: expected a mapping of action class -> texts")
    items: list[tuple[str, int | None]] = []
    for name, texts in data.items():
        if name != NOT_AN_INSTRUCTION and name not in ACTIONS:
            raise FreeInstructionsError(
                f"{path}: unknown class {name!r}; use one of "
                f"{', '.join(ACTIONS)} or {NOT_AN_INSTRUCTION!r}"
            )
        if not isinstance(texts, list) or not all(isinstance(t, str) and t for t in texts):
            raise FreeInstructionsError(f"{path}: {name!r} must be a list of non-empty texts")
        action = None if name == NOT_AN_INSTRUCTION else action_code(name)
        items += [(text, action) for text in texts]
    return items
