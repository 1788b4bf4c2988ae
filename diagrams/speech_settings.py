"""What an experiment's ``hearing`` config selects of the speech path, and checks of it.

``SpeechSettings`` gathers the sentences, voices, recogniser, matcher and cache file;
``load_replay_table`` reads a microphone's pre-decoded pool from the speech cache;
``check_speech_hearing`` checks, before any work starts, that every IRL set-up can be heard;
``pool_sentence_accuracy`` reads S_acc for a microphone and placement from the cache, the figure
printed beside the paper's I = L x C x S_acc. The Diagram builders are in ``speech_hearing``.
"""

from __future__ import annotations

import dataclasses
import functools
from pathlib import Path

from apprentice.diagrams.config import ConfigError, ExperimentConfig, HearingConfig, SetupConfig
from apprentice.systems.speech.instructions import (
    Instructions,
    InstructionsError,
    load_instructions,
)
from apprentice.systems.speech.microphone_model import MicrophoneError, microphone_key
from apprentice.systems.speech.phonetic_matcher import PhoneticMatcher
from apprentice.systems.speech.speech_cache import (
    ReplayTable,
    SpeechCache,
    SpeechCacheError,
    open_cache,
    replay_table,
)
from apprentice.systems.speech.speech_decoder import SpeechDecoder
from apprentice.systems.speech.voices import VoiceError, check_voice


@dataclasses.dataclass(frozen=True)
class SpeechSettings:
    """The speech-path parts an experiment's hearing config selects."""

    instructions: Instructions
    voices: tuple[str, ...]
    noise_draws: int
    decoder: SpeechDecoder
    matcher: PhoneticMatcher
    cache_path: Path | None
    """``hearing.speech_cache``; None: the shipped cache under the user's (``open_cache``)."""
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
        cache_path=Path(hearing.speech_cache) if hearing.speech_cache else None,
        live=hearing.speech == "live",
    )


@functools.lru_cache(maxsize=8)
def _cache(path: Path | None) -> SpeechCache:
    return open_cache(path)


def load_replay_table(settings: SpeechSettings, microphone: str, placement: str) -> ReplayTable:
    """The pool's recognitions for a microphone and placement (SpeechCacheError if missing),
    matched once per process for each distinct set of settings."""
    key = (
        settings.cache_path,
        settings.voices,
        settings.noise_draws,
        settings.decoder.settings_key,
        settings.matcher.distance,
        settings.matcher.rejection_threshold,
        settings.microphone_key(microphone, placement),
    )
    if key not in _REPLAY_TABLES:
        _REPLAY_TABLES[key] = replay_table(
            _cache(settings.cache_path),
            settings.instructions,
            settings.voices,
            key[-1],
            settings.noise_draws,
            settings.decoder.settings_key,
            settings.matcher,
        )
    return _REPLAY_TABLES[key]


_REPLAY_TABLES: dict[tuple, ReplayTable] = {}


def check_speech_hearing(config: ExperimentConfig) -> None:
    """Fail early, before any worker starts, if the speech path of ``config`` cannot run: a
    pool missing from the cache (cached mode) or a voice that cannot be rendered (live mode).
    Raises ConfigError saying what to do."""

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
    return load_replay_table(
        speech_settings(config.hearing), microphone, placement
    ).sentence_accuracy


def measured_sentence_accuracy(config: ExperimentConfig, setup: SetupConfig) -> float:
    """``pool_sentence_accuracy`` of a set-up's microphone and placement. In live mode, where
    the pool need not have been decoded, NaN if the cache lacks it (the run's own count of
    correctly heard advice still measures I)."""

    try:
        return pool_sentence_accuracy(config, setup.microphone, setup.placement)
    except SpeechCacheError:
        if config.hearing.speech == "live":
            return float("nan")
        raise
