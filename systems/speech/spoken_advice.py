"""The plain cores of the speech path's three systems, vectorised over runs.

``speak`` turns the teacher's advice into utterances (which sentence of the advised class, which
voice, which noise draw; the waveform too in live mode); ``capture`` passes them through a
microphone; ``hear_cached`` and ``hear_live`` turn captured utterances into what the robot
hears. All randomness comes from ``counter_rng`` keyed by the run and the advice's step, on
streams 16-19 (clear of the learner's and teacher's 0-15), so each function is a pure function
of its inputs, as Drake's output caching assumes.
"""

from __future__ import annotations

import dataclasses
import functools

import numpy as np

from apprentice.systems.speech.audio import FAILURE_NONE, FAILURE_REJECTED
from apprentice.systems.speech.instructions import Instructions
from apprentice.systems.speech.microphone_model import MicrophoneModel, noise_generator
from apprentice.systems.speech.phonetic_matcher import PhoneticMatcher
from apprentice.systems.speech.speech_cache import ReplayTable
from apprentice.systems.speech.speech_decoder import SpeechDecoder
from apprentice.systems.speech.voices import Synthesizer
from apprentice.systems.task import counter_rng
from apprentice.systems.task.messages import NO_ACTION, Advice, HeardInstruction

STREAM_SENTENCE = 16
STREAM_VOICE = 17
STREAM_DRAW = 18
STREAM_NOISE = 19


@dataclasses.dataclass(frozen=True)
class Utterance:
    """teacher voice -> microphone -> recogniser: what is said in each run (batched).

    ``sentence`` indexes the instruction list (-1: nothing said); ``voice`` the voice list;
    ``draw`` the pool's noise draw (cached mode); ``intended`` and ``correct`` carry the
    advice along (ground truth for measuring, never used to recognise); ``audio`` holds, in
    live mode, one 16 kHz waveform per run (None where nothing is said); it is empty in cached
    mode.
    """

    sentence: np.ndarray
    voice: np.ndarray
    draw: np.ndarray
    intended: np.ndarray
    correct: np.ndarray
    step: np.ndarray
    audio: tuple

    @staticmethod
    def silent(runs: int) -> Utterance:
        none = np.full(runs, -1, dtype=np.int64)
        return Utterance(
            sentence=none,
            voice=none,
            draw=none,
            intended=none,
            correct=np.zeros(runs, bool),
            step=none,
            audio=(),
        )


def sentence_table(instructions: Instructions) -> tuple[np.ndarray, np.ndarray]:
    """Per action class, its sentence indices (padded with -1) and how many there are."""
    counts = np.array([len(options) for options in instructions.by_class], dtype=np.int64)
    table = np.full((len(counts), counts.max()), -1, dtype=np.int64)
    for action, options in enumerate(instructions.by_class):
        table[action, : len(options)] = options
    return table, counts


def speak(
    instructions: Instructions,
    voices: int,
    draws: int,
    keys: np.ndarray,
    advice: Advice,
    synthesizer: Synthesizer | None = None,
    voice_names: tuple[str, ...] = (),
) -> Utterance:
    """Pick a sentence of the advised class, a voice and a noise draw for every advised run;
    render the waveform too when a ``synthesizer`` is given (live mode, else ``audio`` is
    empty)."""
    said = advice.action >= 0
    runs = len(said)
    if not np.count_nonzero(said):  # (a direct C call: ndarray.any() wraps it in Python)
        return dataclasses.replace(
            Utterance.silent(runs),
            step=advice.step,
            audio=(None,) * runs if synthesizer is not None else (),
        )
    # Drawn for every run (each run's numbers depend only on its key and step) and kept where
    # something is said: fewer array operations than gathering the speaking runs first.
    u = counter_rng.uniform_streams(keys, advice.step, (STREAM_SENTENCE, STREAM_VOICE, STREAM_DRAW))
    table, counts = _sentence_table(instructions)
    action = np.maximum(advice.action, 0)
    count = counts[action]
    pick = np.minimum((u[0] * count).astype(np.int64), count - 1)
    sentence = np.where(said, table[action, pick], -1)
    voice = np.where(said, np.minimum((u[1] * voices).astype(np.int64), voices - 1), -1)
    draw = np.where(said, np.minimum((u[2] * draws).astype(np.int64), draws - 1), -1)
    audio: list = []
    if synthesizer is not None:
        audio = [None] * runs
        for run in np.flatnonzero(said):
            audio[run] = synthesizer.render(
                instructions.sentences[sentence[run]], voice_names[voice[run]]
            )
    return Utterance(
        sentence=sentence,
        voice=voice,
        draw=draw,
        intended=np.where(said, advice.action, -1),
        correct=said & advice.correct,
        step=advice.step,
        audio=tuple(audio),
    )


_sentence_table = functools.lru_cache(maxsize=8)(sentence_table)


def capture(model: MicrophoneModel, keys: np.ndarray, utterance: Utterance) -> Utterance:
    """Live mode: every waveform as the microphone hears it, with a fresh noise realisation per
    run and step."""
    captured = list(utterance.audio)
    for run, samples in enumerate(utterance.audio):
        if samples is not None:
            seed = counter_rng.uniform(
                keys[run : run + 1], utterance.step[run : run + 1], STREAM_NOISE
            )[0]
            captured[run] = model.capture(samples, noise_generator("live", model.key, seed))
    return dataclasses.replace(utterance, audio=tuple(captured))


def _heard(
    utterance: Utterance, action: np.ndarray, confidence: np.ndarray, failure: np.ndarray
) -> HeardInstruction:
    return HeardInstruction(
        action=action,
        confidence=confidence,
        failure=failure,
        correct=utterance.correct & (action == utterance.intended),
        step=utterance.step.copy(),
    )


def hear_cached(table: ReplayTable, utterance: Utterance) -> HeardInstruction:
    """Cached mode: look every run's utterance up in the pool's replay table."""
    said = utterance.sentence >= 0
    if not np.count_nonzero(said):
        runs = len(said)
        return _heard(
            utterance,
            np.full(runs, NO_ACTION, dtype=np.int64),
            np.zeros(runs),
            np.zeros(runs, dtype=np.int64),
        )
    index = (
        np.where(said, utterance.sentence, 0),
        np.where(said, utterance.voice, 0),
        np.where(said, utterance.draw, 0),
    )
    action = np.where(said, table.action[index], NO_ACTION).astype(np.int64)
    confidence = np.where(said, table.confidence[index], 0.0)
    failure = np.where(said, table.failure[index], FAILURE_NONE).astype(np.int64)
    return _heard(utterance, action, confidence, failure)


def hear_live(
    decoder: SpeechDecoder, matcher: PhoneticMatcher, utterance: Utterance
) -> HeardInstruction:
    """Live mode: decode every captured waveform and match its n-best list."""
    runs = len(utterance.sentence)
    action = np.full(runs, NO_ACTION, dtype=np.int64)
    confidence = np.zeros(runs)
    failure = np.zeros(runs, dtype=np.int64)
    for run, samples in enumerate(utterance.audio):
        if samples is None:
            continue
        recognition = decoder.decode(samples)
        if recognition.failure != FAILURE_NONE:
            failure[run] = recognition.failure
            continue
        match = matcher.match(recognition.hypotheses)
        confidence[run] = match.confidence
        if match.rejected:
            failure[run] = FAILURE_REJECTED
        else:
            action[run] = match.action
    return _heard(utterance, action, confidence, failure)
