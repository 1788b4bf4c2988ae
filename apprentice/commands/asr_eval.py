"""``apprentice asr-eval``: Table II on our speech path, beside the paper's.

Scores every microphone at both placements on the Table II corpus (each sentence once per
voice), from the speech cache; utterances the cache lacks are rendered and decoded first (with
a progress bar) and added to it. Writes ``table2.csv`` (columns microphone, placement,
utterances, wer_raw, ser_raw, wer, ser, class_error, as fractions), ``table2_by_voice.csv``
and the bar chart ``table2.png`` to ``--out`` (each written whole or not at all), and prints
the table beside the paper's. What it decodes goes to the user's speech cache (as for
``build-speech-cache``), to ``hearing.speech_cache``, or, with ``--package-cache``, to the
package's own (the maintainers' re-measurement with the shipped cache).
"""

from __future__ import annotations

import argparse
from pathlib import Path

from apprentice.systems.errors import UsageError


def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("--out", required=True, metavar="DIR", help="folder for the results")
    parser.add_argument("--scenario", metavar="FILE", help="scenario YAML (default: the paper's)")
    parser.add_argument(
        "--set",
        metavar="FIELD=VALUE",
        action="append",
        default=[],
        help="override a hearing field, e.g. --set hearing.language_model=grammar"
        " or --set 'hearing.voices=[piper:joe]'",
    )
    parser.add_argument(
        "--microphones", metavar="NAMES", help="comma-separated microphones (default: all five)"
    )
    parser.add_argument(
        "--package-cache",
        action="store_true",
        help="read and extend the package's own models/speech_cache.json.gz "
        "(maintainers); default: your cache over the shipped entries",
    )
    parser.add_argument("--quiet", action="store_true", help="no progress bar")


def run(args: argparse.Namespace) -> int:
    from apprentice.diagrams.config import load_config
    from apprentice.models.paper_numbers import MICROPHONES, PLACEMENTS

    config = load_config(args.scenario, args.set)
    from apprentice.commands.reproduce import comma_separated

    microphones = (
        comma_separated("--microphones", args.microphones, "pro1,snowflake", "microphone")
        if args.microphones is not None
        else list(MICROPHONES)
    )
    unknown = [m for m in microphones if m not in MICROPHONES]
    if unknown:
        raise UsageError(
            f"--microphones: unknown microphone {unknown[0]!r}; choose from "
            f"{', '.join(MICROPHONES)}"
        )
    from apprentice.diagrams.config import dump_config
    from apprentice.results import RunFolder

    out = Path(args.out)
    RunFolder(out, "asr-eval").claim(dump_config(config))  # refused, untouched, if not ours
    from tqdm import tqdm

    from apprentice import asr_evaluation
    from apprentice.commands.build_speech_cache import cache_file
    from apprentice.diagrams.speech_settings import speech_settings
    from apprentice.systems.speech.microphone_model import MicrophoneError, MicrophoneModel
    from apprentice.systems.speech.speech_cache import build_pool, open_cache, pool_entries
    from apprentice.systems.speech.voices import Synthesizer, VoiceError

    settings = speech_settings(config.hearing)
    cache = open_cache(cache_file(None, args.package_cache, config.hearing.speech_cache))
    synthesizer = Synthesizer(settings.instructions)
    rows, by_voice = [], []
    for microphone in microphones:
        for placement in PLACEMENTS:
            try:
                model = MicrophoneModel(microphone, placement)
            except MicrophoneError as error:
                raise UsageError(str(error)) from None
            entries = pool_entries(settings.instructions, settings.voices, 1)
            bar = tqdm(
                entries,
                desc=f"{microphone} {placement}",
                unit="utt",
                disable=args.quiet,
                leave=False,
            )
            try:
                if build_pool(
                    cache,
                    settings.instructions,
                    settings.voices,
                    model,
                    1,
                    settings.decoder,
                    synthesizer,
                    progress=lambda _total, bar=bar: bar,
                    entries=entries,
                ):
                    cache.save()
            except VoiceError as error:
                raise UsageError(f"hearing.voices: {error}") from None
            scores = asr_evaluation.evaluate(settings, cache, microphone, placement)
            rows.append({"microphone": microphone, "placement": placement, **vars(scores)})
            for index, voice in enumerate(settings.voices):
                scores = asr_evaluation.evaluate(
                    settings, cache, microphone, placement, voices=(index,)
                )
                by_voice.append(
                    {
                        "microphone": microphone,
                        "placement": placement,
                        "voice": voice,
                        **vars(scores),
                    }
                )
    asr_evaluation.write_table(rows, out / "table2.csv")
    asr_evaluation.write_table(by_voice, out / "table2_by_voice.csv")
    asr_evaluation.plot(
        rows,
        out / "table2.png",
        f"Table II on our offline path: pocketsphinx ({config.hearing.language_model}"
        f" LM), {len(settings.voices)} voice(s), emulated microphones",
    )
    print(asr_evaluation.format_beside_paper(rows))
    print(
        f"(%; ours: {len(settings.voices)} voice(s) x {len(settings.instructions.sentences)} "
        f"sentences per row; paper: one speaker)\nwrote {out / 'table2.csv'}, "
        f"{out / 'table2_by_voice.csv'}, {out / 'table2.png'}"
    )
    return 0
