"""``apprentice recognize FILE.wav...``: what the robot would hear in each recording;
``apprentice recognize --text TEXT...``: what it would understand from each typed text.

Each file is converted to 16 kHz mono, decoded (10 distinct best hypotheses) and matched
phonetically to the instruction sentences; one JSON line per file:
``{"file", "sentence", "class", "confidence", "hypotheses", "failure"}``. A file that cannot be
used (unreadable, truncated, silent, clipped, white noise, NaN samples, a rate under 8 kHz, a
header announcing more than the limits of ``audio.MAX_INPUT_RATE`` etc.)
gives ``sentence`` and ``class`` null and ``failure`` the reason; it never stops the others.
Only regular files are read: a missing file, a folder or a FIFO is named as such (its
``failure``, and a line on stderr) and the exit status is then 2.
A text (``--text``, repeatable) goes through free understanding
(``systems/speech/understanding.py``); one JSON line per text:
``{"text", "class", "confidence", "reason"}``, ``class`` null when it is refused.
"""

from __future__ import annotations

import argparse
import json
import pathlib
import sys

from apprentice.systems.errors import UsageError


def add_arguments(parser: argparse.ArgumentParser) -> None:
    from apprentice.systems.speech.speech_decoder import LANGUAGE_MODELS

    parser.add_argument("files", nargs="*", metavar="FILE.wav", help="recordings to recognise")
    parser.add_argument(
        "--text",
        action="append",
        default=[],
        metavar="TEXT",
        help="a typed instruction to understand (repeat for several)",
    )
    parser.add_argument(
        "--language-model",
        default="generic",
        choices=LANGUAGE_MODELS,
        help="the recogniser's language model (default generic)",
    )
    parser.add_argument(
        "--rejection-threshold",
        type=float,
        default=0.0,
        metavar="C",
        help="hear nothing under this confidence (0..1, default 0)",
    )


def recognize_file(path: str, decoder, matcher, instructions) -> dict:
    """The JSON record of one file."""
    from apprentice.systems.speech.audio import (
        FAILURE_NAMES,
        FAILURE_NONE,
        FAILURE_OVER_LIMITS,
        FAILURE_REJECTED,
        FAILURE_UNREADABLE,
        FAILURE_WRONG_RATE,
        AudioError,
        AudioLimitError,
        read_wav,
        to_recognizer_format,
    )
    from apprentice.systems.task.task_model import ACTIONS

    record = {
        "file": path,
        "sentence": None,
        "class": None,
        "confidence": 0.0,
        "hypotheses": [],
        "failure": None,
    }
    try:
        data, rate = read_wav(path)
    except AudioLimitError as error:
        record["failure"] = FAILURE_NAMES[FAILURE_OVER_LIMITS]
        print(error, file=sys.stderr)
        return record
    except AudioError:
        record["failure"] = FAILURE_NAMES[FAILURE_UNREADABLE]
        return record
    try:
        samples = to_recognizer_format(data, rate)
    except ValueError:
        record["failure"] = FAILURE_NAMES[FAILURE_WRONG_RATE]
        return record
    recognition = decoder.decode(samples)
    record["hypotheses"] = list(recognition.hypotheses)
    if recognition.failure != FAILURE_NONE:
        record["failure"] = FAILURE_NAMES[recognition.failure]
        return record
    match = matcher.match(recognition.hypotheses)
    record["confidence"] = round(match.confidence, 4)
    if match.rejected:
        record["failure"] = FAILURE_NAMES[FAILURE_REJECTED]
        return record
    record["sentence"] = instructions.sentences[match.sentence]
    record["class"] = ACTIONS[match.action]
    return record


def understand_texts(texts: list[str], instructions) -> None:
    """One JSON line per text: what free understanding makes of it."""
    from apprentice.systems.speech.understanding import InstructionUnderstanding

    understanding = InstructionUnderstanding(instructions)
    for text in texts:
        result = understanding.understand_text(text)
        print(
            json.dumps(
                {
                    "text": text,
                    "class": result.action_name,
                    "confidence": round(result.confidence, 4),
                    "reason": result.reason,
                }
            ),
            flush=True,
        )


def run(args: argparse.Namespace) -> int:
    if not args.files and not args.text:
        raise UsageError("recognize needs WAV files or --text TEXT (or both)")
    if not 0.0 <= args.rejection_threshold <= 1.0:
        raise UsageError(f"--rejection-threshold {args.rejection_threshold} must be in [0, 1]")
    from apprentice.systems.speech.instructions import load_instructions
    from apprentice.systems.speech.phonetic_matcher import PhoneticMatcher
    from apprentice.systems.speech.speech_decoder import SpeechDecoder

    instructions = load_instructions()
    understand_texts(args.text, instructions)
    if not args.files:
        return 0
    decoder = SpeechDecoder(instructions, args.language_model)
    matcher = PhoneticMatcher(instructions, rejection_threshold=args.rejection_threshold)
    status = 0
    for path in args.files:
        problem = file_problem(path)
        if problem is None:
            record = recognize_file(path, decoder, matcher, instructions)
        else:
            record = {"file": path, "sentence": None, "class": None, "confidence": 0.0}
            record |= {"hypotheses": [], "failure": problem}
            print(f"apprentice recognize: error: {path}: {problem}", file=sys.stderr)
            status = 2
        print(json.dumps(record), flush=True)
    return status


def file_problem(path: str) -> str | None:
    """Why ``path`` is not read at all (missing, a folder, a FIFO or device, which would block
    or never end), or None for a regular file. Such a file gets its JSON line with this
    ``failure``, a line on stderr, and makes the exit status 2; the other files go on."""
    file = pathlib.Path(path)
    try:
        if file.is_file():
            return None
        if file.is_dir():
            return "a folder, not a file"
        if file.exists():
            return "not a regular file (a FIFO, socket or device); not read"
    except OSError as error:
        return error.strerror or "cannot be read"
    return "no such file"
