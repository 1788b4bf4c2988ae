"""Start-up of a learning run: seconds from launching Python to the learner's first decision.

    python benchmarks/startup.py                                   # this checkout
    python benchmarks/startup.py --compare /work/baseline/pkg      # and older code, alternating

Each measurement is a fresh interpreter that imports the Diagram builder, loads the default
config, builds the Diagram of one default task (``runs_per_task`` runs of irl_pro1_1m, speech
hearing from the cache) and simulates up to the learner's first decision; the figure is the
wall time from launching the process to that decision (interpreter start included). It also
says whether torch was imported on the way. Goal (issue 12): at most 1 s. Median of
``--repeats``; with ``--compare``, the two codes alternate so load from elsewhere falls on both.
"""

from __future__ import annotations

import argparse
import os
import statistics
import subprocess
import sys
import time

from calibration import calibration_line

PROBE = """
import sys
from apprentice.diagrams.cleaning_diagram import MakeCleaningDiagram
from apprentice.diagrams.config import load_config
from pydrake.systems.analysis import Simulator
config = load_config()
cleaning = MakeCleaningDiagram(config, "irl_pro1_1m", range(config.runs_per_task))
simulator = Simulator(cleaning.diagram)
simulator.Initialize()
context = cleaning.learner.GetMyContextFromRoot(simulator.get_context())
while not cleaning.learner.learner_state(context).command_sequence.any():
    simulator.AdvanceTo(simulator.get_context().get_time() + cleaning.decision_period / 4)
print("torch" if "torch" in sys.modules else "no torch")
"""


def one_start(pythonpath: str | None) -> tuple[float, str]:
    """Seconds from launch to the first decision, and whether torch was imported."""
    env = dict(os.environ)
    if pythonpath:
        env["PYTHONPATH"] = pythonpath
    started = time.perf_counter()
    done = subprocess.run(
        [sys.executable, "-c", PROBE], env=env, check=True, cwd="/", capture_output=True, text=True
    )
    return time.perf_counter() - started, done.stdout.strip()


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument(
        "--compare",
        metavar="PYTHONPATH",
        help="also time the code importable from this PYTHONPATH (e.g. an old "
        "checkout's package folder)",
    )
    parser.add_argument("--repeats", type=int, default=5)
    args = parser.parse_args()
    print(calibration_line())
    codes = {"this checkout": None}
    if args.compare:
        codes[f"PYTHONPATH={args.compare}"] = args.compare
    times: dict[str, list[float]] = {name: [] for name in codes}
    notes: dict[str, str] = {}
    for _ in range(args.repeats):
        for name, path in codes.items():
            seconds, notes[name] = one_start(path)
            times[name].append(seconds)
    for name, values in times.items():
        print(
            f"{name:<40} median {statistics.median(values):5.2f} s to the first decision "
            f"({notes[name]}; {', '.join(f'{v:.2f}' for v in values)} s)"
        )
    print(calibration_line())


if __name__ == "__main__":
    main()
