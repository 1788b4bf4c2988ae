"""The speech path between the teacher and the learner: TeacherVoice -> Microphone ->
SpeechRecognizer, built from an experiment's ``hearing`` config.

``AddSpeechHearing`` adds the three systems for one set-up (its microphone and placement) and
returns the "advice" input and the "heard" output, the same ports the recognition channel has.
``PlainSpeechHearing`` chains the same cores as one function, for the plain reference loop.
``SpeechSettings`` gathers what the config says about speech (sentences, voices, recogniser,
matcher, cache); ``pool_sentence_accuracy`` reads S_acc for a microphone and placement from
the speech cache, the figure to print beside the paper's I = L x C x S_acc.
"""

from __future__ import annotations

import dataclasses
import functools
import typing
from pathlib import Path

import numpy as np
from pydrake.systems.framework import DiagramBuilder, InputPort, OutputPort

from apprentice.diagrams.config import ExperimentConfig, HearingConfig, SetupConfig
from apprentice.systems.speech.instructions import Instructions, load_instructions
from apprentice.systems.speech.microphone_model import microphone_key, shared_model
from apprentice.systems.speech.phonetic_matcher import PhoneticMatcher
from apprentice.systems.speech.speech_cache import (
    DEFAULT_CACHE,
    ReplayTable,
    SpeechCache,
    replay_table,
)
from apprentice.systems.speech.speech_decoder import SpeechDecoder
from apprentice.systems.speech.spoken_advice import capture, hear_cached, hear_live, speak
from apprentice.systems.speech.voices import check_voice, shared_synthesizer
from apprentice.systems.task.messages import Advice, HeardInstruction


@dataclasses.dataclass(frozen=True)
class SpeechSettings:
    """The speech-path parts an experiment's hearing config selects."""

    instructions: Instructions
    voices: tuple[str, ...]
    noise_draws: int
    decoder: SpeechDecoder
    matcher: PhoneticMatcher
    cache_path: Path
    live: bool

    def microphone_key(self, microphone: str, placement: str) -> str:
        return microphone_key(microphone, placement)


def speech_settings(hearing: HearingConfig) -> SpeechSettings:
    """The sentences, voices, recogniser, matcher and cache file of a hearing config."""
    instructions = load_instructions()
    return SpeechSettings(
        instructions=instructions,
        voices=tuple(hearing.voices),
        noise_draws=hearing.noise_draws,
        decoder=SpeechDecoder(instructions, hearing.language_model),
        matcher=PhoneticMatcher(instructions, rejection_threshold=hearing.rejection_threshold),
        cache_path=Path(hearing.speech_cache) if hearing.speech_cache else DEFAULT_CACHE,
        live=hearing.speech == "live",
    )


@functools.lru_cache(maxsize=8)
def _cache(path: Path) -> SpeechCache:
    return SpeechCache.load(path)


def load_replay_table(settings: SpeechSettings, microphone: str, placement: str) -> ReplayTable:
    """The pool's recognitions for a microphone and placement (SpeechCacheError if missing),
    matched once per process for each distinct set of settings."""
    key = (settings.cache_path, settings.voices, settings.noise_draws,
           settings.decoder.settings_key, settings.matcher.distance,
           settings.matcher.rejection_threshold, settings.microphone_key(microphone, placement))
    if key not in _REPLAY_TABLES:
        _REPLAY_TABLES[key] = replay_table(
            _cache(settings.cache_path), settings.instructions, settings.voices, key[-1],
            settings.noise_draws, settings.decoder.settings_key, settings.matcher)
    return _REPLAY_TABLES[key]


_REPLAY_TABLES: dict[tuple, ReplayTable] = {}


