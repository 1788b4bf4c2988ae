"""``RecognitionChannel``: hearing with a given sentence accuracy, as a Drake LeafSystem.

Wraps ``noisy_channel.hear_through_channel``; the real speech path (TeacherVoice, Microphone,
SpeechRecognizer) offers the same ports. Stateless and cached like the teacher.
"""

from __future__ import annotations

import numpy as np
from pydrake.common.value import AbstractValue
from pydrake.systems.framework import LeafSystem

from apprentice.systems.messages import NO_ACTION, Advice, HeardInstruction
from apprentice.systems.noisy_channel import hear_through_channel


def silent_heard(runs: int) -> HeardInstruction:
    """A HeardInstruction in which nothing was heard (the model value of "heard" ports)."""
    return HeardInstruction(action=np.full(runs, NO_ACTION), confidence=np.zeros(runs),
                            failure=np.zeros(runs, dtype=np.int64), correct=np.zeros(runs, bool),
                            step=np.full(runs, -1, dtype=np.int64))


class RecognitionChannel(LeafSystem):
    """Input "advice" (Advice), output "heard" (HeardInstruction)."""

    def __init__(self, sentence_accuracy: float, keys: np.ndarray):
        super().__init__()
        self.set_name("recognition_channel")
        self._accuracy = float(sentence_accuracy)
        self._keys = np.asarray(keys, dtype=np.uint64)
        runs = len(self._keys)
        self._advice = self.DeclareAbstractInputPort(
            "advice", AbstractValue.Make(Advice(action=np.full(runs, NO_ACTION),
                                                correct=np.zeros(runs, bool),
                                                step=np.zeros(runs, dtype=np.int64))))
        self.DeclareAbstractOutputPort(
            "heard", lambda: AbstractValue.Make(silent_heard(runs)), self._calc_heard,
            prerequisites_of_calc={self._advice.ticket()})

    def _calc_heard(self, context, output) -> None:
        output.set_value(hear_through_channel(self._accuracy, self._keys,
                                              self._advice.Eval(context)))
