"""What both affordance predictors share: the 368 training pairs, the predictor interface, the
weights file format, cross-validation folds and the accuracy measures.

An affordance predictor answers, for a state code and an action code, the code of the next
state, or ``NOT_AFFORDED`` (-1) where the action cannot be performed (the paper's situated
affordance, SA(a, o, s) in Algorithm 1). The ground truth of all 368 pairs is
``task_model.TRANSITIONS``; the predictors learn it, and the learner asks a predictor, never the
task model.

A weights file is ``torch.save`` of a plain dict ``{"format", "model", "state_dict",
"metadata"}`` (tensors and builtins only, so it loads with ``weights_only=True``).
"""

from __future__ import annotations

import abc
import io
import pathlib
import typing

import numpy as np

from apprentice.systems.atomic_file import write_atomically
from apprentice.systems.errors import UsageError
from apprentice.systems.task import task_model

if typing.TYPE_CHECKING:  # torch is imported where a network is built, saved or loaded
    import torch

WEIGHTS_FORMAT = 1
"""Version of the weights file layout; bump it when the layout changes."""


class AffordanceWeightsError(UsageError):
    """A weights file is missing, unreadable, or holds another model than the one asked for."""


def all_pairs() -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """The 368 (state, action, next-state-or--1) triples, in row-major (state, action) order."""
    states, actions = np.meshgrid(
        np.arange(task_model.NUM_STATES), np.arange(task_model.NUM_ACTIONS), indexing="ij"
    )
    states, actions = states.ravel(), actions.ravel()
    return states, actions, task_model.TRANSITIONS[states, actions].astype(np.int64)


def stratified_folds(targets: np.ndarray, folds: int, seed: int) -> list[np.ndarray]:
    """Split pair indices into ``folds`` disjoint held-out sets, each with about the same share
    of afforded and not-afforded pairs; deterministic given ``seed``."""
    if not 2 <= folds <= len(targets):
        raise ValueError(f"folds={folds} must be between 2 and the number of pairs {len(targets)}")
    rng = np.random.default_rng(seed)
    buckets: list[list[int]] = [[] for _ in range(folds)]
    offset = 0
    for group in (
        np.flatnonzero(targets != task_model.NOT_AFFORDED),
        np.flatnonzero(targets == task_model.NOT_AFFORDED),
    ):
        for position, index in enumerate(rng.permutation(group)):
            buckets[(position + offset) % folds].append(int(index))
        offset += len(group)
    return [np.sort(np.asarray(bucket, dtype=np.int64)) for bucket in buckets]


def accuracy(predicted: np.ndarray, targets: np.ndarray) -> dict[str, float | int]:
    """Accuracy of predicted next-state codes against the truth, overall and split by kind.

    ``exact`` counts pairs whose code is right; ``afforded`` / ``not_afforded`` are the exact
    accuracies on the truly afforded / not afforded pairs; ``decision`` counts pairs whose
    afforded-or-not answer is right (all the learner's mask needs).
    """
    predicted, targets = np.asarray(predicted), np.asarray(targets)
    truly_afforded = targets != task_model.NOT_AFFORDED
    said_afforded = predicted != task_model.NOT_AFFORDED
    correct = predicted == targets

    def share(mask: np.ndarray, hits: np.ndarray) -> float:
        return float(hits[mask].mean()) if mask.any() else float("nan")

    everything = np.ones_like(correct)
    return {
        "pairs": int(len(targets)),
        "correct": int(correct.sum()),
        "exact": share(everything, correct),
        "afforded": share(truly_afforded, correct),
        "not_afforded": share(~truly_afforded, correct),
        "decision": share(everything, said_afforded == truly_afforded),
    }


class AffordanceModel(abc.ABC):
    """The interface of a trained predictor: next-state codes for (state, action) codes.

    A predictor wraps a torch ``network``; subclasses define ``NAME``, ``predict`` and
    ``build_network`` (an untrained network of the shape the metadata describes, for loading).
    ``metadata`` holds plain facts about the training (seed, restarts, accuracy), saved beside
    the weights.
    """

    NAME: str = ""

    def __init__(self, network: torch.nn.Module, metadata: dict | None = None):
        self.network = network
        self.metadata = dict(metadata or {})

    @abc.abstractmethod
    def predict(self, states: np.ndarray, actions: np.ndarray) -> np.ndarray:
        """Next-state codes (int64, ``NOT_AFFORDED`` where not afforded), one per pair."""

    @classmethod
    @abc.abstractmethod
    def build_network(cls, metadata: dict) -> torch.nn.Module:
        """An untrained network shaped as ``metadata`` says, to load saved parameters into."""

    def state_dict(self) -> dict[str, torch.Tensor]:
        """The network's parameters, for saving."""
        return self.network.state_dict()

    @classmethod
    def from_state_dict(
        cls, state_dict: dict[str, torch.Tensor], metadata: dict
    ) -> AffordanceModel:
        """A predictor rebuilt from saved parameters and metadata."""
        network = cls.build_network(metadata)
        network.load_state_dict(state_dict)
        return cls(network, metadata)

    def predict_table(self) -> np.ndarray:
        """The prediction for every pair as a (46, 8) int64 table, indexed [state, action]."""
        states, actions, _ = all_pairs()
        table = self.predict(states, actions).reshape(task_model.NUM_STATES, task_model.NUM_ACTIONS)
        return table.astype(np.int64)

    def save(self, path: str | pathlib.Path) -> None:
        """Write the weights file (see the module docstring), creating its folder."""
        import torch

        payload = {
            "format": WEIGHTS_FORMAT,
            "model": self.NAME,
            "state_dict": self.state_dict(),
            "metadata": self.metadata,
        }
        buffer = io.BytesIO()
        torch.save(payload, buffer)
        write_atomically(pathlib.Path(path), buffer.getvalue())

    @classmethod
    def load(cls, path: str | pathlib.Path) -> AffordanceModel:
        """Read a weights file written by ``save`` for this model, with a clear error if the file
        is missing, corrupt or holds another model."""
        import torch

        path = pathlib.Path(path)
        remedy = "run `apprentice train-affordances` to write it again"
        if not path.is_file():
            raise AffordanceWeightsError(f"affordance weights file {path} does not exist; {remedy}")
        try:
            payload = torch.load(path, map_location="cpu", weights_only=True)
        except Exception as error:  # torch raises many kinds for a damaged file
            raise AffordanceWeightsError(
                f"affordance weights file {path} cannot be read ({type(error).__name__}); {remedy}"
            ) from None
        if not isinstance(payload, dict) or payload.get("format") != WEIGHTS_FORMAT:
            raise AffordanceWeightsError(
                f"affordance weights file {path} is not in weights format {WEIGHTS_FORMAT}; "
                f"{remedy}"
            )
        if payload.get("model") != cls.NAME:
            raise AffordanceWeightsError(
                f"affordance weights file {path} holds model {payload.get('model')!r}, "
                f"not {cls.NAME!r}; {remedy}"
            )
        try:
            return cls.from_state_dict(payload["state_dict"], payload.get("metadata", {}))
        except (KeyError, RuntimeError, ValueError) as error:
            raise AffordanceWeightsError(
                f"affordance weights file {path} does not fit the {cls.NAME} network "
                f"({error}); {remedy}"
            ) from None
