"""What a sweep reports per point: early performance, time to near-optimal, final performance,
and their spread over runs (``summary.csv``).

The measures, from each run's actions per episode:

- ``early``: the mean of episodes 1-10 (how much the teacher helps at the start);
- ``near_optimal_episode``: the first episode of at most ``NEAR_OPTIMAL`` = 1.1 x 13 = 14.3
  actions, i.e. within 10 % of the shortest solution. It is a per-run first-passage time: with
  epsilon-greedy exploration the mean curve levels off above 14.3 (about 16 actions at
  epsilon 0.2), so "the mean curve stays within 10 %" would never happen. Runs that never get
  there are counted in ``near_optimal_missed`` and left out of its mean and spread;
- ``final``: the mean of the last 10 episodes.

Each is given as the mean over runs and the standard deviation over runs (``*_std``).
"""

from __future__ import annotations

import csv
import io
import typing

import numpy as np

from apprentice.grid import format_value
from apprentice.systems.task.task_model import DISTANCE_TO_FINAL, START

OPTIMUM = int(DISTANCE_TO_FINAL[START])
"""The shortest solution of the cleaning task (13 actions)."""

NEAR_OPTIMAL = 1.1 * OPTIMUM
WINDOW = 10
"""Episodes averaged for the early and the final measure."""

MEASURES = ("early", "near_optimal_episode", "final")


def first_near_optimal_episode(actions: np.ndarray) -> np.ndarray:
    """Per run (rows of ``actions``), the first episode (from 1) with at most NEAR_OPTIMAL
    actions; NaN for a run that never has one."""
    near = actions <= NEAR_OPTIMAL
    first = np.argmax(near, axis=1).astype(float) + 1.0
    return np.where(near.any(axis=1), first, np.nan)


def point_measures(arrays: dict[str, np.ndarray]) -> dict[str, float | int]:
    """The summary measures of one point from its runs' arrays (``episode_actions`` etc.)."""
    actions = np.asarray(arrays["episode_actions"], dtype=float)
    per_run = {
        "early": actions[:, :WINDOW].mean(axis=1),
        "near_optimal_episode": first_near_optimal_episode(actions),
        "final": actions[:, -WINDOW:].mean(axis=1),
    }
    row: dict[str, float | int] = {"runs": int(actions.shape[0]), "episodes": int(actions.shape[1])}
    for name in MEASURES:
        values = per_run[name][~np.isnan(per_run[name])]
        row[name] = float(values.mean()) if len(values) else float("nan")
        row[f"{name}_std"] = float(values.std()) if len(values) else float("nan")
    row["near_optimal_missed"] = int(np.isnan(per_run["near_optimal_episode"]).sum())
    decisions = int(np.asarray(arrays["decisions"]).sum())
    row["feedback_rate"] = (
        float(np.asarray(arrays["advice_correct"]).sum()) / decisions if decisions else 0.0
    )
    return row


SUMMARY_COLUMNS = (
    "runs",
    "failed_runs",
    "episodes",
    "early",
    "early_std",
    "near_optimal_episode",
    "near_optimal_episode_std",
    "near_optimal_missed",
    "final",
    "final_std",
    "feedback_rate",
)
"""The measure columns of ``summary.csv`` after ``point``, the swept fields and ``setup``."""


def format_cell(value) -> str:
    """A CSV cell: floats to 4 decimals (empty for NaN), everything else as text."""
    if isinstance(value, float):
        return "" if np.isnan(value) else f"{value:.4f}".rstrip("0").rstrip(".")
    return str(value)


def field_column(field: str) -> str:
    """The summary.csv column of a swept field: its name, or ``grid.<name>`` where a measure
    column has that name (``--grid runs=...``: the planned runs beside the finished ``runs``)."""
    return f"grid.{field}" if field in SUMMARY_COLUMNS else field


def summary_csv(rows: typing.Sequence[dict], fields: typing.Sequence[str]) -> str:
    """``summary.csv``: one row per point (``rows`` hold ``point``, the swept ``values`` by
    field, ``setup`` and the measures); every column name appears once."""
    buffer = io.StringIO()
    writer = csv.writer(buffer, lineterminator="\n")
    writer.writerow(["point", *map(field_column, fields), "setup", *SUMMARY_COLUMNS])
    for row in rows:
        writer.writerow(
            [
                row["point"],
                *(format_value(row["values"][f]) for f in fields),
                row["setup"],
                *(format_cell(row.get(column, float("nan"))) for column in SUMMARY_COLUMNS),
            ]
        )
    return buffer.getvalue()


def _mean_and_spread(row: dict, name: str) -> str:
    mean, std = row.get(name, float("nan")), row.get(f"{name}_std", float("nan"))
    return "-" if np.isnan(mean) else f"{mean:.1f} +- {std:.1f}"


def format_table(rows: typing.Sequence[dict], labels: typing.Sequence[str]) -> str:
    """The table the sweep prints: one line per point with the measures and their spread
    (mean +- standard deviation over runs; ``I`` is the measured interactive feedback rate)."""
    width = max([len("point"), *(len(label) for label in labels)])
    header = (
        f"{'#':>3} {'point':<{width}} {'runs':>5} {'ep 1-10':>15} "
        f"{'near-optimal at':>16} {'last 10':>13} {'I':>7}"
    )
    lines = [header, "-" * len(header)]
    for row, label in zip(rows, labels):
        lines.append(
            f"{row['point']:>3} {label:<{width}} {row.get('runs', 0):>5} "
            f"{_mean_and_spread(row, 'early'):>15} "
            f"{_mean_and_spread(row, 'near_optimal_episode'):>16} "
            f"{_mean_and_spread(row, 'final'):>13} "
            f"{100 * row.get('feedback_rate', 0.0):6.2f}%"
        )
    return "\n".join(lines)
