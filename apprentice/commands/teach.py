"""``apprentice teach``: a person teaches the robot live, by clicking, typing or speaking.

One learning run (SARSA, as in every experiment) with a ``HumanTeacher`` in the artificial
teacher's place. The robot is drawn in Meshcat (the symbolic table, or the Baxter station); the
teaching page's URL is printed: it shows the Meshcat view beside the decision on show, the
countdown and the buttons (one per action class, with keyboard shortcuts, plus pause, resume,
go on and stop), and the session starts when it connects. Lines typed in this terminal are
another channel (alone, the session starts at once); WAV files put in ``--listen DIR`` a
third; ``--microphone`` a fourth. On each decision the robot waits ``--pace`` seconds for
advice (or until advised). The records go to ``--out`` row by row (see
``apprentice.teaching``).
"""

import argparse

from apprentice.commands.reproduce import add_config_arguments
from apprentice.systems.errors import UsageError
from apprentice.systems.learning.human_teacher import (
    DEFAULT_PACE,
    MAX_PACE,
    UNTIL_ADVISED,
    check_pace,
)


def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument(
        "--robot",
        choices=("symbolic", "baxter"),
        default="symbolic",
        help="the robot (default symbolic: a drawing of the table)",
    )
    parser.add_argument("--episodes", type=int, default=20, help="episodes to teach (default 20)")
    parser.add_argument(
        "--pace",
        default=str(DEFAULT_PACE),
        metavar="SECONDS",
        help=f"how long the robot waits for advice on each decision, 0 (no waiting) to "
        f"{MAX_PACE:g} s, or {UNTIL_ADVISED} (wait until advised; 'go on' lets it decide "
        f"alone); default {DEFAULT_PACE:g}, from human reaction times (see the README)",
    )
    parser.add_argument(
        "--participant",
        default="",
        metavar="ID",
        help="the participant's id, kept in session.json (default empty)",
    )
    parser.add_argument(
        "--out",
        metavar="DIR",
        default="results/teach",
        help="where the session's records go (session.json, decisions.csv, advice.csv, "
        "events.csv, heard/, qtables/, ...; default results/teach; must not hold a "
        "session already)",
    )
    parser.add_argument(
        "--channels",
        default="buttons,keyboard",
        help="comma-separated channels to listen on: buttons, keyboard, "
        "voice, microphone, scripted (default buttons,keyboard)",
    )
    parser.add_argument(
        "--listen",
        metavar="DIR",
        help="folder to watch for WAV files, one utterance each (adds the voice channel)",
    )
    parser.add_argument(
        "--microphone",
        nargs="?",
        const="",
        metavar="DEVICE",
        help="listen on a microphone through sounddevice (optional extra; "
        "DEVICE as `python -m sounddevice` lists; default device)",
    )
    parser.add_argument(
        "--seed",
        type=int,
        default=0,
        help="the seed of the learner's own random choices (default 0)",
    )
    add_config_arguments(parser, "scenario YAML for the learner and robot settings")


def _channels(args) -> list[str]:
    channels = [name.strip() for name in args.channels.split(",") if name.strip()]
    if args.listen and "voice" not in channels:
        channels.append("voice")
    if args.microphone is not None and "microphone" not in channels:
        channels.append("microphone")
    if "voice" in channels and not args.listen:
        raise UsageError("the voice channel needs --listen DIR (the folder to watch for WAV files)")
    return channels


def _config(args):
    from apprentice.diagrams.config import ConfigError, SetupConfig, load_config

    if args.episodes < 1:
        raise UsageError(f"--episodes {args.episodes} must be at least 1")
    try:
        pace = check_pace(args.pace)
    except UsageError:
        raise UsageError(
            f"--pace {args.pace!r} is invalid: give the seconds the robot waits for advice "
            f"on each decision, 0 to {MAX_PACE:g}, or {UNTIL_ADVISED}"
        ) from None
    until_advised = pace == UNTIL_ADVISED
    overrides = list(args.overrides) + [
        f"robot={args.robot}",
        "runs=1",
        "runs_per_task=1",
        f"episodes={args.episodes}",
        f"seed={args.seed}",
        "teacher.kind=human",
        f"teacher.human.pace={0.0 if until_advised else pace}",
        f"teacher.human.until_advised={str(until_advised).lower()}",
        f"teacher.human.channels=[{','.join(_channels(args))}]",
    ]
    if args.listen:
        overrides.append(f"teacher.human.listen={args.listen}")
    if args.microphone:
        overrides.append(f"teacher.human.microphone_device={args.microphone}")
    try:
        config = load_config(args.scenario, overrides)
    except ConfigError as error:
        raise UsageError(str(error)) from None
    config.setups = [SetupConfig(name="teach")]
    return config


def run(args: argparse.Namespace) -> int:
    config = _config(args)
    from pydrake.geometry import Meshcat

    from apprentice.teaching import TeachingSession

    meshcat = Meshcat()
    print(f"Meshcat (the robot's view alone): {meshcat.web_url()}", flush=True)

    def announce(text: str) -> None:
        print(text, flush=True)

    session = TeachingSession(
        config, args.out, meshcat=meshcat, announce=announce, participant=args.participant
    )
    human = config.teacher.human
    wait = "until advised" if human.until_advised else f"{human.pace:g} s"
    print(
        f"listening on: {', '.join(human.channels)}; the robot waits {wait} for advice on "
        f"each decision; Ctrl-C or the stop button ends the session",
        flush=True,
    )
    result = session.run()
    actions = " ".join(str(int(count)) for count in result.episode_actions)
    print(
        f"{len(result.episode_actions)} episode(s) finished ({result.ended}); actions per "
        f"episode: {actions or '-'}",
        flush=True,
    )
    fates = {}
    for record in result.records.advice:
        fates[record.fate] = fates.get(record.fate, 0) + 1
    counted = ", ".join(f"{fate} {count}" for fate, count in sorted(fates.items())) or "none"
    print(
        f"advice understood: {result.advice}, followed: {result.followed} (fates: {counted}); "
        f"records: {result.out}",
        flush=True,
    )
    if result.ended == "interrupted":
        raise KeyboardInterrupt(f"the records up to their last row are kept in {result.out}/")
    return 0
