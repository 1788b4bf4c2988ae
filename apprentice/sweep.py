"""The experiment behind ``apprentice sweep``: every point x runs of a grid as tasks on a
backend, each finished task kept on disk (so a rerun with the same ``--out`` runs only the tasks
without a part file), then the tables and figures. The run folder's files, file by file:
docs/sweeps.md ("The run folder").
"""

from __future__ import annotations

import csv
import dataclasses
import io
import sys
import typing
from pathlib import Path

import numpy as np
from tqdm import tqdm

from apprentice.backends import Backend, Failure, Job, run_jobs
from apprentice.diagrams.config import ExperimentConfig, dump_config
from apprentice.folder_lock import LOCK_FILE
from apprentice.grid import Grid, Point, format_value
from apprentice.results import COMMAND_FILE, CONFIG_FILE, RunFolder
from apprentice.runner import plan_tasks
from apprentice.size_plan import Block, check_fits
from apprentice.sweep_plots import curves_png, heatmap_png
from apprentice.sweep_summary import point_measures, summary_csv
from apprentice.systems.atomic_file import write_atomically
from apprentice.systems.errors import UsageError

GRID_FILE = "grid.yaml"
FAILURES_FILE = "failures.csv"
DEFAULT_CURVES = 8
"""Up to this many points, curves.png shows every point; beyond, the best, median and worst."""


@dataclasses.dataclass
class SweepResult:
    """What a sweep did and found: its points, one summary row per point, the failures that
    remain after the retry, and how many tasks ran now or were already done."""

    points: list[Point]
    rows: list[dict]
    failures: list[Failure]
    tasks_run: int
    tasks_done_before: int


def sweep_base(config: ExperimentConfig, setup: str) -> ExperimentConfig:
    """The config a sweep varies: ``config`` with only the swept set-up."""
    return dataclasses.replace(config, setups=[config.setup(setup)])


def claim_folder(
    out: str | Path, base: ExperimentConfig, grid: Grid, points: typing.Sequence[Point]
) -> dict[int, RunFolder]:
    """Make ``out`` this sweep's folder, or check that it is; return each point's folder.

    Raises UsageError, touching nothing more, when ``out`` holds another config or grid.
    """
    top = RunFolder(out, "sweep")
    top.claim(dump_config(base))
    grid_path, grid_text = top.root / GRID_FILE, grid.describe()
    if grid_path.exists():
        if grid_path.read_text() != grid_text:
            raise UsageError(
                f"--out {top.root} holds a sweep over another grid (see its "
                f"{GRID_FILE}); use another --out, or delete {top.root} to start "
                f"afresh"
            )
    else:
        others = sorted(
            path.name
            for path in top.root.iterdir()
            if path.name not in (CONFIG_FILE, COMMAND_FILE, LOCK_FILE)
        )
        if others:
            raise UsageError(
                f"--out {top.root} holds results that are not a sweep's (no "
                f"{GRID_FILE}, but {', '.join(others[:3])}); use another --out"
            )
        write_atomically(grid_path, grid_text)
    folders = {}
    for point in points:
        folders[point.index] = RunFolder(top.root / "points" / f"{point.index:03d}", "sweep")
        folders[point.index].claim(point.config_text, lock=False)  # under the top's lock
    return folders


def plan_jobs(grid: Grid, points: typing.Sequence[Point]) -> list[Job]:
    """Every task of the sweep: each point's runs in chunks of its ``runs_per_task``."""
    jobs = []
    for point in points:
        for task in plan_tasks(point.config, [grid.setup]):
            jobs.append(
                Job(
                    key=(point.index, task),
                    config_text=point.config_text,
                    task=task,
                    description=f"point {point.index} ({point.label}), set-up "
                    f"{task.setup}, runs {task.runs[0]}-{task.runs[-1]}, "
                    f"seed {point.config.seed}",
                )
            )
    return jobs


