"""How well free instructions are understood, typed and spoken, beside the 33 sentences.

    python benchmarks/free_instructions.py                      # held-out test set, 5 voices
    python benchmarks/free_instructions.py --voices piper:joe   # one voice (a few minutes)

The texts come from a set file (default the held-out ``benchmarks/data/free_instructions_test
.yaml``, written before the understanding was tuned and never tuned on; the tuning set is
``tests/systems/speech/free_instructions_tuning.yaml``): action class -> texts, and ``not an
instruction`` -> texts that must be refused.

1. Typed: ``InstructionUnderstanding.understand_text`` on every text. Goals: instructions at
   least 95 % right class, not-instructions at least 90 % refused. The 33 sentences beside.
2. Spoken: every text and every one of the 33 sentences rendered by each voice (piper joe and
   the flite voices), captured by the emulated headset at its normal distance (noise draw 0),
   decoded once (pocketsphinx, generic model, 10 distinct best); the same 10-best lists are
   then understood twice: by the phonetic matcher alone (the speech path as it was: the
   nearest sentence always wins) and by ``understand_hypotheses`` (phonetic match first, free
   understanding where it is not confident). Goal: spoken free instructions at least 85 %
   right class; the 33 sentences no worse than with the matcher alone.

``--hypotheses-cache FILE`` keeps the decoded 10-best lists (keyed by text, voice,
microphone and decoder settings) so a rerun only re-scores them. The machine and its load are
printed first: name them beside any figure quoted.
"""

from __future__ import annotations

import argparse
import gzip
import json
import time
from pathlib import Path

from calibration import print_calibration

from apprentice.systems.speech.instructions import load_instructions
from apprentice.systems.speech.microphone_model import MicrophoneModel, noise_generator
from apprentice.systems.speech.speech_decoder import SpeechDecoder
from apprentice.systems.speech.understanding import InstructionUnderstanding, load_free_instructions
from apprentice.systems.speech.voices import Synthesizer
from apprentice.systems.task.task_model import ACTIONS

DEFAULT_SET = Path(__file__).resolve().parent / "data" / "free_instructions_test.yaml"
VOICES = ("piper:joe", "flite:slt", "flite:rms", "flite:awb", "flite:kal16")
SAVE_EVERY = 25
"""Decoded lists between two saves of the hypotheses cache (a killed run keeps the rest)."""


def percent(hits: int, total: int) -> str:
    return f"{100 * hits / total:5.1f} % ({hits}/{total})" if total else "  n/a"


class Hypotheses:
    """Decoded 10-best lists of spoken texts, kept in an optional JSON file between runs."""

    def __init__(self, path: Path | None, decoder: SpeechDecoder, synthesizer: Synthesizer):
        self.path, self.decoder, self.synthesizer = path, decoder, synthesizer
        self.table: dict[str, list[str]] = {}
        if path is not None and path.exists():
            with gzip.open(path, "rt") as stream:
                self.table = json.load(stream)
        self.decoded = self.saved = 0

    def get(self, text: str, voice: str, microphone: MicrophoneModel) -> list[str]:
        key = json.dumps([text, voice, microphone.key, self.decoder.settings_key])
        if key not in self.table:
            clean = self.synthesizer.render(text, voice)
            captured = microphone.capture(
                clean, noise_generator("free instructions", text, voice, microphone.key, 0)
            )
            self.table[key] = list(self.decoder.decode(captured).hypotheses)
            self.decoded += 1
            if self.decoded % SAVE_EVERY == 0:
                self.save()
        return self.table[key]

    def save(self) -> None:
        """Write the table if anything new was decoded (bytes stable: no gzip time stamp)."""
        if self.path is None or self.decoded == self.saved:
            return
        from apprentice.systems.atomic_file import write_atomically

        write_atomically(self.path, gzip.compress(json.dumps(self.table).encode(), mtime=0))
        self.saved = self.decoded


