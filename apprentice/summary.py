"""Summaries of an experiment's learning curves, and the table printed beside the paper's."""

from __future__ import annotations

import numpy as np

from apprentice.diagrams.config import ExperimentConfig, SetupConfig
from apprentice.models.paper_numbers import INTERACTIVE_FEEDBACK_RATE

# The paper reports Fig. 11 only as a plot; these are the figures of an independent reference
# simulation of the same task model (not the authors'): mean actions per episode at episodes
# 1 / 10 / 100, printed for orientation (README: "What the table says").
SPEC_REFERENCE = {
    "rl": (225.0, 110.0, 17.0),
    "irl_pro1_1m": (100.0, 55.0, 16.5),
    "irl_snowflake_1m": (71.0, 44.0, 16.0),
}


def _at_episode(curve: np.ndarray, episode: int) -> float | None:
    return float(curve[episode - 1]) if len(curve) >= episode else None


def summarise_setup(
    config: ExperimentConfig,
    setup: SetupConfig,
    arrays: dict[str, np.ndarray],
    sentence_accuracy: float,
) -> dict:
    """Per-episode statistics over runs and the interactive feedback rate of one set-up."""
    actions = arrays["episode_actions"].astype(float)
    mean = actions.mean(axis=0)
    decisions = int(arrays["decisions"].sum())
    received = int(arrays["advice_correct"].sum())
    formula = (
        config.teacher.feedback_probability * config.teacher.consistency * sentence_accuracy
        if setup.teacher
        else 0.0
    )
    paper = INTERACTIVE_FEEDBACK_RATE.get((setup.microphone, setup.placement))
    return {
        "teacher": setup.teacher,
        "microphone": setup.microphone,
        "placement": setup.placement,
        "runs": int(actions.shape[0]),
        "episodes": int(actions.shape[1]),
        "mean_actions": mean.round(4).tolist(),
        "std_actions": actions.std(axis=0).round(4).tolist(),
        "q25_actions": np.percentile(actions, 25, axis=0).round(4).tolist(),
        "q75_actions": np.percentile(actions, 75, axis=0).round(4).tolist(),
        "episode_1": _at_episode(mean, 1),
        "episode_10": _at_episode(mean, 10),
        "episode_100": _at_episode(mean, 100),
        "last_10_mean": float(mean[-10:].mean()),
        "sentence_accuracy": sentence_accuracy if setup.teacher else None,
        "interactive_feedback_rate_formula": formula if setup.teacher else None,
        "interactive_feedback_rate_measured": (
            received / decisions if setup.teacher and decisions else None
        ),
        "interactive_feedback_rate_paper": paper / 100.0 if paper is not None else None,
        "instructions_heard": int(arrays["advice_heard"].sum()),
        "instructions_followed": int(arrays["advice_followed"].sum()),
        "hearing_failures": int(arrays["hearing_failures"].sum()),
        "decisions": decisions,
        "unfinished_episodes": int((arrays["episode_rewards"] < 1.0).sum()),
    }


def _fmt(value: float | None, percent: bool = False) -> str:
    if value is None:
        return "-"
    return f"{100 * value:.2f} %" if percent else f"{value:.1f}"


def format_table(summary: dict) -> str:
    """The table ``reproduce`` prints: episodes 1, 10, 100, the last-ten mean, the hearing's
    sentence accuracy S_acc (Table II through the channel, measured on the speech path: the
    share of utterances heard as their own class), and I beside the paper's."""
    header = (
        f"{'set-up':<18} {'ep 1':>7} {'ep 10':>7} {'ep 100':>7} {'last 10':>8}   "
        f"{'S_acc':>8} {'I=L*C*S':>9} {'I measured':>10} {'I paper':>9}   "
        f"reference ep 1/10/100"
    )
    lines = [header, "-" * len(header)]
    for name, row in summary["setups"].items():
        reference = SPEC_REFERENCE.get(name)
        lines.append(
            f"{name:<18} {_fmt(row['episode_1']):>7} {_fmt(row['episode_10']):>7} "
            f"{_fmt(row['episode_100']):>7} {_fmt(row['last_10_mean']):>8}   "
            f"{_fmt(row['sentence_accuracy'], True):>8} "
            f"{_fmt(row['interactive_feedback_rate_formula'], True):>9} "
            f"{_fmt(row['interactive_feedback_rate_measured'], True):>10} "
            f"{_fmt(row['interactive_feedback_rate_paper'], True):>9}   "
            + ("/".join(f"{v:g}" for v in reference) if reference else "-")
        )
    return "\n".join(lines)
