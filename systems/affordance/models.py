"""The affordance predictors by name, loading their trained weights (shipped or given), and
the table of their answers that the learning Diagram serves.

Two predictors share one interface (``common.AffordanceModel``): ``dmlp``, the paper's network
trained by Levenberg-Marquardt, and ``onehot``, our one-hot classifier. Trained weights ship as
``models/affordance/<name>.pt`` (written by ``apprentice train-affordances``).

A predictor's answer depends only on (state, action), 368 inputs, so all a learner needs of a
network is its (46, 8) table of answers (``AffordanceAnswers``). ``load_affordance_answers``
keeps that table beside the weights, in ``<weights>.answers.json``, keyed by the SHA-256 of the
weights file, with the table's own hash (``table_sha256``): while the weights are unchanged
and the table matches its hash it is read back without importing torch (torch's import is most
of a run's start-up); when it is missing, stale (other weights, another format or task size),
damaged or edited (a table that does not match its hash; said on stderr), the network is loaded
with torch, evaluated on the 368 inputs, and the table written again. The shipped weights ship
with their tables. ``AffordanceAnswers.answers_sha256`` names the table a run used (recorded in
``summary.json``).
"""

from __future__ import annotations

import dataclasses
import hashlib
import json
import pathlib
import sys

import numpy as np

from apprentice.models import MODELS_DIR
from apprentice.systems.affordance.common import AffordanceModel, AffordanceWeightsError
from apprentice.systems.atomic_file import write_atomically
from apprentice.systems.errors import UsageError
from apprentice.systems.task.task_model import NOT_AFFORDED, NUM_ACTIONS, NUM_STATES
from apprentice.systems.yaml_file import read_bytes_at_most

MODEL_NAMES = ("dmlp", "onehot")

WEIGHTS_LIMIT = 64 * 1024 * 1024
"""The largest weights file read (bytes; the shipped ones are 7 and 21 kB): a larger one is
refused by its size before it is read."""

ANSWERS_FORMAT = 2
"""Version of the answers file; bump it when a predictor's decoding of its outputs changes
(2: the table's own hash, ``table_sha256``)."""
ANSWERS_LIMIT = 1024 * 1024
"""An answers file larger than this (bytes; they are about 1.3 kB) is not read: recomputed."""


def check_model_name(name: str) -> None:
    if name not in MODEL_NAMES:
        raise UsageError(
            f"unknown affordance model {name!r}; choose one of {', '.join(MODEL_NAMES)}"
        )


def model_class(name: str) -> type[AffordanceModel]:
    """The predictor class of ``name`` (importing it imports torch)."""
    check_model_name(name)
    if name == "dmlp":
        from apprentice.systems.affordance.dmlp import DmlpPredictor

        return DmlpPredictor
    from apprentice.systems.affordance.onehot import OneHotPredictor

    return OneHotPredictor


def shipped_weights_folder() -> pathlib.Path:
    """The folder of the shipped weights: ``models/affordance`` of the installed package."""
    return MODELS_DIR / "affordance"


def weights_file_name(name: str) -> str:
    """The weights file's name for a model, e.g. ``dmlp.pt``."""
    check_model_name(name)
    return f"{name}.pt"


def weights_path(name: str, weights: str = "") -> pathlib.Path:
    """The weights file of model ``name``: ``weights`` if given, else the shipped file."""
    check_model_name(name)
    return pathlib.Path(weights) if weights else shipped_weights_folder() / weights_file_name(name)


def load_affordance_model(name: str, weights: str = "") -> AffordanceModel:
    """The trained predictor ``name`` ("dmlp" or "onehot") from the file ``weights``, or from
    the shipped file when it is empty. A missing or damaged file raises
    ``AffordanceWeightsError``, naming the file and saying to run ``apprentice
    train-affordances``."""
    return model_class(name).load(weights_path(name, weights))


