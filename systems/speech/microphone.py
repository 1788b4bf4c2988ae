"""``Microphone``: what one of the paper's microphones hears at a placement, as a LeafSystem.

Wraps ``microphone_model.MicrophoneModel`` through ``spoken_advice.capture``: input "utterance",
output "captured" (both Utterance). In live mode each waveform goes through the simulated room
and device with a noise realisation keyed by the run and step; in cached mode the recognitions
replayed downstream were made through this same microphone and placement, so the utterance
passes unchanged.
"""

from __future__ import annotations

import numpy as np
from pydrake.common.value import AbstractValue
from pydrake.systems.framework import LeafSystem

from apprentice.systems.speech.microphone_model import shared_model
from apprentice.systems.speech.spoken_advice import Utterance, capture
from apprentice.systems.task import counter_rng


class Microphone(LeafSystem):
    """Input "utterance", output "captured" (Utterance)."""

    def __init__(self, microphone: str, placement: str, keys: np.ndarray, live: bool):
        super().__init__()
        self._keys = counter_rng.check_keys(keys, "Microphone")
        self._model = shared_model(microphone, placement) if live else None
        runs = len(self._keys)
        self._utterance = self.DeclareAbstractInputPort(
            "utterance", AbstractValue.Make(Utterance.silent(runs))
        )
        self.DeclareAbstractOutputPort(
            "captured",
            lambda: AbstractValue.Make(Utterance.silent(runs)),
            self._calc,
            prerequisites_of_calc={self._utterance.ticket()},
        )

    def _calc(self, context, output) -> None:
        utterance = self._utterance.Eval(context)
        output.set_value(
            utterance if self._model is None else capture(self._model, self._keys, utterance)
        )
