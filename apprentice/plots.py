"""Figures: Fig. 11 of the paper (average actions per episode, RL against IRL)."""

from __future__ import annotations

import io

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

COLOURS = ("tab:blue", "tab:red", "tab:green", "tab:purple", "tab:orange", "tab:brown")
FIG11_CUT = 200
"""The paper's Fig. 11 cuts its y axis at 200 actions."""


def fig11_png(summary: dict) -> bytes:
    """Fig. 11 as PNG bytes: the mean actions per episode of every set-up with the
    interquartile band over runs; left panel cut at 200 actions like the paper's, right panel
    in full."""
    figure, axes = plt.subplots(1, 2, figsize=(12, 4.5), constrained_layout=True)
    for colour, (name, row) in zip(COLOURS * 4, summary["setups"].items()):
        episodes = range(1, row["episodes"] + 1)
        label = f"{name} ({row['runs']} runs)"
        for axis in axes:
            axis.fill_between(
                episodes,
                row["q25_actions"],
                row["q75_actions"],
                color=colour,
                alpha=0.18,
                linewidth=0,
            )
            axis.plot(episodes, row["mean_actions"], color=colour, label=label, linewidth=1.6)
    optimum = 13
    for axis, title in zip(axes, (f"cut at {FIG11_CUT} actions (as the paper)", "full range")):
        axis.axhline(optimum, color="grey", linestyle=":", linewidth=1)
        axis.set_xlabel("episode")
        axis.set_ylabel("actions per episode")
        axis.set_title(title)
        axis.grid(alpha=0.3)
    axes[0].set_ylim(0, FIG11_CUT)
    axes[1].set_ylim(bottom=0)
    axes[0].legend(loc="upper right")
    figure.suptitle(
        "Fig. 11: mean actions per episode, RL against IRL "
        "(bands: 25-75 % of runs; dotted: the 13-action optimum)"
    )
    buffer = io.BytesIO()
    figure.savefig(buffer, format="png", dpi=110, metadata={"Software": None})
    plt.close(figure)
    return buffer.getvalue()
