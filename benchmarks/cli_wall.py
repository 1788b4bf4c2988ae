"""Wall time of an ``apprentice`` command, for this checkout and (optionally) older code, the
two alternating so that load from other programs falls on both.

    python benchmarks/cli_wall.py --compare /work/baseline/pkg -- reproduce --quiet
    python benchmarks/cli_wall.py --compare /work/baseline/pkg -- sweep \\
        --scenario scenarios/consistency_study.yaml \\
        --grid L=0,0.1,0.2,0.5,1 --grid C=0.5,0.7,0.9,1 --quiet

Every run gets a fresh ``--out`` folder; the result files of the two codes (``episodes.csv``,
``summary.json``, ``summary.csv``, ``qtables.npz``, ``fig11.png``: those that exist) are
compared byte for byte after the first pair of runs. Prints the median wall time of each code
over ``--repeats`` runs, the ratio, and the load average before and after (the machine line).
Scenario paths (``scenarios/...``) are resolved against each code's own checkout: this one, and
for the compared code ``--compare-checkout`` (default: this one, so both read the same file).
"""

from __future__ import annotations

import argparse
import filecmp
import os
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

from calibration import calibration_line

CHECKOUT = Path(__file__).resolve().parent.parent
COMPARED = ("episodes.csv", "summary.json", "summary.csv", "qtables.npz", "fig11.png")


def run_once(arguments: list[str], pythonpath: str | None, out: Path, checkout: Path) -> float:
    arguments = [
        str(checkout / part) if part.startswith("scenarios/") else part for part in arguments
    ]
    env = dict(os.environ)
    if pythonpath:
        env["PYTHONPATH"] = pythonpath
    started = time.perf_counter()
    subprocess.run(
        [sys.executable, "-m", "apprentice.cli", *arguments, "--out", str(out)],
        env=env,
        cwd="/",
        check=True,
        stdout=subprocess.DEVNULL,
    )
    return time.perf_counter() - started


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument(
        "--compare", metavar="PYTHONPATH", help="also time the code importable from this PYTHONPATH"
    )
    parser.add_argument(
        "--compare-checkout",
        metavar="DIR",
        type=Path,
        default=CHECKOUT,
        help="the compared code's checkout, for its scenarios/ files",
    )
    parser.add_argument("--repeats", type=int, default=3)
    parser.add_argument(
        "command", nargs=argparse.REMAINDER, help="the apprentice command and its options, after --"
    )
    args = parser.parse_args()
    command = [part for part in args.command if part != "--"]
    print(calibration_line())
    print(f"command: apprentice {' '.join(command)}")
    codes = {"this checkout": (None, CHECKOUT)}
    if args.compare:
        codes[f"PYTHONPATH={args.compare}"] = (args.compare, args.compare_checkout)
    times: dict[str, list[float]] = {name: [] for name in codes}
    with tempfile.TemporaryDirectory() as scratch:
        for repeat in range(args.repeats):
            for index, (name, (path, checkout)) in enumerate(codes.items()):
                out = Path(scratch) / f"{index}-{repeat}"
                times[name].append(run_once(command, path, out, checkout))
                print(f"  {name}: {times[name][-1]:.1f} s", flush=True)
        if len(codes) == 2:
            first, second = Path(scratch) / "0-0", Path(scratch) / "1-0"
            for name in COMPARED:
                here = [folder for folder in (first, second) if (folder / name).exists()]
                if len(here) == 2:
                    same = filecmp.cmp(first / name, second / name, shallow=False)
                    print(f"  {name}: {'byte-identical' if same else 'DIFFERENT'}")
                elif here:
                    print(f"  {name}: written by one code only")
    medians = {name: statistics.median(values) for name, values in times.items()}
    for name, value in medians.items():
        print(f"{name:<40} median {value:6.1f} s wall over {args.repeats}")
    if len(medians) == 2:
        new, old = medians.values()
        print(f"old / new: {old / new:.2f}x")
    print(calibration_line())


if __name__ == "__main__":
    main()