def check_speech_hearing(config: ExperimentConfig) -> None:
    """Fail early, before any worker starts, if the speech path of ``config`` cannot run: a
    pool missing from the cache (cached mode) or a voice that cannot be rendered (live mode).
    Raises ConfigError saying what to do."""
    from apprentice.diagrams.config import ConfigError
    from apprentice.systems.speech.instructions import InstructionsError
    from apprentice.systems.speech.microphone_model import MicrophoneError
    from apprentice.systems.speech.speech_cache import SpeechCacheError
    from apprentice.systems.speech.voices import VoiceError

    try:
        settings = speech_settings(config.hearing)
    except InstructionsError as error:
        raise ConfigError(f"hearing: {error}") from None
    for setup in config.setups:
        if not setup.teacher:
            continue
        try:
            if settings.live:
                for voice in settings.voices:
                    check_voice(voice, settings.instructions)
            else:
                load_replay_table(settings, setup.microphone, setup.placement)
        except (SpeechCacheError, VoiceError, MicrophoneError) as error:
            raise ConfigError(f"hearing ({setup.name}): {error}") from None


def pool_sentence_accuracy(config: ExperimentConfig, microphone: str, placement: str) -> float:
    """S_acc measured on the speech pool of ``config.hearing`` for a microphone and placement:
    the fraction of utterances (sentence x voice x noise draw) heard as their own class."""
    return load_replay_table(speech_settings(config.hearing), microphone,
                             placement).sentence_accuracy


def measured_sentence_accuracy(config: ExperimentConfig, setup: SetupConfig) -> float:
    """``pool_sentence_accuracy`` of a set-up's microphone and placement. In live mode, where
    the pool need not have been decoded, NaN if the cache lacks it (the run's own count of
    correctly heard advice still measures I)."""
    from apprentice.systems.speech.speech_cache import SpeechCacheError

    try:
        return pool_sentence_accuracy(config, setup.microphone, setup.placement)
    except SpeechCacheError:
        if config.hearing.speech == "live":
            return float("nan")
        raise


def PlainSpeechHearing(config: ExperimentConfig, setup: SetupConfig,
                       run_keys: np.ndarray) -> typing.Callable[[Advice], HeardInstruction]:
    """The speech path as one plain function of the advice (the cores of the three systems
    chained, no Diagram), for the reference loop that checks the Diagram."""
    settings = speech_settings(config.hearing)
    keys = np.asarray(run_keys, dtype=np.uint64)
    if settings.live:
        synthesizer = shared_synthesizer(settings.instructions)
        model = shared_model(setup.microphone, setup.placement)

        def hear(advice: Advice) -> HeardInstruction:
            utterance = speak(settings.instructions, len(settings.voices),
                              settings.noise_draws, keys, advice, synthesizer, settings.voices)
            return hear_live(settings.decoder, settings.matcher, capture(model, keys, utterance))
        return hear
    table = load_replay_table(settings, setup.microphone, setup.placement)
    return lambda advice: hear_cached(table, speak(settings.instructions, len(settings.voices),
                                                   settings.noise_draws, keys, advice))


def AddSpeechHearing(builder: DiagramBuilder, config: ExperimentConfig, setup: SetupConfig,
                     run_keys: np.ndarray) -> tuple[InputPort, OutputPort]:
    """Add TeacherVoice, Microphone and SpeechRecognizer for ``setup``'s microphone and
    placement; return the voice's "advice" input and the recogniser's "heard" output."""
    from apprentice.systems.speech.microphone import Microphone
    from apprentice.systems.speech.speech_recognizer import SpeechRecognizer
    from apprentice.systems.speech.teacher_voice import TeacherVoice

    settings = speech_settings(config.hearing)
    keys = np.asarray(run_keys, dtype=np.uint64)
    voice = builder.AddSystem(TeacherVoice(settings.instructions, settings.voices,
                                           settings.noise_draws, keys, live=settings.live))
    microphone = builder.AddSystem(Microphone(setup.microphone, setup.placement, keys,
                                              live=settings.live))
    if settings.live:
        recognizer = SpeechRecognizer.live(settings.decoder, settings.matcher, len(keys))
    else:
        table = load_replay_table(settings, setup.microphone, setup.placement)
        recognizer = SpeechRecognizer.cached(table, len(keys))
    recognizer = builder.AddSystem(recognizer)
    builder.Connect(voice.GetOutputPort("utterance"), microphone.GetInputPort("utterance"))
    builder.Connect(microphone.GetOutputPort("captured"), recognizer.GetInputPort("captured"))
    return voice.GetInputPort("advice"), recognizer.GetOutputPort("heard")