def run_missing(
    jobs: typing.Sequence[Job],
    folders: dict[int, RunFolder],
    make_backend: typing.Callable[[], Backend],
    progress: bool = True,
) -> tuple[list[Failure], int]:
    """Run the jobs that have no part file yet on a backend made only if one is needed; save
    each as it finishes. Returns the failures left after the retry and how many jobs ran."""
    pending = [job for job in jobs if folders[job.key[0]].load_part(job.task) is None]
    if not pending:
        return [], 0
    counts = {"retried": 0, "failed": 0}
    with tqdm(
        total=len(jobs),
        initial=len(jobs) - len(pending),
        unit="task",
        desc="sweep",
        disable=not progress,
        dynamic_ncols=True,
    ) as bar:
        bar.set_postfix_str("0 failed")

        def on_done(job: Job, arrays: dict[str, np.ndarray]) -> None:
            folders[job.key[0]].save_part(job.task, arrays)
            bar.update(1)

        def on_failure(failure: Failure) -> None:
            then = "retrying once" if failure.will_retry else "giving up: rerun to try again"
            tqdm.write(
                f"task failed (attempt {failure.attempt}): {failure.job.description}: "
                f"{failure.error}; {then}",
                file=sys.stderr,
            )
            counts["retried" if failure.will_retry else "failed"] += 1
            if not failure.will_retry:
                bar.update(1)
            bar.set_postfix_str(f"{counts['failed']} failed, {counts['retried']} retried")

        with make_backend() as backend:
            failures = run_jobs(backend, pending, on_done, on_failure)
    return failures, len(pending)


def gather_point(folder: RunFolder, jobs: typing.Sequence[Job]) -> dict[str, np.ndarray] | None:
    """The arrays of a point's finished tasks in run order, or None when none finished."""
    parts = [part for part in (folder.load_part(job.task) for job in jobs) if part is not None]
    if not parts:
        return None
    parts.sort(key=lambda part: int(part["runs"][0]))
    return {name: np.concatenate([part[name] for part in parts]) for name in parts[0]}


def episodes_csv(
    grid: Grid, points: typing.Sequence[Point], results: dict[int, dict[str, np.ndarray] | None]
) -> str:
    """``point,<swept fields>,setup,run,episode,actions,reward``, one row per episode."""
    buffer = io.StringIO()
    writer = csv.writer(buffer, lineterminator="\n")
    writer.writerow(["point", *grid.fields, "setup", "run", "episode", "actions", "reward"])
    for point in points:
        arrays = results[point.index]
        if arrays is None:
            continue
        prefix = [point.index, *(format_value(point.values[f]) for f in grid.fields), grid.setup]
        for run, actions, rewards in zip(
            arrays["runs"], arrays["episode_actions"], arrays["episode_rewards"]
        ):
            for episode, (count, reward) in enumerate(zip(actions, rewards), start=1):
                writer.writerow([*prefix, int(run), episode, int(count), f"{reward:g}"])
    return buffer.getvalue()


def failures_csv(
    grid: Grid, points: typing.Sequence[Point], failures: typing.Sequence[Failure]
) -> str:
    """``failures.csv``: the point, set-up, runs, seed, attempts and error of each failure."""
    by_index = {point.index: point for point in points}
    buffer = io.StringIO()
    writer = csv.writer(buffer, lineterminator="\n")
    writer.writerow(
        ["point", *grid.fields, "setup", "first_run", "last_run", "seed", "attempts", "error"]
    )
    for failure in failures:
        point, task = by_index[failure.job.key[0]], failure.job.task
        writer.writerow(
            [
                point.index,
                *(format_value(point.values[f]) for f in grid.fields),
                task.setup,
                task.runs[0],
                task.runs[-1],
                point.config.seed,
                failure.attempt,
                failure.error,
            ]
        )
    return buffer.getvalue()


