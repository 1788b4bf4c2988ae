"""``apprentice build-speech-cache``: render and decode the utterance pools, save the cache.

The corpora: ``reproduce`` (every sentence x voice x noise draw for each IRL set-up's microphone
and placement, what ``apprentice reproduce`` replays with ``hearing.mode=speech``) and
``table2`` (every sentence x voice, draw 0, for all five microphones at both placements, what
``apprentice asr-eval`` reads); ``all`` is both, ``every-pool`` the pool of every microphone at
both placements with ``hearing.noise_draws`` draws (what the shipped cache holds). Only entries
the cache lacks are decoded, and the file is saved after every sentence, so a killed build
resumes where it stopped. ``--verify N`` re-renders N entries per pool and drops those whose
audio hash changed (a machine whose synthesis differs), so they are decoded again; espeak-ng
entries are not checked (its samples vary from call to call).

The cache written is the user's own (``speech_cache.user_cache_path``: under
``$XDG_CACHE_HOME/apprentice``, by default ``~/.cache/apprentice``; it starts from the shipped
entries), or ``--out FILE``, or ``hearing.speech_cache``. Only ``--package-cache`` writes the
package's own ``models/speech_cache.json.gz``: the maintainers' rebuild of the shipped cache.
"""

from __future__ import annotations

import argparse

from apprentice.systems.errors import UsageError

CORPORA = ("reproduce", "table2", "all", "every-pool")


def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("--scenario", metavar="FILE", help="scenario YAML (default: the paper's)")
    parser.add_argument(
        "--set",
        metavar="FIELD=VALUE",
        action="append",
        default=[],
        help="override a config field, e.g. --set hearing.noise_draws=5",
    )
    parser.add_argument(
        "--corpus", choices=CORPORA, default="all", help="which pools to build (default all)"
    )
    parser.add_argument(
        "--verify",
        type=int,
        default=0,
        metavar="N",
        help="re-render N entries per pool and re-decode any whose audio "
        "changed (default 0; espeak-ng entries are not checked)",
    )
    where = parser.add_mutually_exclusive_group()
    where.add_argument(
        "--out",
        metavar="FILE",
        help="the cache file to extend (default: your cache under "
        "$XDG_CACHE_HOME/apprentice, ~/.cache/apprentice if unset)",
    )
    where.add_argument(
        "--package-cache",
        action="store_true",
        help="write the package's own models/speech_cache.json.gz (the "
        "maintainers' rebuild of the shipped cache)",
    )
    parser.add_argument("--quiet", action="store_true", help="no progress bar")


def cache_file(out: str | None, package_cache: bool, hearing_cache: str):
    """The cache file a command reads and extends: ``--out``, ``--package-cache``'s shipped
    file or ``hearing.speech_cache``; None for the user's cache over the shipped entries."""
    from pathlib import Path

    from apprentice.systems.speech.speech_cache import SHIPPED_CACHE

    chosen = [
        name
        for name, given in (
            ("--out", out),
            ("--package-cache", package_cache),
            ("hearing.speech_cache", hearing_cache),
        )
        if given
    ]
    if len(chosen) > 1:
        raise UsageError(f"{' and '.join(chosen)} both name the speech cache; give one")
    if package_cache:
        return SHIPPED_CACHE
    given = out or hearing_cache
    return Path(given) if given else None


def pools(config, corpus: str) -> list[tuple[str, str, int]]:
    """(microphone, placement, noise draws) of every pool a corpus needs, without repeats."""
    from apprentice.models.paper_numbers import MICROPHONES, PLACEMENTS

    wanted: dict[tuple[str, str], int] = {}
    if corpus in ("reproduce", "all"):
        for setup in config.setups:
            if setup.teacher:
                key = (setup.microphone, setup.placement)
                wanted[key] = max(wanted.get(key, 0), config.hearing.noise_draws)
    if corpus in ("table2", "all", "every-pool"):
        draws = config.hearing.noise_draws if corpus == "every-pool" else 1
        for microphone in MICROPHONES:
            for placement in PLACEMENTS:
                wanted[(microphone, placement)] = max(wanted.get((microphone, placement), 0), draws)
    return [(m, p, d) for (m, p), d in wanted.items()]


def run(args: argparse.Namespace) -> int:
    from apprentice.diagrams.config import load_config

    if args.verify < 0:
        raise UsageError(f"--verify {args.verify} must be 0 or more")
    config = load_config(args.scenario, args.set)
    from tqdm import tqdm

    from apprentice.diagrams.speech_settings import speech_settings
    from apprentice.systems.speech.microphone_model import MicrophoneError, MicrophoneModel
    from apprentice.systems.speech.speech_cache import (
        build_pool,
        open_cache,
        pool_entries,
        verify_pool,
    )
    from apprentice.systems.speech.voices import Synthesizer, VoiceError, check_voice

    settings = speech_settings(config.hearing)
    synthesizer = Synthesizer(settings.instructions)
    cache = open_cache(cache_file(args.out, args.package_cache, config.hearing.speech_cache))
    try:
        for voice in settings.voices:
            check_voice(voice, settings.instructions)
    except VoiceError as error:
        raise UsageError(f"hearing.voices: {error}") from None
    decoded, saved = 0, False
    for microphone_name, placement, draws in pools(config, args.corpus):
        try:
            microphone = MicrophoneModel(microphone_name, placement)
        except MicrophoneError as error:
            raise UsageError(str(error)) from None
        entries = pool_entries(settings.instructions, settings.voices, draws)
        if args.verify:
            stale = verify_pool(
                cache,
                settings.instructions,
                settings.voices,
                microphone,
                entries[:: max(len(entries) // args.verify, 1)][: args.verify],
                synthesizer,
            )
            print(f"{microphone_name} {placement}: {len(stale)} re-rendered entries differ")
            if stale:
                cache.save()
                saved = True
        bar = tqdm(  # shown only for a pool that takes a while, and cleared when done
            total=len(entries),
            desc=f"{microphone_name} {placement}",
            unit="utt",
            disable=args.quiet,
            delay=0.5,
            leave=False,
        )
        per_sentence = len(settings.voices) * draws
        for start in range(0, len(entries), per_sentence):
            chunk = entries[start : start + per_sentence]
            renders = len(cache.renders)
            decoded += build_pool(
                cache,
                settings.instructions,
                settings.voices,
                microphone,
                draws,
                settings.decoder,
                synthesizer,
                entries=chunk,
            )
            if len(cache.renders) != renders:
                cache.save()
                saved = True
            bar.update(len(chunk))
        bar.close()
    if saved:
        print(f"decoded {decoded} utterance(s); written to {cache.path}")
    else:
        print(
            f"decoded 0 utterances: every one needed is already in {cache_sources(cache)}; "
            f"nothing written"
        )
    return 0


def cache_sources(cache) -> str:
    """The cache files that exist among those ``cache`` was read from."""
    files = [cache.path] + ([cache.under.path] if cache.under is not None else [])
    existing = [str(path) for path in files if path.exists()]
    return " and ".join(existing) if existing else "the caches"
