"""The speech path between the teacher and the learner: TeacherVoice -> Microphone ->
SpeechRecognizer, built from an experiment's ``hearing`` config (see ``speech_settings``).

``AddSpeechHearing`` adds the three systems for one set-up (its microphone and placement) and
returns the "advice" input and the "heard" output, the same ports the recognition channel has.
``PlainSpeechHearing`` chains the same cores as one function, for the plain reference loop.
"""

from __future__ import annotations

import typing

import numpy as np
from pydrake.systems.framework import DiagramBuilder, InputPort, OutputPort

from apprentice.diagrams.config import ExperimentConfig, SetupConfig
from apprentice.diagrams.speech_settings import load_replay_table, speech_settings
from apprentice.systems.speech.microphone_model import shared_model
from apprentice.systems.speech.spoken_advice import capture, hear_cached, hear_live, speak
from apprentice.systems.speech.voices import shared_synthesizer
from apprentice.systems.task.messages import Advice, HeardInstruction


def PlainSpeechHearing(
    config: ExperimentConfig, setup: SetupConfig, run_keys: np.ndarray
) -> typing.Callable[[Advice], HeardInstruction]:
    """The speech path as one plain function of the advice (the cores of the three systems
    chained, no Diagram), for the reference loop that checks the Diagram."""
    settings = speech_settings(config.hearing)
    keys = np.asarray(run_keys, dtype=np.uint64)
    if settings.live:
        synthesizer = shared_synthesizer(settings.instructions)
        model = shared_model(setup.microphone, setup.placement)

        def hear(advice: Advice) -> HeardInstruction:
            utterance = speak(
                settings.instructions,
                len(settings.voices),
                settings.noise_draws,
                keys,
                advice,
                synthesizer,
                settings.voices,
            )
            return hear_live(settings.decoder, settings.matcher, capture(model, keys, utterance))

        return hear
    table = load_replay_table(settings, setup.microphone, setup.placement)
    return lambda advice: hear_cached(
        table,
        speak(settings.instructions, len(settings.voices), settings.noise_draws, keys, advice),
    )


def AddSpeechHearing(
    builder: DiagramBuilder, config: ExperimentConfig, setup: SetupConfig, run_keys: np.ndarray
) -> tuple[InputPort, OutputPort]:
    """Add TeacherVoice, Microphone and SpeechRecognizer for ``setup``'s microphone and
    placement; return the voice's "advice" input and the recogniser's "heard" output."""
    from apprentice.systems.speech.microphone import Microphone
    from apprentice.systems.speech.speech_recognizer import SpeechRecognizer
    from apprentice.systems.speech.teacher_voice import TeacherVoice

    settings = speech_settings(config.hearing)
    keys = np.asarray(run_keys, dtype=np.uint64)
    voice = builder.AddNamedSystem(
        "teacher_voice",
        TeacherVoice(
            settings.instructions, settings.voices, settings.noise_draws, keys, live=settings.live
        ),
    )
    microphone = builder.AddNamedSystem(
        f"microphone_{setup.microphone}_{setup.placement}",
        Microphone(setup.microphone, setup.placement, keys, live=settings.live),
    )
    if settings.live:
        recognizer = SpeechRecognizer.live(settings.decoder, settings.matcher, len(keys))
    else:
        table = load_replay_table(settings, setup.microphone, setup.placement)
        recognizer = SpeechRecognizer.cached(table, len(keys))
    recognizer = builder.AddNamedSystem("speech_recognizer", recognizer)
    builder.Connect(voice.GetOutputPort("utterance"), microphone.GetInputPort("utterance"))
    builder.Connect(microphone.GetOutputPort("captured"), recognizer.GetInputPort("captured"))
    return voice.GetInputPort("advice"), recognizer.GetOutputPort("heard")
