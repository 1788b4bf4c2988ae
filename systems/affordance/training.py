"""Training the affordance predictors: on all 368 pairs, or fold by fold for held-out accuracy.

Used by ``apprentice train-affordances`` and ``benchmarks/affordance_accuracy.py``; the learning
Diagram only loads trained weights (``affordance.models``).
"""

from __future__ import annotations

from collections.abc import Callable

import numpy as np

from apprentice.systems.affordance.common import (
    AffordanceModel,
    accuracy,
    all_pairs,
    stratified_folds,
)
from apprentice.systems.affordance.dmlp import train_dmlp
from apprentice.systems.affordance.models import check_model_name
from apprentice.systems.affordance.onehot import train_onehot

TRAINERS: dict[str, Callable[..., AffordanceModel]] = {"dmlp": train_dmlp, "onehot": train_onehot}


def train_model(
    name: str,
    seed: int,
    states: np.ndarray | None = None,
    actions: np.ndarray | None = None,
    targets: np.ndarray | None = None,
    progress: Callable[[str], None] | None = None,
) -> AffordanceModel:
    """Train predictor ``name`` on the given pairs (all 368 when none are given)."""
    check_model_name(name)
    if states is None:
        states, actions, targets = all_pairs()
    return TRAINERS[name](states, actions, targets, seed, progress=progress)


def cross_validate(
    name: str,
    seed: int,
    folds: int = 5,
    progress: Callable[[str], None] | None = None,
    fold_done: Callable[[], None] | None = None,
) -> dict[str, float | int]:
    """Held-out accuracy of predictor ``name``: split the 368 pairs into ``folds`` stratified
    folds, train on all folds but one and predict the one left out, for each fold in turn; the
    accuracy (``affordance_common.accuracy``) is over every pair, each predicted while held out.
    ``progress`` receives the trainers' messages; ``fold_done`` is called after each fold.
    """
    states, actions, targets = all_pairs()
    predicted = np.empty_like(targets)
    for fold, held_out in enumerate(stratified_folds(targets, folds, seed)):
        training = np.setdiff1d(np.arange(len(targets)), held_out)
        model = train_model(
            name,
            seed + 1 + fold,
            states[training],
            actions[training],
            targets[training],
            progress=progress,
        )
        predicted[held_out] = model.predict(states[held_out], actions[held_out])
        if fold_done is not None:
            fold_done()
    return accuracy(predicted, targets)


def accuracy_table(results: dict[str, dict[str, dict]]) -> str:
    """A printable table of ``{model: {"all_pairs": accuracy, "held_out": accuracy}}``."""
    lines = [
        f"{'model':8} {'pairs':9} {'correct':>9} {'exact':>8} {'afforded':>8} "
        f"{'not aff.':>8} {'decision':>8}"
    ]
    for name, entry in results.items():
        for label in ("all_pairs", "held_out"):
            acc = entry[label]
            cells = " ".join(
                f"{100.0 * acc[key]:7.2f}%"
                for key in ("exact", "afforded", "not_afforded", "decision")
            )
            lines.append(f"{name:8} {label:9} {acc['correct']:>4}/{acc['pairs']:<4} {cells}")
    return "\n".join(lines)
