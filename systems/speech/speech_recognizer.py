"""``SpeechRecognizer``: captured speech -> the instruction the robot hears, as a LeafSystem.

Input "captured" (Utterance), output "heard" (HeardInstruction), the port the recognition
channel offers. ``live`` decodes each waveform with pocketsphinx and matches its 10-best list
phonetically (``spoken_advice.hear_live``); ``cached`` looks the utterance up in a replay
table of the pool's recognitions (``spoken_advice.hear_cached``), vectorised over runs. Bad
audio comes out as nothing heard with its failure code, never as an exception.
"""

from __future__ import annotations

from pydrake.common.value import AbstractValue
from pydrake.systems.framework import LeafSystem

from apprentice.systems.speech.phonetic_matcher import PhoneticMatcher
from apprentice.systems.speech.speech_cache import ReplayTable
from apprentice.systems.speech.speech_decoder import SpeechDecoder
from apprentice.systems.speech.spoken_advice import Utterance, hear_cached, hear_live
from apprentice.systems.task.messages import HeardInstruction


class SpeechRecognizer(LeafSystem):
    """Input "captured" (Utterance), output "heard" (HeardInstruction)."""

    def __init__(self, hear, runs: int):
        super().__init__()
        self._hear = hear
        self._captured = self.DeclareAbstractInputPort(
            "captured", AbstractValue.Make(Utterance.silent(runs))
        )
        self.DeclareAbstractOutputPort(
            "heard",
            lambda: AbstractValue.Make(HeardInstruction.silent(runs)),
            self._calc,
            prerequisites_of_calc={self._captured.ticket()},
        )

    @staticmethod
    def live(decoder: SpeechDecoder, matcher: PhoneticMatcher, runs: int) -> SpeechRecognizer:
        return SpeechRecognizer(lambda utterance: hear_live(decoder, matcher, utterance), runs)

    @staticmethod
    def cached(table: ReplayTable, runs: int) -> SpeechRecognizer:
        return SpeechRecognizer(lambda utterance: hear_cached(table, utterance), runs)

    def _calc(self, context, output) -> None:
        output.set_value(self._hear(self._captured.Eval(context)))
