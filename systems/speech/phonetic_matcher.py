"""The paper's post-processing: fit the recogniser's n-best list to the nearest domain sentence.

Each hypothesis and each instruction sentence becomes a sequence of phonemes (CMUdict, with the
letter-to-sound rules for unknown words); the Levenshtein distance between the two phoneme
sequences, divided by the longer length (``normalized``, the default) or not (``plain``), is
computed for every hypothesis against every sentence with rapidfuzz. The smallest distance
wins; ties go to the better-ranked hypothesis, then to the sentence listed first. The
confidence is one minus the normalised distance of the winner, so 1 means a hypothesis
pronounced exactly like a sentence; under an optional rejection threshold the robot hears
nothing.
"""

from __future__ import annotations

import dataclasses
import functools
import re
from collections.abc import Sequence

import numpy as np
from rapidfuzz.distance import Levenshtein
from rapidfuzz.process import cdist

from apprentice.systems.speech.instructions import Instructions, normalise
from apprentice.systems.speech.pronunciation import PHONEMES, sentence_phonemes

DISTANCES = ("normalized", "plain")
_SYMBOL = {p: chr(0x100 + i) for i, p in enumerate(PHONEMES)}
_PHONEME = {c: p for p, c in _SYMBOL.items()}


def phoneme_string(phonemes: Sequence[str]) -> str:
    """A phoneme sequence as a string of one character per phoneme (what rapidfuzz compares)."""
    return "".join(_SYMBOL[p] for p in phonemes)


@dataclasses.dataclass(frozen=True)
class Match:
    """The outcome of matching one n-best list.

    ``sentence`` is the index of the nearest sentence (-1 if there was no hypothesis or it was
    rejected), ``action`` its class (-1 likewise), ``hypothesis`` the rank of the hypothesis
    that won, ``distance`` its normalised phoneme distance and ``confidence`` = 1 - distance.
    ``rejected`` is True when a match was found but fell under the rejection threshold.
    """

    sentence: int
    action: int
    hypothesis: int
    distance: float
    confidence: float
    rejected: bool = False


NO_MATCH = Match(sentence=-1, action=-1, hypothesis=-1, distance=1.0, confidence=0.0)


class PhoneticMatcher:
    """Nearest-sentence matching on phonemes for one instruction set (plain Python, no Drake)."""

    def __init__(
        self,
        instructions: Instructions,
        distance: str = "normalized",
        rejection_threshold: float = 0.0,
    ):
        if distance not in DISTANCES:
            raise ValueError(
                f"distance {distance!r} is unknown; choose one of {', '.join(DISTANCES)}"
            )
        if not 0.0 <= rejection_threshold <= 1.0:
            raise ValueError(f"rejection threshold {rejection_threshold!r} must be in [0, 1]")
        self.instructions = instructions
        self.distance = distance
        self.rejection_threshold = rejection_threshold
        self._sentences = [phoneme_string(sentence_phonemes(s)) for s in instructions.sentences]
        self._scorer = (
            Levenshtein.normalized_distance if distance == "normalized" else Levenshtein.distance
        )

    # A matcher lives as long as its Diagram and there are a handful: the cache is bounded.
    @functools.lru_cache(maxsize=4096)  # noqa: B019
    def hypothesis_string(self, hypothesis: str) -> str:
        """The phoneme string of one hypothesis (recogniser fillers such as ``<sil>`` and
        ``[NOISE]``, alternative-pronunciation marks such as ``(2)`` and unpronounceable
        tokens are left out)."""
        phonemes: list[str] = []
        for token in hypothesis.split():
            if token.startswith(("<", "[")):
                continue  # a filler, dropped before normalise turns "<sil>" into "sil"
            for word in normalise(re.sub(r"\(\d+\)$", "", token)).split():
                try:
                    phonemes += sentence_phonemes(word)
                except ValueError:
                    continue
        return phoneme_string(phonemes)

    def distances(self, hypotheses: Sequence[str]) -> np.ndarray:
        """Distance of every hypothesis (rows) to every sentence (columns)."""
        strings = [self.hypothesis_string(h) for h in hypotheses]
        return np.asarray(cdist(strings, self._sentences, scorer=self._scorer), dtype=np.float64)

    def match(self, hypotheses: Sequence[str]) -> Match:
        """The nearest sentence to any of ``hypotheses`` (best-ranked first). ``hypothesis``
        of the result is the winner's index in ``hypotheses`` as given; a hypothesis with no
        pronounceable word is never the winner."""
        hypotheses = list(hypotheses)
        spoken = np.array([bool(self.hypothesis_string(h)) for h in hypotheses], dtype=bool)
        if not spoken.any():
            return NO_MATCH
        table = self.distances(hypotheses)
        table[~spoken] = np.inf
        flat = int(np.argmin(table))  # row-major: ties go to the better-ranked hypothesis
        rank, sentence = divmod(flat, table.shape[1])
        if self.distance == "normalized":
            normalised = float(table[rank, sentence])
        else:
            normalised = float(
                Levenshtein.normalized_distance(
                    self.hypothesis_string(hypotheses[rank]), self._sentences[sentence]
                )
            )
        confidence = 1.0 - normalised
        action = self.instructions.classes[sentence]
        if confidence < self.rejection_threshold:
            return Match(
                sentence=-1,
                action=-1,
                hypothesis=rank,
                distance=normalised,
                confidence=confidence,
                rejected=True,
            )
        return Match(
            sentence=sentence,
            action=action,
            hypothesis=rank,
            distance=normalised,
            confidence=confidence,
        )

    def alignment(self, hypothesis: str, sentence: int) -> list[tuple[str, str, str]]:
        """The phoneme alignment of a hypothesis with a sentence, as (operation, heard, said)
        triples; operation is ``equal``, ``replace``, ``insert`` or ``delete``."""
        heard = self.hypothesis_string(hypothesis)
        said = self._sentences[sentence]
        rows: list[tuple[str, str, str]] = []
        for tag, i1, i2, j1, j2 in Levenshtein.opcodes(heard, said).as_list():
            a = [_PHONEME[c] for c in heard[i1:i2]]
            b = [_PHONEME[c] for c in said[j1:j2]]
            for k in range(max(len(a), len(b))):
                rows.append((tag, a[k] if k < len(a) else "-", b[k] if k < len(b) else "-"))
        return rows
