"""Understanding free instructions: a typed or spoken text -> one of the 8 action classes, or a
refusal with its reason (first version: the instruction sentences only; free words follow).

API (stable; ``apprentice teach`` builds on it):

- ``Understanding(text, action, confidence, reason)``: ``action`` is a ``task_model.ACTIONS``
  index or None when refused; ``confidence`` in [0, 1]; ``reason`` says why, in words.
- ``InstructionUnderstanding(instructions)``: cheap to build;
  ``understand_text(text)`` and ``understand_audio(samples, sample_rate)``.
"""

from __future__ import annotations

import dataclasses

import numpy as np

from apprentice.systems.instructions import Instructions, normalise


@dataclasses.dataclass(frozen=True)
class Understanding:
    """What a text was understood as: ``action`` (an index into ``task_model.ACTIONS``, None
    when refused), a ``confidence`` in [0, 1] and the ``reason`` in words."""

    text: str
    action: int | None
    confidence: float
    reason: str


class InstructionUnderstanding:
    """Understands texts and utterances for one instruction set (plain Python, no Drake)."""

    def __init__(self, instructions: Instructions, language_model: str = "generic"):
        self.instructions = instructions
        self.language_model = language_model
        self._exact = {s: c for s, c in zip(instructions.sentences, instructions.classes)}
        self._decoder = None
        self._matcher = None

    def understand_text(self, text: str) -> Understanding:
        sentence = normalise(text)
        if sentence in self._exact:
            return Understanding(text, self._exact[sentence], 1.0,
                                 "one of the instruction sentences")
        return Understanding(text, None, 0.0, "not one of the instruction sentences")

    def understand_audio(self, samples: np.ndarray, sample_rate: int) -> Understanding:
        from apprentice.systems.audio import FAILURE_NAMES, FAILURE_NONE
        from apprentice.systems.phonetic_matcher import PhoneticMatcher
        from apprentice.systems.speech_decoder import SpeechDecoder

        if self._decoder is None:
            self._decoder = SpeechDecoder(self.instructions, self.language_model)
            self._matcher = PhoneticMatcher(self.instructions)
        recognition = self._decoder.decode(np.asarray(samples, dtype=np.float32), sample_rate)
        if recognition.failure != FAILURE_NONE:
            return Understanding("", None, 0.0, f"no speech: {FAILURE_NAMES[recognition.failure]}")
        match = self._matcher.match(recognition.hypotheses)
        text = recognition.hypotheses[max(match.hypothesis, 0)]
        if match.action < 0:
            return Understanding(text, None, 0.0, "no pronounceable word heard")
        return Understanding(text, match.action, match.confidence,
                             "phonetic match to "
                             f"{self.instructions.sentences[match.sentence]!r}")
