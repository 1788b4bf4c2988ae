"""``apprentice replay DIR``: a recorded teaching session played again in Meshcat.

Reads the records of ``apprentice teach --out DIR`` (``apprentice.recorded_session``) and shows
every decision in its state, every piece of advice when it came (what was said, understood as
what, its fate) and every action taken, on the symbolic table or, with ``--robot baxter``, on the
Baxter station re-running the recorded actions. Live, it waits for the page to be opened, plays
the session at ``--speed`` times its pace, then leaves the recording in the page's Animations
panel until Ctrl-C; ``--html FILE`` writes the recording as one standalone page instead.
"""

from __future__ import annotations

import argparse
import math
import time
from pathlib import Path

from apprentice.systems.errors import UsageError

ROBOTS = ("symbolic", "baxter")
PAGE_WAIT = 600.0
"""How long (s) a live replay waits for its page to be opened."""


def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("folder", metavar="DIR", help="the --out folder of apprentice teach")
    parser.add_argument(
        "--robot",
        choices=ROBOTS,
        help="draw on this robot (default: the session's; baxter re-runs the actions)",
    )
    parser.add_argument(
        "--speed",
        type=float,
        default=1.0,
        help="play this many times faster than the session went (default 1)",
    )
    parser.add_argument(
        "--html", metavar="FILE", help="write the replay as one standalone HTML page and exit"
    )


def _check(args) -> None:
    if not (math.isfinite(args.speed) and 0.01 <= args.speed <= 1000):
        raise UsageError(f"--speed {args.speed:g}: give a factor between 0.01 and 1000")
    if args.html and Path(args.html).is_dir():
        raise UsageError(f"--html {args.html!r} is a folder: give a file name")


def _config(records):
    from apprentice.diagrams.config import load_config_text

    path = records.folder / "config.yaml"
    if not path.is_file():
        from apprentice.diagrams.config import ExperimentConfig

        return ExperimentConfig()
    return load_config_text(path.read_text(encoding="utf-8"))


def run(args) -> int:
    from pydrake.geometry import Meshcat

    from apprentice.recorded_session import load_session
    from apprentice.session_replay import (
        RECORDING_FPS,
        BaxterReplayScene,
        SymbolicReplayScene,
        final_frames,
        play,
        timeline,
    )

    _check(args)
    records = load_session(args.folder)
    robot = args.robot or records.robot
    if robot not in ROBOTS:
        raise UsageError(f"{args.folder}/session.json: robot {robot!r} is not one of {ROBOTS}")
    frames = final_frames(records, timeline(records))
    meshcat = Meshcat()
    live = not args.html
    if live:
        print(f"replay page: {meshcat.web_url()}", flush=True)
        print("the replay starts when the page is open", flush=True)
        deadline = time.monotonic() + PAGE_WAIT
        while meshcat.GetNumActiveConnections() == 0:
            if time.monotonic() > deadline:
                raise UsageError(f"nobody opened {meshcat.web_url()} in {PAGE_WAIT:g} s")
            time.sleep(0.2)
    sleep = time.sleep if live else None
    if robot == "baxter":
        # The station's visualizer records into the Meshcat animation from here on.
        scene = BaxterReplayScene(meshcat, frames, records, _config(records))
    else:
        meshcat.StartRecording(RECORDING_FPS, set_visualizations_while_recording=live)
        scene = SymbolicReplayScene(meshcat, frames)
    play(scene, frames, args.speed, sleep)
    meshcat.StopRecording()
    if live:  # the page has just shown it: leave it at its end until played again
        meshcat.get_mutable_recording().set_autoplay(False)
    meshcat.PublishRecording()
    decisions, advice = len(records.decisions), len(records.advice)
    print(f"replayed {decisions} decisions and {advice} advice on the {robot} robot")
    if args.html:
        from apprentice.systems.atomic_file import write_atomically

        write_atomically(Path(args.html), meshcat.StaticHtml())
        print(f"replay page: {args.html}")
        return 0
    print("the recording is in the page's Animations panel; Ctrl-C ends", flush=True)
    while True:
        time.sleep(1.0)
