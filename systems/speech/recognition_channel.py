"""``RecognitionChannel``: hearing with a given sentence accuracy, as a Drake LeafSystem.

Wraps ``noisy_channel.hear_through_channel``; the real speech path (TeacherVoice, Microphone,
SpeechRecognizer) offers the same ports. Stateless and cached like the teacher.
"""

from __future__ import annotations

import numpy as np
from pydrake.common.value import AbstractValue
from pydrake.systems.framework import LeafSystem

from apprentice.systems.speech.noisy_channel import hear_through_channel
from apprentice.systems.task import counter_rng
from apprentice.systems.task.messages import Advice, HeardInstruction


class RecognitionChannel(LeafSystem):
    """Input "advice" (Advice), output "heard" (HeardInstruction)."""

    def __init__(self, sentence_accuracy: float, keys: np.ndarray):
        super().__init__()
        self._accuracy = float(sentence_accuracy)
        self._keys = counter_rng.check_keys(keys, "RecognitionChannel")
        runs = len(self._keys)
        self._advice = self.DeclareAbstractInputPort(
            "advice", AbstractValue.Make(Advice.silent(runs))
        )
        self.DeclareAbstractOutputPort(
            "heard",
            lambda: AbstractValue.Make(HeardInstruction.silent(runs)),
            self._calc_heard,
            prerequisites_of_calc={self._advice.ticket()},
        )

    def _calc_heard(self, context, output) -> None:
        output.set_value(
            hear_through_channel(self._accuracy, self._keys, self._advice.Eval(context))
        )
