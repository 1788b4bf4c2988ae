"""Sweep throughput: tasks per second on the local process pool and on a local Ray, for the
same sweep, and Ray's overhead per task.

    python benchmarks/sweep_backends.py                  # 8 points x 2 tasks of ~1 s
    python benchmarks/sweep_backends.py --workers 2 --runs 20 --runs-per-task 10

Each backend runs the same jobs (``apprentice.sweep.plan_jobs``) through the sweep's driver
(``apprentice.backends.run_jobs``), results discarded, so only the running is timed. One local
Ray serves every Ray pass: ``ray.init`` and a first pass that starts its worker processes (each
imports Drake and torch once) are reported apart; then pool and Ray passes alternate, so that
load from other programs falls on both, and the best of each counts. Overhead per task =
(Ray's time - the pool's time) x CPUs / tasks: the worker-seconds a task costs on Ray beyond
the pool. Goal (issue 5): Ray within 1.3x of the pool for tasks of one second or more.
"""

from __future__ import annotations

import argparse
import time

from calibration import print_calibration

from apprentice.backends import LocalBackend, run_jobs
from apprentice.diagrams.config import load_config
from apprentice.grid import parse_grid
from apprentice.sweep import plan_jobs, sweep_base
from apprentice.worker import default_workers, simulate_task_from_text


def timed_pass(backend, jobs) -> float:
    """Seconds to run every job on ``backend`` (a failure aborts the benchmark)."""

    def fail(failure):
        raise RuntimeError(f"{failure.job.description}: {failure.error}")

    started = time.perf_counter()
    run_jobs(backend, jobs, on_done=lambda job, arrays: None, on_failure=fail, retries=0)
    return time.perf_counter() - started


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--scenario", default="scenarios/consistency_study.yaml")
    parser.add_argument(
        "--grid",
        action="append",
        help="axes as for apprentice sweep (default L=0.1,0.2,0.5,1 C=0.7,1)",
    )
    parser.add_argument("--runs", type=int, default=20)
    parser.add_argument("--episodes", type=int, default=100)
    parser.add_argument("--runs-per-task", type=int, default=10)
    parser.add_argument("--workers", type=int, default=default_workers())
    parser.add_argument("--repeats", type=int, default=2, help="timed passes per backend")
    args = parser.parse_args()
    print_calibration()
    config = load_config(
        args.scenario,
        [f"runs={args.runs}", f"episodes={args.episodes}", f"runs_per_task={args.runs_per_task}"],
    )
    setup = config.setups[0].name
    grid = parse_grid(args.grid or ["L=0.1,0.2,0.5,1", "C=0.7,1"], setup)
    jobs = plan_jobs(grid, grid.points(sweep_base(config, setup)))

    started = time.perf_counter()
    simulate_task_from_text(jobs[0].config_text, jobs[0].task)
    one_task = time.perf_counter() - started
    print(
        f"sweep: {grid.size} points, {len(jobs)} tasks of {args.runs_per_task} runs x "
        f"{args.episodes} episodes; one task alone in this process: {one_task:.2f} s; "
        f"{args.workers} worker(s)"
    )

    from apprentice.ray_backend import RayBackend

    started = time.perf_counter()
    local_times, ray_times = [], []
    with RayBackend(num_cpus=args.workers) as ray_backend:
        startup = time.perf_counter() - started
        cold = timed_pass(ray_backend, jobs)
        for _ in range(args.repeats):  # alternate, so that load from elsewhere hits both
            with LocalBackend(args.workers) as backend:
                local_times.append(timed_pass(backend, jobs))
            ray_times.append(timed_pass(ray_backend, jobs))
    local, warm = min(local_times), min(ray_times)
    print(
        f"local pool   : {local:6.2f} s  {len(jobs) / local:6.2f} tasks/s "
        f"(best of {args.repeats}: {', '.join(f'{t:.2f}' for t in local_times)} s)"
    )
    print(
        f"local Ray    : {warm:6.2f} s  {len(jobs) / warm:6.2f} tasks/s "
        f"(best of {args.repeats}: {', '.join(f'{t:.2f}' for t in ray_times)} s); "
        f"ray.init {startup:.1f} s, first pass {cold:.2f} s (starts the workers)"
    )
    overhead = (warm - local) * args.workers / len(jobs)
    print(
        f"Ray / pool   : {warm / local:.2f}x steady ({cold / local:.2f}x first pass); "
        f"overhead per task {1000 * overhead:+.0f} ms of worker time "
        f"({'meets' if warm / local <= 1.3 else 'misses'} the 1.3x goal)"
    )


if __name__ == "__main__":
    main()
