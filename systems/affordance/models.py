"""The affordance predictors by name, and loading their trained weights (shipped or given).

Two predictors share one interface (``affordance_common.AffordanceModel``): ``dmlp``, the
paper's network trained by Levenberg-Marquardt, and ``onehot``, our one-hot classifier. Trained
weights ship as ``models/affordance/<name>.pt`` (written by ``apprentice train-affordances``).
"""

from __future__ import annotations

import pathlib

from apprentice.models import MODELS_DIR
from apprentice.systems.affordance.common import AffordanceModel
from apprentice.systems.affordance.dmlp import DmlpPredictor
from apprentice.systems.affordance.onehot import OneHotPredictor
from apprentice.systems.errors import UsageError

MODELS: dict[str, type[AffordanceModel]] = {"dmlp": DmlpPredictor, "onehot": OneHotPredictor}


def check_model_name(name: str) -> None:
    if name not in MODELS:
        raise UsageError(f"unknown affordance model {name!r}; choose one of {', '.join(MODELS)}")


def shipped_weights_folder() -> pathlib.Path:
    """The folder of the shipped weights: ``models/affordance`` of the installed package."""
    return MODELS_DIR / "affordance"


def weights_file_name(name: str) -> str:
    """The weights file's name for a model, e.g. ``dmlp.pt``."""
    check_model_name(name)
    return f"{name}.pt"


def load_affordance_model(name: str, weights_path: str = "") -> AffordanceModel:
    """The trained predictor ``name`` ("dmlp" or "onehot") from ``weights_path``, or from the
    shipped file when it is empty. A missing or damaged file raises ``AffordanceWeightsError``,
    naming the file and saying to run ``apprentice train-affordances``."""
    check_model_name(name)
    path = pathlib.Path(weights_path) if weights_path else (
        shipped_weights_folder() / weights_file_name(name))
    return MODELS[name].load(path)