@dataclasses.dataclass(frozen=True)
class AffordanceAnswers:
    """What a trained predictor answers for every (state, action): its (46, 8) int64 table of
    next-state codes (``NOT_AFFORDED`` where not afforded), and the weights it came from."""

    model: str
    weights: pathlib.Path
    weights_sha256: str
    table: np.ndarray

    @property
    def answers_sha256(self) -> str:
        """The table's hash (``table_sha256``): which answers a run used."""
        return table_sha256(self.weights_sha256, self.table)

    def predict_table(self) -> np.ndarray:
        """The table, as ``AffordanceModel.predict_table`` gives it (a fresh copy)."""
        return self.table.copy()


def answers_path(weights: pathlib.Path) -> pathlib.Path:
    """Where the answers of a weights file are kept: beside it, ``<weights>.answers.json``."""
    return weights.with_name(weights.name + ".answers.json")


def load_affordance_answers(name: str, weights: str = "") -> AffordanceAnswers:
    """The answers of predictor ``name`` with the weights file ``weights`` (the shipped one when
    empty): from the answers file when it matches the weights' hash (no torch), else computed
    with torch from the weights and written beside them (see the module docstring). A missing
    weights file raises ``AffordanceWeightsError`` as ``load_affordance_model`` does."""
    path = weights_path(name, weights)
    if not path.is_file():
        raise AffordanceWeightsError(
            f"affordance weights file {path} does not exist; run "
            f"`apprentice train-affordances` to write it again"
        )
    try:
        weights_bytes = read_bytes_at_most(
            path, WEIGHTS_LIMIT, "affordance weights file", AffordanceWeightsError
        )
    except OSError as error:
        raise AffordanceWeightsError(
            f"affordance weights file {path} cannot be read ({error.strerror})"
        ) from None
    digest = hashlib.sha256(weights_bytes).hexdigest()
    table = _read_answers(answers_path(path), name, digest)
    if table is None:
        table = np.asarray(load_affordance_model(name, str(path)).predict_table(), np.int64)
        _write_answers(answers_path(path), name, digest, table)
    table.setflags(write=False)
    return AffordanceAnswers(model=name, weights=path, weights_sha256=digest, table=table)


def _read_answers(path: pathlib.Path, name: str, digest: str) -> np.ndarray | None:
    """The table of an answers file that belongs to these weights and is whole, or None
    (missing, stale, damaged, or a table that does not match its own hash: the caller computes
    it again from the weights)."""
    try:
        if path.stat().st_size > ANSWERS_LIMIT:
            return None
        entry = json.loads(path.read_text())
        if (
            entry.get("format") != ANSWERS_FORMAT
            or entry.get("model") != name
            or entry.get("weights_sha256") != digest
        ):
            return None
        table = np.asarray(entry["table"], dtype=np.int64)
    except (OSError, ValueError, TypeError, KeyError, AttributeError):
        return None
    if (
        table.shape != (NUM_STATES, NUM_ACTIONS)
        or table.min() < NOT_AFFORDED
        or table.max() >= NUM_STATES
    ):
        return None
    if entry.get("table_sha256") != table_sha256(digest, table):
        print(
            f"affordance answers {path} do not match their own hash (edited?); computing them "
            f"again from {path.name.removesuffix('.answers.json')}",
            file=sys.stderr,
        )
        return None
    return table


def table_sha256(weights_sha256: str, table: np.ndarray) -> str:
    """The hash of an answers table, tied to its weights: SHA-256 over the weights' hash and
    the table's int64 values in row order (what ``summary.json`` records as
    ``affordance.answers_sha256``)."""
    values = np.ascontiguousarray(table, dtype="<i8").tobytes()
    return hashlib.sha256(weights_sha256.encode() + values).hexdigest()


def _write_answers(path: pathlib.Path, name: str, digest: str, table: np.ndarray) -> None:
    text = (
        json.dumps(
            {
                "format": ANSWERS_FORMAT,
                "model": name,
                "weights_sha256": digest,
                "table_sha256": table_sha256(digest, table),
                "table": table.tolist(),
            },
            separators=(",", ":"),
        )
        + "\n"
    )
    try:
        write_atomically(path, text)
    except OSError:
        pass  # a read-only folder (an installed package): the answers are recomputed next time
