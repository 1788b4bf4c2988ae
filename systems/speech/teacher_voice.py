"""``TeacherVoice``: the teacher's advice spoken as a sentence, as a Drake LeafSystem.

Wraps ``spoken_advice.speak``: input "advice" (Advice), output "utterance" (Utterance). In live
mode the utterance carries the waveform (rendered by ``voices.Synthesizer``, once per sentence
and voice); in cached mode only which sentence, voice and noise draw of the pool. Stateless: the
output is a pure function of the advice, so Drake's cache holds it between evaluations.
"""

from __future__ import annotations

import numpy as np
from pydrake.common.value import AbstractValue
from pydrake.systems.framework import LeafSystem

from apprentice.systems.speech.instructions import Instructions
from apprentice.systems.speech.spoken_advice import Utterance, speak
from apprentice.systems.speech.voices import shared_synthesizer
from apprentice.systems.task import counter_rng
from apprentice.systems.task.messages import Advice


class TeacherVoice(LeafSystem):
    """Input "advice" (Advice), output "utterance" (Utterance)."""

    def __init__(
        self,
        instructions: Instructions,
        voices: tuple[str, ...],
        noise_draws: int,
        keys: np.ndarray,
        live: bool,
    ):
        super().__init__()
        self._instructions = instructions
        self._voices = tuple(voices)
        self._draws = int(noise_draws)
        self._keys = counter_rng.check_keys(keys, "TeacherVoice")
        self._synthesizer = shared_synthesizer(instructions) if live else None
        runs = len(self._keys)
        self._advice = self.DeclareAbstractInputPort(
            "advice", AbstractValue.Make(Advice.silent(runs))
        )
        self.DeclareAbstractOutputPort(
            "utterance",
            lambda: AbstractValue.Make(Utterance.silent(runs)),
            self._calc,
            prerequisites_of_calc={self._advice.ticket()},
        )

    def _calc(self, context, output) -> None:
        output.set_value(
            speak(
                self._instructions,
                len(self._voices),
                self._draws,
                self._keys,
                self._advice.Eval(context),
                self._synthesizer,
                self._voices,
            )
        )
