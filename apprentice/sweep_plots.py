"""Figures of a sweep: a heatmap of early performance over L x C, and learning curves of chosen
points."""

from __future__ import annotations

import io
import itertools
import textwrap
import typing

import matplotlib
import matplotlib.ticker

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from apprentice.grid import Axis, Grid  # noqa: E402
from apprentice.sweep_summary import NEAR_OPTIMAL, OPTIMUM, WINDOW  # noqa: E402

L_FIELD = "teacher.feedback_probability"
C_FIELD = "teacher.consistency"
MAX_PANELS = 12
"""Heatmap panels at most (one per combination of the axes other than L and C)."""


def _png(figure) -> bytes:
    buffer = io.BytesIO()
    figure.savefig(buffer, format="png", dpi=110, metadata={"Software": None})
    plt.close(figure)
    return buffer.getvalue()


def _matches(row: dict, axis: Axis, choice: int) -> bool:
    return all(
        row["values"][field] == value for field, value in zip(axis.fields, axis.values[choice])
    )


def heatmap_png(rows: typing.Sequence[dict], grid: Grid, title: str) -> bytes | None:
    """Mean actions in episodes 1-10 over L (rows) x C (columns), or None unless the grid
    sweeps both; one panel per combination of any other axes (first ``MAX_PANELS``)."""
    l_axis, c_axis = grid.axis_of(L_FIELD), grid.axis_of(C_FIELD)
    if l_axis is None or c_axis is None:
        return None
    others = [axis for axis in grid.axes if axis is not l_axis and axis is not c_axis]
    panels = list(itertools.product(*(range(len(axis.values)) for axis in others)))[:MAX_PANELS]
    early = [row["early"] for row in rows if not np.isnan(row.get("early", np.nan))]
    low, high = (min(early), max(early)) if early else (0.0, 1.0)
    columns = min(len(panels), 4)
    lines = -(-len(panels) // columns)
    figure, axes = plt.subplots(
        lines,
        columns,
        squeeze=False,
        constrained_layout=True,
        figsize=(
            max(6.5, 1.1 * len(c_axis.values) * columns + 2.5),
            0.8 * len(l_axis.values) * lines + 1.8,
        ),
    )
    for axis in axes.flat[len(panels) :]:
        axis.set_visible(False)
    for axis, combo in zip(axes.flat, panels):
        chosen = [
            row for row in rows if all(_matches(row, other, c) for other, c in zip(others, combo))
        ]
        means = np.full((len(l_axis.values), len(c_axis.values)), np.nan)
        spreads = np.full_like(means, np.nan)
        for i, j in itertools.product(range(len(l_axis.values)), range(len(c_axis.values))):
            for row in chosen:
                if _matches(row, l_axis, i) and _matches(row, c_axis, j):
                    means[i, j], spreads[i, j] = (
                        row.get("early", np.nan),
                        row.get("early_std", np.nan),
                    )
        image = axis.imshow(
            means, origin="lower", cmap="magma_r", vmin=low, vmax=high, aspect="auto"
        )
        for i, j in itertools.product(range(means.shape[0]), range(means.shape[1])):
            if np.isnan(means[i, j]):
                axis.text(j, i, "failed", ha="center", va="center", fontsize=8)
                continue
            dark = (means[i, j] - low) / max(high - low, 1e-9) > 0.55
            axis.text(
                j,
                i,
                f"{means[i, j]:.0f}\n±{spreads[i, j]:.0f}",
                ha="center",
                va="center",
                fontsize=8,
                color="white" if dark else "black",
            )
        axis.set_xticks(range(len(c_axis.values)), c_axis.labels)
        axis.set_yticks(range(len(l_axis.values)), l_axis.labels)
        axis.set_xlabel(f"C ({C_FIELD})")
        axis.set_ylabel(f"L ({L_FIELD})")
        axis.set_title(
            ", ".join(f"{other.name}={other.labels[c]}" for other, c in zip(others, combo)),
            fontsize=9,
        )
    figure.colorbar(
        image, ax=axes.ravel().tolist(), label=f"mean actions per episode, episodes 1-{WINDOW}"
    )
    figure.suptitle("\n".join(textwrap.fill(line, 75) for line in title.splitlines()), fontsize=10)
    return _png(figure)


def curves_png(curves: typing.Sequence[dict], title: str) -> bytes:
    """Learning curves: per point, the mean actions per episode over runs and the band of
    25-75 % of runs (``curves`` hold label, mean, q25, q75, runs), on a log scale so that
    the first episodes and the approach to the optimum both show."""
    figure, axis = plt.subplots(figsize=(9, 5), constrained_layout=True)
    colours = (
        plt.cm.tab10(np.arange(len(curves)) % 10)
        if len(curves) <= 10
        else plt.cm.viridis(np.linspace(0, 1, len(curves)))
    )
    for colour, curve in zip(colours, curves):
        episodes = np.arange(1, len(curve["mean"]) + 1)
        axis.fill_between(
            episodes, curve["q25"], curve["q75"], color=colour, alpha=0.15, linewidth=0
        )
        axis.plot(
            episodes,
            curve["mean"],
            color=colour,
            linewidth=1.5,
            label=f"{curve['label']} ({curve['runs']} runs)",
        )
    axis.axhline(OPTIMUM, color="grey", linestyle=":", linewidth=1)
    axis.axhline(NEAR_OPTIMAL, color="grey", linestyle="--", linewidth=0.8)
    axis.set_yscale("log")
    ticks = [OPTIMUM, 20, 50, 100, 200, 500]
    axis.set_yticks(ticks, [str(t) for t in ticks])
    axis.yaxis.set_minor_formatter(matplotlib.ticker.NullFormatter())
    axis.set_xlabel("episode")
    axis.set_ylabel("actions per episode (log scale)")
    axis.grid(alpha=0.3, which="both")
    axis.legend(fontsize=8, loc="upper right", ncol=2 if len(curves) > 8 else 1)
    axis.set_title(
        title + f"\nbands: 25-75 % of runs; dotted: the {OPTIMUM}-action optimum; "
        f"dashed: within 10 %",
        fontsize=10,
    )
    return _png(figure)
