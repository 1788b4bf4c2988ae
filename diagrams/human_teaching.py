"""``AddHumanTeacher``: a person's channels and the ``HumanTeacher`` added to a Diagram.

Builds the channels that ``config.teacher.human.channels`` names (see
``HumanTeacherConfig``), with the instruction understanding of the speech path for typed and
spoken words, and a Meshcat text panel that shows the person the episode, the state, the last
action and the last advice. ``MakeCleaningDiagram`` calls it for ``teacher.kind: human``.
"""

from __future__ import annotations

import sys
import typing

import numpy as np
from pydrake.math import RigidTransform, RollPitchYaw
from pydrake.systems.framework import DiagramBuilder

from apprentice.systems.learning.advice_channels import (
    ButtonChannel,
    ChannelError,
    KeyboardChannel,
    MicrophoneChannel,
    ScriptedPerson,
    WavFolderChannel,
)
from apprentice.systems.learning.human_teacher import HumanTeacher, TeachingDesk
from apprentice.systems.task.meshcat_text import TextPanel

STATUS_PATH = "/teaching/status"


def StatusPanelPlace(config) -> tuple[RigidTransform, float, float, int]:
    """Where the status panel stands for ``config.robot`` (pose, width and height in m, font
    size), so that the robot's camera reads it: behind the symbolic table, tilted towards the
    drawing's camera; beside the Baxter station's table, turned to the station's camera."""
    if config.robot == "baxter":
        from apprentice.diagrams.baxter_recording import CAMERA_POSITION

        p_WP = np.array([0.45, -1.25, 0.25])
        to_camera = np.array(CAMERA_POSITION) - p_WP
        yaw = float(np.arctan2(-to_camera[1], -to_camera[0]))
        return RigidTransform(RollPitchYaw(0.0, 0.2, yaw), p_WP), 1.0, 0.2, 18
    return RigidTransform(RollPitchYaw(0.0, 0.55, 0.0), [0.62, 0.0, 0.42]), 1.5, 0.26, 26


def instruction_understanding():
    """The speech path's understanding of free instructions (typed text and audio)."""
    from apprentice.systems.speech.instructions import load_instructions
    from apprentice.systems.speech.understanding import InstructionUnderstanding

    return InstructionUnderstanding(load_instructions())


def MakeAdviceChannels(
    config, meshcat=None, understanding=None, stream: typing.TextIO | None = None
) -> list:
    """The channels of ``config.teacher.human`` (``stream``: the keyboard's, default stdin)."""
    human = config.teacher.human
    needs_words = {"keyboard", "voice", "microphone"} & set(human.channels)
    if needs_words and understanding is None:
        understanding = instruction_understanding()
    channels = []
    for name in human.channels:
        if name == "buttons":
            if meshcat is None:
                raise ChannelError("the buttons channel needs Meshcat (the teaching page)")
            channels.append(ButtonChannel(meshcat))
        elif name == "keyboard":
            channels.append(KeyboardChannel(stream or sys.stdin, understanding))
        elif name == "voice":
            channels.append(WavFolderChannel(human.listen, understanding))
        elif name == "microphone":
            channels.append(MicrophoneChannel(understanding, human.microphone_device or None))
        elif name == "scripted":
            channels.append(ScriptedPerson())
    return channels


def AddHumanTeacher(
    builder: DiagramBuilder,
    config,
    period: float,
    meshcat=None,
    channels: typing.Sequence | None = None,
    announce: typing.Callable[[str], None] | None = None,
) -> HumanTeacher:
    """Add a ``HumanTeacher`` (its "observation" and "command" inputs and its "heard" output
    are left to connect) listening on ``channels`` (default: the config's)."""
    if channels is None:
        channels = MakeAdviceChannels(config, meshcat)
    desk = TeachingDesk(channels, config.teacher.human.pace, announce=announce)
    status = None
    if meshcat is not None:
        X_WStatus, width, height, font_size = StatusPanelPlace(config)
        status = TextPanel(meshcat, STATUS_PATH, X_WStatus, width, height, font_size).SetText
    return builder.AddSystem(HumanTeacher(desk, period, status))
