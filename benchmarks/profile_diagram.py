"""Where a learning Diagram's time goes: cProfile of one task, grouped by what the time serves.

    python benchmarks/profile_diagram.py                       # irl_pro1_1m, 100 runs
    python benchmarks/profile_diagram.py --setup rl --runs 50 --top 15
    PYTHONPATH=/work/baseline/pkg python benchmarks/profile_diagram.py   # older code (run from /)

Groups (self time of every function, so nothing is counted twice):
- Drake: the simulator's own C++ (event dispatch, caching) and the pybind calls that reach it
  (port ``Eval``, ``set_value``, context and state accessors);
- state copies: what Drake's copies of abstract state cost (``copy.deepcopy``, the states'
  ``__deepcopy__``, array copies);
- system wrappers: the LeafSystems' Python callbacks, message dataclasses, the stop monitor;
- cores: the plain numpy cores (SARSA, advise, counter_rng, the robot, hearing) and numpy's
  own functions they call.
cProfile's overhead inflates the many small calls, so compare shares, not seconds, and only
between runs of this script.
"""

from __future__ import annotations

import argparse
import cProfile
import pstats
import time

from apprentice.diagrams.cleaning_diagram import MakeCleaningDiagram, SimulateUntilDone
from apprentice.diagrams.config import load_config

WRAPPERS = (
    "learner.py",
    "teacher.py",
    "symbolic_table.py",
    "predictor.py",
    "affordance_predictor.py",
    "teacher_voice.py",
    "microphone.py",
    "speech_recognizer.py",
    "recognition_channel.py",
    "run_until.py",
    "cleaning_diagram.py",
    "<string>",
)
COPIES = ("copy.py", "__deepcopy__", "make_writable", "'copy' of 'numpy.ndarray'")


def group(filename: str, function: str) -> str:
    where = f"{filename}:{function}"
    if any(mark in where for mark in COPIES):
        return "state copies"
    if "pydrake" in where:
        return "Drake"
    if any(filename.endswith(name) for name in WRAPPERS):
        return "system wrappers"
    return "cores"


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--setup", default="irl_pro1_1m")
    parser.add_argument("--runs", type=int, default=100)
    parser.add_argument("--top", type=int, default=0, help="also list the N costliest functions")
    args = parser.parse_args()
    config = load_config(overrides=[f"runs={args.runs}"])
    cleaning = MakeCleaningDiagram(config, args.setup, range(args.runs))
    profile = cProfile.Profile()
    started = time.perf_counter()
    profile.enable()
    learner = SimulateUntilDone(cleaning)
    profile.disable()
    elapsed = time.perf_counter() - started
    stats = pstats.Stats(profile)
    totals: dict[str, float] = {}
    for (filename, _, function), (_, _, tottime, _, _) in stats.stats.items():
        name = group(filename, function)
        totals[name] = totals.get(name, 0.0) + tottime
    whole = sum(totals.values())
    periods = int(learner.command_sequence.max())
    print(
        f"{args.setup}, {args.runs} runs: {int(learner.episode_actions.sum()):,} decisions, "
        f"{periods:,} periods, {elapsed:.2f} s under cProfile "
        f"({1e6 * elapsed / periods:.0f} us per period)"
    )
    for name in ("Drake", "state copies", "system wrappers", "cores"):
        print(f"  {name:<16} {100 * totals.get(name, 0.0) / whole:5.1f} %")
    if args.top:
        stats.sort_stats("tottime").print_stats(args.top)


if __name__ == "__main__":
    main()
