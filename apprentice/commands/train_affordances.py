"""``apprentice train-affordances``: train both affordance predictors, measure them, save them.

Trains the paper's DMLP (Levenberg-Marquardt) and our one-hot classifier on all 368
state-action pairs, measures each on all pairs and on pairs held out by k-fold
cross-validation, and writes ``dmlp.pt``, ``onehot.pt`` and ``report.json`` to ``--out``
(by default the shipped ``models/affordance`` folder the learner loads from).
"""

from __future__ import annotations

import argparse
import json
import pathlib

from apprentice.systems.errors import UsageError
from apprentice.systems.task import task_model

NAME = "train-affordances"
HELP = "Train the affordance networks and save their weights under models/."


def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("--seed", type=int, default=0,
                        help="seed of every initialisation and of the folds (default 0)")
    parser.add_argument("--out", default="",
                        help="folder for dmlp.pt, onehot.pt and report.json "
                             "(default: the package's models/affordance)")
    parser.add_argument("--folds", type=int, default=5,
                        help="folds of the held-out cross-validation (default 5)")
    parser.add_argument("--quiet", action="store_true", help="no progress bar")


def _validate(args: argparse.Namespace) -> None:
    if args.seed < 0:
        raise UsageError(f"--seed {args.seed} must be 0 or more")
    pairs = task_model.NUM_STATES * task_model.NUM_ACTIONS
    if not 2 <= args.folds <= pairs:
        raise UsageError(f"--folds {args.folds} must be between 2 and {pairs} (the number of "
                         f"state-action pairs)")
    if args.out and pathlib.Path(args.out).exists() and not pathlib.Path(args.out).is_dir():
        raise UsageError(f"--out {args.out} is a file; give a folder")


def run(args: argparse.Namespace) -> int:
    _validate(args)
    from tqdm import tqdm

    from apprentice.systems.affordance.common import accuracy, all_pairs
    from apprentice.systems.affordance.models import (
        MODEL_NAMES,
        load_affordance_answers,
        shipped_weights_folder,
        weights_file_name,
    )
    from apprentice.systems.affordance.training import accuracy_table, cross_validate, train_model

    out = pathlib.Path(args.out) if args.out else shipped_weights_folder()
    states, actions, targets = all_pairs()
    bar = tqdm(total=len(MODEL_NAMES) * (1 + args.folds), unit="fit", disable=args.quiet,
               desc="training")

    def progress(message: str) -> None:
        bar.set_postfix_str(message, refresh=True)

    report = {"seed": args.seed, "folds": args.folds, "pairs": len(targets), "models": {}}
    trained = {}
    for name in MODEL_NAMES:
        model = train_model(name, args.seed, progress=progress)
        bar.update(1)
        trained[name] = model
        held_out = cross_validate(name, args.seed, args.folds, progress=progress,
                                  fold_done=lambda: bar.update(1))
        report["models"][name] = {
            "weights": weights_file_name(name),
            "all_pairs": accuracy(model.predict(states, actions), targets),
            "held_out": held_out,
            "training": model.metadata,
        }
    bar.close()

    out.mkdir(parents=True, exist_ok=True)
    for name, model in trained.items():
        model.save(out / weights_file_name(name))
        load_affordance_answers(name, str(out / weights_file_name(name)))  # its answers table
    partial = out / "report.json.partial"
    partial.write_text(json.dumps(report, indent=2) + "\n")
    partial.replace(out / "report.json")

    print(f"affordance accuracy (seed {args.seed}; held out: {args.folds}-fold cross-validation)")
    print(accuracy_table(report["models"]))
    print(f"wrote {', '.join(weights_file_name(n) for n in trained)} (and their answers "
          f"tables) and report.json to {out}")
    return 0
