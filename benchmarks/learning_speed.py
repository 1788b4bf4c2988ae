"""Speed of learning: decisions per second through the Diagram against the plain reference
loop (same cores, same runs, one process), and the wall time of the default reproduction.

    python benchmarks/learning_speed.py            # both measurements
    python benchmarks/learning_speed.py --no-reproduce

Goals (issue 2): the Diagram at least a third of the plain loop's rate; the default
`apprentice reproduce` (100 runs x 100 episodes x 3 set-ups, all cores) in at most 20 s.
"""

from __future__ import annotations

import argparse
import subprocess
import sys
import tempfile
import time

from calibration import print_calibration

from apprentice.diagrams.cleaning_diagram import MakeCleaningDiagram, SimulateUntilDone
from apprentice.diagrams.config import load_config
from apprentice.reference_loop import RunReferenceLoop


def decisions_per_second(runner, repeats: int) -> float:
    best = 0.0
    for _ in range(repeats):
        started = time.perf_counter()
        learner = runner()
        elapsed = time.perf_counter() - started
        best = max(best, learner.episode_actions.sum() / elapsed)
    return best


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--runs", type=int, default=50, help="runs stepped together")
    parser.add_argument("--repeats", type=int, default=3)
    parser.add_argument("--no-reproduce", action="store_true")
    args = parser.parse_args()
    print_calibration()
    config = load_config(overrides=[f"runs={args.runs}"])
    runs = range(args.runs)
    print(f"hearing: {config.hearing.mode}; {args.runs} runs stepped together in one process")
    print(f"{'set-up':<18} {'Diagram dec/s':>14} {'plain loop dec/s':>17} {'ratio':>7}")
    for setup in ("rl", "irl_pro1_1m"):
        diagram = decisions_per_second(
            lambda: SimulateUntilDone(MakeCleaningDiagram(config, setup, runs)), args.repeats)
        plain = decisions_per_second(lambda: RunReferenceLoop(config, setup, runs), args.repeats)
        print(f"{setup:<18} {diagram:14,.0f} {plain:17,.0f} {diagram / plain:7.2f}")
    if not args.no_reproduce:
        with tempfile.TemporaryDirectory() as out:
            started = time.perf_counter()
            subprocess.run([sys.executable, "-m", "apprentice.cli", "reproduce", "--out", out,
                            "--quiet"], check=True, stdout=subprocess.DEVNULL)
            print(f"default `apprentice reproduce` (fresh --out, all cores): "
                  f"{time.perf_counter() - started:.1f} s wall")


if __name__ == "__main__":
    main()
