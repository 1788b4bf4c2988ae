"""The affordance answers table kept beside the weights: served without torch while fresh,
rebuilt with torch when stale or damaged, and shipped fresh for the shipped weights."""

import json
import shutil
import subprocess
import sys

import numpy as np
import pytest

from apprentice.systems.affordance import models as affordance_models
from apprentice.systems.affordance.common import AffordanceWeightsError


@pytest.mark.parametrize("name", ["dmlp", "onehot"])
def test_shipped_answers_are_the_networks_and_belong_to_the_shipped_weights(name):
    weights = affordance_models.shipped_weights_folder() / f"{name}.pt"
    entry = json.loads(affordance_models.answers_path(weights).read_text())
    answers = affordance_models.load_affordance_answers(name)
    assert entry["weights_sha256"] == answers.weights_sha256
    np.testing.assert_array_equal(
        answers.table, affordance_models.load_affordance_model(name).predict_table()
    )


def test_fresh_answers_are_read_without_importing_torch():
    probe = (
        "import sys; from apprentice.systems.affordance.models import "
        "load_affordance_answers; load_affordance_answers('dmlp'); "
        "print('torch' in sys.modules)"
    )
    out = subprocess.run(
        [sys.executable, "-c", probe], capture_output=True, text=True, check=True
    ).stdout.strip()
    assert out == "False"


def _copy_weights(tmp_path, name="dmlp"):
    weights = tmp_path / f"{name}.pt"
    shutil.copy(affordance_models.shipped_weights_folder() / f"{name}.pt", weights)
    return weights


def test_answers_of_other_weights_are_rebuilt_and_rewritten(tmp_path):
    weights = _copy_weights(tmp_path)
    cached = affordance_models.answers_path(weights)
    true_table = affordance_models.load_affordance_model("dmlp").predict_table()
    wrong = np.full_like(true_table, -1).tolist()
    cached.write_text(
        json.dumps(
            {
                "format": affordance_models.ANSWERS_FORMAT,
                "model": "dmlp",
                "weights_sha256": "0" * 64,
                "table": wrong,
            }
        )
    )
    answers = affordance_models.load_affordance_answers("dmlp", str(weights))
    np.testing.assert_array_equal(answers.table, true_table)
    assert json.loads(cached.read_text())["weights_sha256"] == answers.weights_sha256


@pytest.mark.parametrize(
    "content",
    [
        "not json",
        '{"format": 1}',
        '{"format": 1, "model": "dmlp", "weights_sha256": "HASH", "table": [[1, 2]]}',
    ],
)
def test_damaged_or_misshapen_answers_are_rebuilt(tmp_path, content):
    weights = _copy_weights(tmp_path)
    digest = affordance_models.load_affordance_answers("dmlp", str(weights)).weights_sha256
    affordance_models.answers_path(weights).write_text(content.replace("HASH", digest))
    answers = affordance_models.load_affordance_answers("dmlp", str(weights))
    np.testing.assert_array_equal(
        answers.table, affordance_models.load_affordance_model("dmlp").predict_table()
    )
    rewritten = json.loads(affordance_models.answers_path(weights).read_text())
    assert rewritten["weights_sha256"] == digest


def test_new_weights_get_their_own_answers(tmp_path):
    weights = _copy_weights(tmp_path, "onehot")
    assert not affordance_models.answers_path(weights).exists()
    answers = affordance_models.load_affordance_answers("onehot", str(weights))
    assert affordance_models.answers_path(weights).is_file()
    assert answers.weights == weights and answers.table.shape == (46, 8)


def test_missing_weights_are_the_same_clear_error(tmp_path):
    with pytest.raises(AffordanceWeightsError, match="nope.pt.*apprentice train-affordances"):
        affordance_models.load_affordance_answers("dmlp", str(tmp_path / "nope.pt"))


def test_corrupt_weights_are_not_hidden_by_an_answers_file(tmp_path):
    weights = _copy_weights(tmp_path)
    affordance_models.load_affordance_answers("dmlp", str(weights))
    weights.write_bytes(b"\x00garbage" * 10)
    with pytest.raises(AffordanceWeightsError, match="dmlp.pt cannot be read"):
        affordance_models.load_affordance_answers("dmlp", str(weights))