def summary_rows(
    grid: Grid, points: typing.Sequence[Point], results: dict[int, dict[str, np.ndarray] | None]
) -> list[dict]:
    """One row per point: its number, swept values, set-up, measures and failed runs."""
    rows = []
    for point in points:
        arrays = results[point.index]
        row = {"point": point.index, "values": point.values, "setup": grid.setup}
        row.update(
            point_measures(arrays)
            if arrays is not None
            else {"runs": 0, "episodes": point.config.episodes}
        )
        row["failed_runs"] = point.config.runs - row["runs"]
        rows.append(row)
    return rows


def choose_curves(rows: typing.Sequence[dict], chosen: typing.Sequence[int] | None) -> list[int]:
    """The points whose curves to draw: ``chosen``, else all when few, else the points with
    the lowest, the median and the highest early mean."""
    if chosen is not None:
        return list(chosen)
    finished = [row for row in rows if row["runs"]]
    if len(finished) <= DEFAULT_CURVES:
        return [row["point"] for row in finished]
    ranked = sorted(finished, key=lambda row: row["early"])
    return [ranked[0]["point"], ranked[len(ranked) // 2]["point"], ranked[-1]["point"]]


def curve_of(point: Point, arrays: dict[str, np.ndarray]) -> dict:
    """A point's learning curve for ``curves_png``: mean and 25-75 % band over runs."""
    actions = np.asarray(arrays["episode_actions"], dtype=float)
    return {
        "label": f"#{point.index} {point.label}",
        "runs": int(actions.shape[0]),
        "mean": actions.mean(axis=0),
        "q25": np.percentile(actions, 25, axis=0),
        "q75": np.percentile(actions, 75, axis=0),
    }


def run_sweep(
    base: ExperimentConfig,
    grid: Grid,
    out: str | Path,
    make_backend: typing.Callable[[], Backend],
    progress: bool = True,
    curves: typing.Sequence[int] | None = None,
    workers: int = 1,
) -> SweepResult:
    """Run (or finish) the sweep of ``grid`` over ``base`` in ``out``; write its tables and
    figures from every finished task, and return what it did and found. ``workers``: the
    worker processes on this machine, for the memory check (0 for a remote Ray cluster)."""
    points = grid.points(base)
    check_fits(
        [Block(p.config.runs, p.config.episodes, p.config.runs_per_task) for p in points],
        workers,
        f"{len(points)} point(s) x {base.runs} runs x {base.episodes} episodes",
    )
    folders = claim_folder(out, base, grid, points)
    jobs = plan_jobs(grid, points)
    failures, ran = run_missing(jobs, folders, make_backend, progress)
    results = {
        point.index: gather_point(
            folders[point.index], [job for job in jobs if job.key[0] == point.index]
        )
        for point in points
    }
    rows = summary_rows(grid, points, results)
    root = Path(out)
    write_atomically(root / "episodes.csv", episodes_csv(grid, points, results))
    write_atomically(root / "summary.csv", summary_csv(rows, grid.fields))
    title = (
        f"sweep of set-up {grid.setup}\n{base.runs} runs x {base.episodes} episodes per "
        f"point, seed {base.seed}, teacher.inconsistency = {base.teacher.inconsistency}"
    )
    heatmap = heatmap_png(rows, grid, title)
    if heatmap is not None:
        write_atomically(root / "heatmap.png", heatmap)
    shown = [points[i] for i in choose_curves(rows, curves) if results[i] is not None]
    if shown:
        write_atomically(
            root / "curves.png", curves_png([curve_of(p, results[p.index]) for p in shown], title)
        )
    if failures:
        write_atomically(root / FAILURES_FILE, failures_csv(grid, points, failures))
    else:
        (root / FAILURES_FILE).unlink(missing_ok=True)
    return SweepResult(
        points=points,
        rows=rows,
        failures=failures,
        tasks_run=ran,
        tasks_done_before=len(jobs) - ran,
    )
