"""Speed of learning: decisions per second through the Diagram against a bare vectorised
kernel of the same step (``learning_kernel.py``) and the plain reference loop, with the same
runs in the same process, and the wall time of the default reproduction.

    python benchmarks/learning_speed.py                 # 100 runs (a default task), and reproduce
    python benchmarks/learning_speed.py --runs 50,300 --no-reproduce
    python benchmarks/learning_speed.py --algorithms sarsa,q_learning,expected_sarsa --no-reproduce

Before a rate is printed, the kernel's and the reference loop's per-run arrays (episode
lengths and rewards, Q-tables, advice counts) are checked equal to the Diagram's.
Goals: the Diagram at least a third of the kernel's rate, for RL and for IRL with
speech hearing (cached); the default `apprentice reproduce` (100 runs x 100 episodes x 3
set-ups, all cores) in at most 10 s on a 2-core machine.
"""

from __future__ import annotations

import argparse
import functools
import subprocess
import sys
import tempfile
import time

import numpy as np
from calibration import print_calibration
from learning_kernel import RunKernel

from apprentice.diagrams.cleaning_diagram import MakeCleaningDiagram, SimulateUntilDone
from apprentice.diagrams.config import load_config
from apprentice.reference_loop import RunReferenceLoop
from apprentice.worker import RESULT_FIELDS


def best_rate(runner, repeats: int, clock=time.perf_counter):
    """The best decisions/s of ``repeats`` calls by ``clock``, and the last call's result."""
    best, result = 0.0, None
    for _ in range(repeats):
        started = clock()
        result = runner()
        elapsed = clock() - started
        best = max(best, result.episode_actions.sum() / elapsed)
    return best, result


def check_equal(name: str, reference, other) -> None:
    for field in RESULT_FIELDS:
        if not np.array_equal(getattr(reference, field), getattr(other, field)):
            raise SystemExit(f"{name} differs from the Diagram in {field}: not comparable")


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument(
        "--runs",
        default="100",
        help="comma-separated numbers of runs stepped together (default 100)",
    )
    parser.add_argument("--setups", default="rl,irl_pro1_1m")
    parser.add_argument(
        "--algorithms",
        default="sarsa",
        help="comma-separated learning rules (learner.algorithm) to time (default sarsa)",
    )
    parser.add_argument("--repeats", type=int, default=3)
    parser.add_argument("--no-reproduce", action="store_true")
    parser.add_argument(
        "--cpu-time",
        action="store_true",
        help="rates per second of this process's CPU time, not wall time (steadier on a "
        "loaded machine: time other programs take is not counted)",
    )
    args = parser.parse_args()
    print_calibration()
    clock = time.process_time if args.cpu_time else time.perf_counter
    config = load_config()
    print(
        f"hearing: {config.hearing.mode} ({config.hearing.speech}); "
        f"{config.episodes} episodes; best of {args.repeats}; "
        f"{'CPU' if args.cpu_time else 'wall'} time"
    )
    print(
        f"{'rule':<15} {'set-up':<14} {'runs':>5} {'kernel dec/s':>13} {'Diagram dec/s':>14} "
        f"{'plain loop dec/s':>17} {'Diagram/kernel':>15}"
    )
    cases = [
        (algorithm, int(runs), setup)
        for algorithm in args.algorithms.split(",")
        for runs in args.runs.split(",")
        for setup in args.setups.split(",")
    ]
    for algorithm, runs, setup in cases:
        config = load_config(overrides=[f"learner.algorithm={algorithm}"])
        indices = range(runs)
        runners = {
            "kernel": functools.partial(RunKernel, config, setup, indices),
            "Diagram": lambda config=config, setup=setup, indices=indices: SimulateUntilDone(
                MakeCleaningDiagram(config, setup, indices)
            ),
            "plain": functools.partial(RunReferenceLoop, config, setup, indices),
        }
        rates, results = {}, {}
        for name, runner in runners.items():
            rates[name], results[name] = best_rate(runner, args.repeats, clock)
        kernel, diagram, plain = rates["kernel"], rates["Diagram"], rates["plain"]
        by_diagram, by_kernel, by_plain = (results[name] for name in ("Diagram", "kernel", "plain"))
        check_equal("the kernel", by_diagram, by_kernel)
        check_equal("the plain loop", by_diagram, by_plain)
        print(
            f"{algorithm:<15} {setup:<14} {runs:>5} {kernel:13,.0f} {diagram:14,.0f} "
            f"{plain:17,.0f} {diagram / kernel:15.2f}",
            flush=True,
        )
    if not args.no_reproduce:
        with tempfile.TemporaryDirectory() as out:
            started = time.perf_counter()
            subprocess.run(
                [sys.executable, "-m", "apprentice.cli", "reproduce", "--out", out, "--quiet"],
                check=True,
                stdout=subprocess.DEVNULL,
            )
            print(
                f"default `apprentice reproduce` (fresh --out, all cores): "
                f"{time.perf_counter() - started:.1f} s wall"
            )
    print_calibration()


if __name__ == "__main__":
    main()
