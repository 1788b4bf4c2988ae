"""Accuracy of the two affordance predictors, on all 368 pairs and on pairs held out of
training, plus what the DMLP's Levenberg-Marquardt training costs and how often one
Nguyen-Widrow draw suffices, and the per-decision cost of the AffordancePredictor system.

    python benchmarks/affordance_accuracy.py              # about 3 minutes on one core
    python benchmarks/affordance_accuracy.py --draws 0 --seeds 1

Accuracy after decoding is counted as: exact (the predicted next-state code is right),
afforded / not afforded (exact, split by the truth), decision (afforded-or-not right, all the
learner's mask needs). "all_pairs" is the shipped weights on the 368 pairs they were trained on;
"held_out" is k-fold cross-validation, each pair predicted by a network that never saw it.
"""

from __future__ import annotations

import argparse
import time

import numpy as np
import torch
from calibration import print_calibration

from apprentice.systems.affordance.common import accuracy, all_pairs
from apprentice.systems.affordance.dmlp import DmlpPredictor, fit_dmlp
from apprentice.systems.affordance.models import MODEL_NAMES, load_affordance_model
from apprentice.systems.affordance.predictor import AffordancePredictor
from apprentice.systems.affordance.training import accuracy_table, cross_validate, train_model
from apprentice.systems.task import task_model
from apprentice.systems.task.messages import Observation


def held_out_spread(name: str, seeds: int, folds: int) -> list[dict]:
    return [cross_validate(name, seed, folds) for seed in range(seeds)]


def single_draw_fits(draws: int) -> tuple[int, list[float], list[int]]:
    """How many of ``draws`` Nguyen-Widrow draws LM fits to 368/368, with times and epochs."""
    states, actions, targets = all_pairs()
    fitted, seconds, epochs = 0, [], []
    for draw in range(draws):
        started = time.perf_counter()
        network, result = fit_dmlp(states, actions, targets, np.random.default_rng([1000, draw]))
        seconds.append(time.perf_counter() - started)
        epochs.append(result.epochs)
        fitted += int((DmlpPredictor(network).predict(states, actions) == targets).all())
    return fitted, seconds, epochs


def lookup_microseconds(runs: int = 100, repeats: int = 2000) -> float:
    """Per-decision cost of the system's output (fix a new observation, evaluate the mask)."""
    predictor = AffordancePredictor(load_affordance_model("dmlp"), runs)
    context = predictor.CreateDefaultContext()
    port = predictor.GetInputPort("observation")
    rng = np.random.default_rng(0)
    observations = []
    for _ in range(16):
        template = Observation.initial(runs, task_model.START)
        observations.append(
            Observation(
                state=rng.integers(0, task_model.NUM_STATES, runs),
                reward=template.reward,
                terminated=template.terminated,
                succeeded=template.succeeded,
                step=template.step,
            )
        )
    output = predictor.GetOutputPort("affordances")
    started = time.perf_counter()
    for i in range(repeats):
        port.FixValue(context, observations[i % len(observations)])
        output.Eval(context)
    return (time.perf_counter() - started) / repeats * 1e6


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--seeds", type=int, default=3, help="cross-validation seeds (spread)")
    parser.add_argument("--folds", type=int, default=5)
    parser.add_argument(
        "--draws", type=int, default=10, help="single Nguyen-Widrow draws to fit with LM (0: skip)"
    )
    args = parser.parse_args()
    print_calibration()
    torch.set_num_threads(1)
    states, actions, targets = all_pairs()

    results = {}
    for name in MODEL_NAMES:
        shipped = load_affordance_model(name)
        spread = held_out_spread(name, args.seeds, args.folds)
        results[name] = {
            "all_pairs": accuracy(shipped.predict(states, actions), targets),
            "held_out": spread[0],
        }
        exact = [s["exact"] for s in spread]
        decision = [s["decision"] for s in spread]
        results[name]["spread"] = (
            f"held out over {args.seeds} seeds: exact "
            f"{100 * min(exact):.1f}-{100 * max(exact):.1f} %, decision "
            f"{100 * min(decision):.1f}-{100 * max(decision):.1f} %"
        )
    print(
        f"affordance accuracy: shipped weights on all pairs; held out: {args.folds}-fold "
        f"cross-validation, seed 0"
    )
    print(accuracy_table(results))
    for name, entry in results.items():
        print(f"{name}: {entry['spread']}")

    for name in MODEL_NAMES:
        started = time.perf_counter()
        model = train_model(name, seed=0)
        print(
            f"{name}: training on all 368 pairs (seed 0) took "
            f"{time.perf_counter() - started:.1f} s, {model.metadata['epochs']} epochs"
        )
    if args.draws:
        fitted, seconds, epochs = single_draw_fits(args.draws)
        print(
            f"dmlp: LM from a single Nguyen-Widrow draw fits 368/368 in {fitted} of "
            f"{args.draws} draws (median {np.median(seconds):.1f} s, "
            f"median {int(np.median(epochs))} epochs, at most 1000)"
        )
    print(
        f"AffordancePredictor: {lookup_microseconds():.1f} us per decision for 100 runs "
        f"(new observation fixed, mask evaluated)"
    )


if __name__ == "__main__":
    main()
