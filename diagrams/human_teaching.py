"""``AddHumanTeacher``: a person's channels and the ``HumanTeacher`` added to a Diagram.

Builds the channels that ``config.teacher.human.channels`` names (see
``HumanTeacherConfig``), with the instruction understanding of the speech path for typed and
spoken words; with the ``buttons`` channel, the teaching page (``teaching_page``) shows the
Meshcat view beside the decision on show, the countdown, the buttons and the fate of advice.
``MakeCleaningDiagram`` calls it for ``teacher.kind: human``.
"""

from __future__ import annotations

import dataclasses
import sys
import typing

import numpy as np
from pydrake.systems.framework import DiagramBuilder

from apprentice.systems.learning.advice_channels import (
    ChannelError,
    KeyboardChannel,
    MicrophoneChannel,
    ScriptedPerson,
    WavFolderChannel,
)
from apprentice.systems.learning.human_teacher import UNTIL_ADVISED, HumanTeacher, TeachingDesk


@dataclasses.dataclass(frozen=True)
class HeardAdvice:
    """What an utterance was understood as, with the recogniser's n-best list (best first)."""

    text: str
    action: int | None
    confidence: float
    reason: str
    nbest: tuple[str, ...] = ()


class SessionUnderstanding:
    """The speech path's understanding of free instructions for a session: typed text as
    ``InstructionUnderstanding`` reads it; audio decoded to its n-best list, which is kept
    (advice.csv's ``nbest``), then understood from it."""

    def __init__(self, understanding):
        self.understanding = understanding
        self._decoder = None

    def understand_text(self, text: str):
        return self.understanding.understand_text(text)

    def understand_audio(self, samples: np.ndarray, sample_rate: int) -> HeardAdvice:
        from apprentice.systems.speech.audio import FAILURE_NAMES, FAILURE_NONE
        from apprentice.systems.speech.speech_decoder import SpeechDecoder

        if self._decoder is None:
            self._decoder = SpeechDecoder(
                self.understanding.instructions, self.understanding.language_model
            )
        recognition = self._decoder.decode(np.asarray(samples, dtype=np.float32), sample_rate)
        if recognition.failure != FAILURE_NONE:
            reason = f"no speech understood: {FAILURE_NAMES[recognition.failure]}"
            return HeardAdvice("", None, 0.0, reason)
        understood = self.understanding.understand_hypotheses(recognition.hypotheses)
        return HeardAdvice(
            understood.text,
            understood.action,
            understood.confidence,
            understood.reason,
            tuple(recognition.hypotheses),
        )


def instruction_understanding() -> SessionUnderstanding:
    """The speech path's understanding of free instructions (typed text and audio)."""
    from apprentice.systems.speech.instructions import load_instructions
    from apprentice.systems.speech.understanding import InstructionUnderstanding

    return SessionUnderstanding(InstructionUnderstanding(load_instructions()))


def MakeAdviceChannels(
    config, meshcat=None, understanding=None, stream: typing.IO | None = None
) -> list:
    """The channels of ``config.teacher.human`` (``stream``: the keyboard's, default stdin).
    A channel that cannot listen raises ``ChannelError`` after the ones made are closed."""
    from apprentice.systems.learning.teaching_page import TeachingPage

    human = config.teacher.human
    needs_words = {"keyboard", "voice", "microphone"} & set(human.channels)
    if needs_words and understanding is None:
        understanding = instruction_understanding()
    channels = []
    try:
        for name in human.channels:
            if name == "buttons":
                if meshcat is None:
                    raise ChannelError("the buttons channel needs Meshcat (the teaching page)")
                channels.append(TeachingPage(meshcat.web_url()))
            elif name == "keyboard":
                channels.append(KeyboardChannel(stream or sys.stdin, understanding))
            elif name == "voice":
                channels.append(WavFolderChannel(human.listen, understanding))
            elif name == "microphone":
                channels.append(MicrophoneChannel(understanding, human.microphone_device or None))
            elif name == "scripted":
                channels.append(ScriptedPerson())
    except BaseException:
        for channel in channels:
            channel.close()
        raise
    return channels


def AddHumanTeacher(
    builder: DiagramBuilder,
    config,
    period: float,
    meshcat=None,
    channels: typing.Sequence | None = None,
    announce: typing.Callable[[str], None] | None = None,
    clock=None,
    records=None,
    explored: typing.Callable[[int], bool] | None = None,
) -> HumanTeacher:
    """Add a ``HumanTeacher`` named "human_teacher" (its "observation" and "command" inputs
    and its "heard" output are left to connect) listening on ``channels`` (default: the
    config's). The session waits for the teaching page to connect when the page is one of the
    channels; ``clock`` and ``records`` go to the ``TeachingDesk``."""
    if channels is None:
        channels = MakeAdviceChannels(config, meshcat)
    human = config.teacher.human
    desk = TeachingDesk(
        channels,
        UNTIL_ADVISED if human.until_advised else human.pace,
        announce=announce,
        clock=clock,
        records=records,
        waits_for_start=any(getattr(c, "name", "") == "buttons" for c in channels),
        correction=human.correction,
    )
    teacher = HumanTeacher(desk, period, config.max_actions_per_episode, explored)
    return builder.AddNamedSystem("human_teacher", teacher)
