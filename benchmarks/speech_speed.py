"""Speed of the speech path: decoding, post-processing, the Table II corpus, cached reproduce.

    python benchmarks/speech_speed.py                 # a few minutes on one core
    python benchmarks/speech_speed.py --corpus-fraction 1.0   # the whole Table II corpus

1. Real-time factor of pocketsphinx with the generic model and 10 distinct best hypotheses:
   CPU seconds of this process (one core) per second of audio, on utterances captured by the
   emulated microphones (clean speech decodes faster than noisy). Goal at most 0.2.
2. Post-processing time per utterance: phonetic matching of a 10-best list against the 33
   sentences, over every recognition in the shipped speech cache. Goal at most 1 ms.
3. Rendering (synthesis + room + device) and decoding time of the Table II corpus (every
   sentence x voice x microphone x placement), measured on a fraction of it and scaled up when
   ``--corpus-fraction`` is under 1 (no cache is read or written).
4. What keeping recognitions independent of earlier audio costs: re-initialising pocketsphinx's
   feature extraction before an utterance (what ``SpeechDecoder.decode`` does) against building
   a fresh Decoder (``--reset-only`` measures just this).
5. The default ``apprentice reproduce`` (100 runs x 100 episodes, the paper's three set-ups)
   with the recognition channel and with cached speech, on the same machine and worker count.
   Goal: speech at most 1.5 x the channel.
"""

from __future__ import annotations

import argparse
import statistics
import tempfile
import time

import numpy as np
from calibration import print_calibration

from apprentice.diagrams.config import load_config
from apprentice.diagrams.speech_settings import _cache, speech_settings
from apprentice.models.paper_numbers import MICROPHONES, PLACEMENTS
from apprentice.systems.speech.audio import SAMPLE_RATE
from apprentice.systems.speech.microphone_model import MicrophoneModel
from apprentice.systems.speech.speech_cache import pool_entries, render_entry
from apprentice.systems.speech.voices import Synthesizer


def decoding_rtf(settings, synthesizer, utterances: int) -> dict:
    audio = []
    for index, (microphone, placement) in enumerate(
        [(m, p) for m in MICROPHONES for p in PLACEMENTS]
    ):
        model = MicrophoneModel(microphone, placement)
        for k in range(utterances // 10 + 1):
            sentence = settings.instructions.sentences[(index * 7 + k * 3) % 33]
            audio.append(render_entry(synthesizer, model, sentence, settings.voices[0], k))
    audio = audio[:utterances]
    settings.decoder.decode(audio[0])  # load the models outside the timing
    started = time.process_time()
    wall = time.perf_counter()
    for samples in audio:
        settings.decoder.decode(samples)
    cpu = time.process_time() - started
    seconds = sum(len(a) for a in audio) / SAMPLE_RATE
    return {
        "utterances": len(audio),
        "audio_s": round(seconds, 1),
        "cpu_rtf": round(cpu / seconds, 3),
        "wall_rtf": round((time.perf_counter() - wall) / seconds, 3),
    }


def postprocessing_time(settings) -> dict:
    lists = [
        entry["h"] for entry in _cache(settings.cache_path).recognitions.values() if entry["h"]
    ]
    matcher = settings.matcher
    times = []
    for hypotheses in lists:
        matcher.hypothesis_string.cache_clear()  # time the phoneme lookup too
        started = time.perf_counter()
        matcher.match(hypotheses)
        times.append(time.perf_counter() - started)
    return {
        "lists": len(lists),
        "mean_ms": round(1e3 * statistics.fmean(times), 3),
        "p95_ms": round(1e3 * float(np.quantile(times, 0.95)), 3),
    }


def corpus_time(settings, synthesizer, fraction: float) -> dict:
    entries = pool_entries(settings.instructions, settings.voices, 1)
    chosen = entries[:: max(int(round(1 / fraction)), 1)]
    render = decode = 0.0
    for microphone in MICROPHONES:
        for placement in PLACEMENTS:
            model = MicrophoneModel(microphone, placement)
            for entry in chosen:
                started = time.perf_counter()
                samples = render_entry(
                    synthesizer,
                    model,
                    settings.instructions.sentences[entry.sentence],
                    settings.voices[entry.voice],
                    entry.draw,
                )
                middle = time.perf_counter()
                settings.decoder.decode(samples)
                render += middle - started
                decode += time.perf_counter() - middle
    scale = len(entries) / len(chosen)
    total = len(entries) * len(MICROPHONES) * len(PLACEMENTS)
    return {
        "utterances": total,
        "measured": len(chosen) * len(MICROPHONES) * len(PLACEMENTS),
        "render_s": round(render * scale, 1),
        "decode_s": round(decode * scale, 1),
        "total_min": round((render + decode) * scale / 60, 2),
    }


def reset_cost(settings) -> dict:
    """CPU ms of ``Decoder.reinit_feat`` (1000 calls) and of a fresh Decoder (3 builds)."""
    decoder = settings.decoder._build()
    started = time.process_time()
    for _ in range(1000):
        decoder.reinit_feat()
    reinit = (time.process_time() - started) / 1000
    started = time.process_time()
    for _ in range(3):
        settings.decoder._build()
    fresh = (time.process_time() - started) / 3
    return {"reinit_feat_ms": round(1e3 * reinit, 4), "fresh_decoder_ms": round(1e3 * fresh, 1)}


def reproduce_time(workers: int) -> dict:
    from apprentice.experiment import reproduce

    seconds = {}
    for mode in ("channel", "speech"):
        config = load_config(overrides=[f"hearing.mode={mode}"])
        with tempfile.TemporaryDirectory() as out:
            started = time.perf_counter()
            reproduce(config, out, workers, progress=False)
            seconds[mode] = round(time.perf_counter() - started, 2)
    seconds["ratio"] = round(seconds["speech"] / seconds["channel"], 2)
    return seconds


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--rtf-utterances", type=int, default=40)
    parser.add_argument("--corpus-fraction", type=float, default=0.1)
    parser.add_argument("--workers", type=int, default=2)
    parser.add_argument("--skip-reproduce", action="store_true")
    parser.add_argument(
        "--reset-only", action="store_true", help="measure only the decoder reset (4.)"
    )
    args = parser.parse_args()
    print_calibration()
    settings = speech_settings(load_config(overrides=["hearing.mode=speech"]).hearing)
    print("decoder reset per utterance vs a fresh decoder (CPU):", reset_cost(settings))
    if args.reset_only:
        return
    synthesizer = Synthesizer(settings.instructions)
    print(
        "decoding (generic LM, 10-best, one core):",
        decoding_rtf(settings, synthesizer, args.rtf_utterances),
    )
    print("post-processing per utterance:", postprocessing_time(settings))
    print(
        f"Table II corpus, voices {', '.join(settings.voices)}:",
        corpus_time(settings, synthesizer, args.corpus_fraction),
    )
    if not args.skip_reproduce:
        print(f"default reproduce, {args.workers} workers (s):", reproduce_time(args.workers))


if __name__ == "__main__":
    main()
