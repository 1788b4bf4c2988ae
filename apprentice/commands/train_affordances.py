"""``apprentice train-affordances``: train both affordance predictors, measure them, save them.

Trains the paper's DMLP (Levenberg-Marquardt) and our one-hot classifier on all 368
state-action pairs, measures each on all pairs and on pairs held out by k-fold
cross-validation, and writes ``dmlp.pt``, ``onehot.pt`` and ``report.json`` to ``--out``,
by default to ``affordance/`` in the user's cache folder (``~/.cache/apprentice``, see
``apprentice.user_cache``). Only ``--into-package`` replaces the shipped weights under the
package's ``models/affordance``, the ones the learner loads when ``affordance.weights`` is empty.
"""

from __future__ import annotations

import argparse
import json
import pathlib

from apprentice.systems.errors import UsageError
from apprentice.systems.task import task_model


def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument(
        "--seed",
        type=int,
        default=0,
        help="seed of every initialisation and of the folds (default 0)",
    )
    parser.add_argument(
        "--out",
        default="",
        help="folder for dmlp.pt, onehot.pt and report.json (default: "
        "affordance/ in the user cache, ~/.cache/apprentice or "
        "$XDG_CACHE_HOME/apprentice)",
    )
    parser.add_argument(
        "--into-package",
        action="store_true",
        help="replace the shipped weights in the package's models/affordance "
        "(what the learner loads by default) instead",
    )
    parser.add_argument(
        "--folds", type=int, default=5, help="folds of the held-out cross-validation (default 5)"
    )
    parser.add_argument("--quiet", action="store_true", help="no progress bar")


def _validate(args: argparse.Namespace) -> None:
    if args.seed < 0:
        raise UsageError(f"--seed {args.seed} must be 0 or more")
    pairs = task_model.NUM_STATES * task_model.NUM_ACTIONS
    if not 2 <= args.folds <= pairs:
        raise UsageError(
            f"--folds {args.folds} must be between 2 and {pairs} (the number of state-action pairs)"
        )
    if args.out and args.into_package:
        raise UsageError("--out and --into-package both choose where the weights go; give one")
    if args.out and pathlib.Path(args.out).exists() and not pathlib.Path(args.out).is_dir():
        raise UsageError(f"--out {args.out} is a file; give a folder")
    if args.out:
        from apprentice.results import RunFolder

        RunFolder(
            args.out, "train-affordances"
        ).refuse_foreign()  # another command's folder is not touched


def weights_folder(args: argparse.Namespace) -> pathlib.Path:
    """``--out``, the shipped folder with ``--into-package``, else the user cache's."""
    if args.out:
        return pathlib.Path(args.out)
    if args.into_package:
        from apprentice.systems.affordance.models import shipped_weights_folder

        return shipped_weights_folder()
    from apprentice.user_cache import user_cache_dir

    return user_cache_dir() / "affordance"


def run(args: argparse.Namespace) -> int:
    _validate(args)
    from tqdm import tqdm

    from apprentice.folder_lock import lock_folder, make_folder
    from apprentice.systems.affordance.common import accuracy, all_pairs
    from apprentice.systems.affordance.models import (
        MODEL_NAMES,
        load_affordance_answers,
        weights_file_name,
    )
    from apprentice.systems.affordance.training import accuracy_table, cross_validate, train_model
    from apprentice.systems.atomic_file import write_atomically

    out = weights_folder(args)
    try:  # before the training, so that a folder we cannot write is said at once
        make_folder(out)
    except OSError as error:
        raise UsageError(f"cannot create {out} ({error.strerror}); give a writable --out") from None
    lock_folder(out, "train-affordances")  # one training at a time writes these weights
    states, actions, targets = all_pairs()
    bar = tqdm(
        total=len(MODEL_NAMES) * (1 + args.folds), unit="fit", disable=args.quiet, desc="training"
    )

    def progress(message: str) -> None:
        bar.set_postfix_str(message, refresh=True)

    report = {"seed": args.seed, "folds": args.folds, "pairs": len(targets), "models": {}}
    trained = {}
    for name in MODEL_NAMES:
        model = train_model(name, args.seed, progress=progress)
        bar.update(1)
        trained[name] = model
        held_out = cross_validate(
            name, args.seed, args.folds, progress=progress, fold_done=lambda: bar.update(1)
        )
        report["models"][name] = {
            "weights": weights_file_name(name),
            "all_pairs": accuracy(model.predict(states, actions), targets),
            "held_out": held_out,
            "training": model.metadata,
        }
    bar.close()

    for name, model in trained.items():
        model.save(out / weights_file_name(name))
        load_affordance_answers(name, str(out / weights_file_name(name)))  # its answers table
    write_atomically(out / "report.json", json.dumps(report, indent=2) + "\n")

    print(f"affordance accuracy (seed {args.seed}; held out: {args.folds}-fold cross-validation)")
    print(accuracy_table(report["models"]))
    print(
        f"wrote {', '.join(weights_file_name(n) for n in trained)} (and their answers "
        f"tables) and report.json to {out}"
    )
    if not args.into_package:
        dmlp, onehot = (out / weights_file_name(name) for name in ("dmlp", "onehot"))
        print(
            f"the learner uses them with --set affordance.weights={dmlp} (or "
            f"--set affordance.model=onehot --set affordance.weights={onehot})"
        )
    return 0