def typed(understanding: InstructionUnderstanding, items, instructions) -> list[str]:
    right = sum(understanding.understand_text(t).action == a for t, a in items if a is not None)
    refused = sum(understanding.understand_text(t).action is None for t, a in items if a is None)
    sentences = sum(
        understanding.understand_text(s).action == c
        for s, c in zip(instructions.sentences, instructions.classes)
    )
    n_free = sum(a is not None for _, a in items)
    return [
        f"typed free instructions, right class: {percent(right, n_free)}   (goal >= 95 %)",
        f"typed not-instructions, refused:     {percent(refused, len(items) - n_free)}"
        "   (goal >= 90 %)",
        f"typed 33 sentences, right class:     {percent(sentences, len(instructions.sentences))}",
    ]


def spoken(understanding, hypotheses: Hypotheses, items, instructions, voices, show: bool):
    microphone = MicrophoneModel("headset", "normal")
    matcher = understanding.matcher
    groups = {
        "free instructions": [(t, a) for t, a in items if a is not None],
        "33 sentences": list(zip(instructions.sentences, instructions.classes)),
        "not-instructions": [(t, a) for t, a in items if a is None],
    }
    lines, failures = [], []
    for name, group in groups.items():
        old = new = 0
        per_voice = {}
        for voice in voices:
            hits = 0
            for text, action in group:
                heard = hypotheses.get(text, voice, microphone)
                phonetic = matcher.match(heard).action if heard else -1
                result = understanding.understand_hypotheses(heard)
                if action is None:
                    old += phonetic < 0
                    ok = result.action is None
                else:
                    old += phonetic == action
                    ok = result.action == action
                new += ok
                hits += ok
                if not ok and show:
                    failures.append(
                        f"  {voice:<12} {text!r} -> {result.action} "
                        f"({result.confidence:.2f}, {result.reason}) {heard[:3]}"
                    )
            per_voice[voice] = hits / len(group)
        total = len(group) * len(voices)
        what = "refused" if name == "not-instructions" else "right class"
        goal = {
            "free instructions": "   (goal >= 85 %)",
            "33 sentences": "   (goal: no worse than the matcher alone)",
        }.get(name, "")
        lines.append(
            f"spoken {name}, {what}: phonetic matcher alone {percent(old, total)}, "
            f"with free understanding {percent(new, total)}{goal}"
        )
        lines.append(
            "    per voice: " + ", ".join(f"{v} {100 * r:.1f} %" for v, r in per_voice.items())
        )
    return lines, failures


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--set", type=Path, default=DEFAULT_SET, help="the set file")
    parser.add_argument("--voices", nargs="+", default=list(VOICES))
    parser.add_argument("--hypotheses-cache", type=Path, default=None, metavar="FILE.json.gz")
    parser.add_argument("--typed-only", action="store_true", help="skip the spoken part")
    parser.add_argument("--show-failures", action="store_true")
    args = parser.parse_args()
    print_calibration()
    instructions = load_instructions()
    understanding = InstructionUnderstanding(instructions)
    items = load_free_instructions(args.set)
    n_free = sum(a is not None for _, a in items)
    print(f"set {args.set}: {n_free} instructions, {len(items) - n_free} not-instructions")
    for line in typed(understanding, items, instructions):
        print(line)
    if args.show_failures:
        for text, action in items:
            result = understanding.understand_text(text)
            if result.action != action:
                expected = ACTIONS[action] if action is not None else "refused"
                print(f"  typed {text!r}: expected {expected}, got {result}")
    if args.typed_only:
        return
    started = time.perf_counter()
    decoder = SpeechDecoder(instructions, "generic")
    hypotheses = Hypotheses(args.hypotheses_cache, decoder, Synthesizer(instructions))
    try:
        lines, failures = spoken(
            understanding, hypotheses, items, instructions, args.voices, args.show_failures
        )
    finally:
        hypotheses.save()
    print(
        f"spoken through the headset at normal distance, voices {', '.join(args.voices)}; "
        f"{hypotheses.decoded} utterances decoded in {time.perf_counter() - started:.0f} s"
    )
    for line in lines + failures:
        print(line)


if __name__ == "__main__":
    main()
