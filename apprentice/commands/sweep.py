"""``apprentice sweep``: a parameter study over a grid of config values, on the local process
pool or on Ray."""

from __future__ import annotations

import argparse
import functools
import sys
import time

from apprentice.commands.reproduce import (
    add_experiment_arguments,
    comma_separated,
    resolve_config,
    resolve_workers,
)
from apprentice.systems.errors import UsageError

DEFAULT_OUT = "results/sweep"
BACKENDS = ("local", "ray")


def add_arguments(parser: argparse.ArgumentParser) -> None:
    add_experiment_arguments(parser)
    parser.add_argument(
        "--grid",
        metavar="FIELD=V1,V2,...",
        action="append",
        default=[],
        help="one axis of the grid (repeatable; the points are the product): "
        "any config field such as learner.epsilon=0.1,0.2, a field of the "
        "swept set-up such as setup.placement=normal,1m, or a short name: "
        "L (teacher.feedback_probability), C (teacher.consistency), "
        "mic=snowflake:1m,pro1:1m (microphone:placement)",
    )
    parser.add_argument(
        "--setup",
        metavar="NAME",
        help="the set-up of the scenario that the sweep varies (default: its first with a teacher)",
    )
    parser.add_argument(
        "--backend",
        choices=BACKENDS,
        default="local",
        help="local: a process pool on this machine (default); ray: Ray tasks "
        '(pip install -e ".[ray]")',
    )
    parser.add_argument(
        "--address",
        metavar="ADDRESS",
        help="with --backend ray: the cluster to join (auto, HOST:PORT or "
        "ray://HOST:PORT); default: a local Ray started for the run with "
        "--workers CPUs",
    )
    parser.add_argument(
        "--curves",
        metavar="POINTS",
        help="points whose learning curves curves.png shows: 'all' or "
        "comma-separated point numbers (default: all when at most 8, "
        "else the best, median and worst)",
    )
    parser.add_argument(
        "--out",
        default=DEFAULT_OUT,
        metavar="DIR",
        help=f"run folder (default {DEFAULT_OUT}); rerun with the same folder "
        "to finish a killed sweep or retry failed tasks",
    )
    parser.add_argument("--quiet", action="store_true", help="no progress bar")


def parse_curves(text: str | None, count: int) -> list[int] | None:
    """``--curves``: None for the default, every point for ``all``, else the point numbers."""
    if text is None:
        return None
    if text.strip() == "all":
        return list(range(count))
    try:
        chosen = [int(part) for part in comma_separated("--curves", text, "0,4,19", "point")]
    except ValueError:
        raise UsageError(f"--curves {text!r}: give 'all' or point numbers such as 0,4,19") from None
    wrong = [index for index in chosen if not 0 <= index < count]
    if wrong or not chosen:
        raise UsageError(
            f"--curves {text!r}: points are numbered 0 to {count - 1} (see summary.csv)"
        )
    return chosen


def backend_factory(args: argparse.Namespace):
    """A function that makes the chosen backend (called only when tasks remain to run)."""
    if args.backend == "local":
        if args.address:
            raise UsageError("--address joins a Ray cluster; add --backend ray")
        from apprentice.backends import LocalBackend

        return functools.partial(LocalBackend, resolve_workers(args))
    from apprentice.ray_backend import RayBackend, check_address, import_ray

    import_ray()
    if args.address:
        check_address(args.address)
    if args.address and args.workers is not None:
        raise UsageError(
            "--workers sizes the local pool or a local Ray; with --address the "
            "cluster's CPUs decide, so leave --workers out"
        )
    workers = None if args.address else resolve_workers(args)
    return functools.partial(RayBackend, args.address, workers)


def run(args: argparse.Namespace) -> int:
    from apprentice.grid import parse_grid, swept_setup
    from apprentice.sweep import run_sweep, sweep_base
    from apprentice.sweep_summary import format_table

    config = resolve_config(args)
    setup = swept_setup(config, args.setup)
    grid = parse_grid(args.grid, setup)
    base = sweep_base(config, setup)
    curves = parse_curves(args.curves, grid.size)
    make_backend = backend_factory(args)
    started = time.perf_counter()
    try:
        result = run_sweep(
            base,
            grid,
            args.out,
            make_backend,
            progress=not args.quiet,
            curves=curves,
            workers=0 if args.address else resolve_workers(args),
        )
    except KeyboardInterrupt:
        from apprentice.results import interrupted_note

        raise KeyboardInterrupt(interrupted_note(args.out)) from None
    print(format_table(result.rows, [point.label for point in result.points]))
    total = result.tasks_run + result.tasks_done_before
    print(
        f"\n{len(result.points)} points x {base.runs} runs x {base.episodes} episodes "
        f"(set-up {setup}): {result.tasks_run} of {total} tasks run now on the "
        f"{args.backend} backend in {time.perf_counter() - started:.1f} s; results in "
        f"{args.out}/ (summary.csv, episodes.csv, curves.png"
        + (
            ", heatmap.png"
            if grid.axis_of("teacher.feedback_probability") and grid.axis_of("teacher.consistency")
            else ""
        )
        + ")"
    )
    if result.failures:
        print(
            f"\n{len(result.failures)} task(s) failed twice and have no results:", file=sys.stderr
        )
        for failure in result.failures:
            print(f"  {failure.job.description}: {failure.error}", file=sys.stderr)
        print(
            f"listed in {args.out}/failures.csv; rerun the same command to try them again",
            file=sys.stderr,
        )
        return 1
    return 0
