"""The shipped affordance weights, the weights file's errors, folds, accuracy, and the
``apprentice train-affordances`` command."""

import json

import numpy as np
import pytest

from apprentice import cli
from apprentice.systems.affordance import models as affordance_models
from apprentice.systems.affordance import training as affordance_training
from apprentice.systems.affordance.common import (
    AffordanceWeightsError,
    accuracy,
    all_pairs,
    stratified_folds,
)
from apprentice.systems.affordance.dmlp import train_dmlp
from apprentice.systems.affordance.onehot import train_onehot
from apprentice.systems.errors import UsageError
from apprentice.systems.task import task_model


@pytest.mark.parametrize("name", ["dmlp", "onehot"])
def test_shipped_weights_predict_all_368_pairs(name):
    model = affordance_models.load_affordance_model(name)
    table = model.predict_table()
    assert table.dtype == np.int64 and table.shape == (46, 8)
    assert int((table == task_model.TRANSITIONS).sum()) == 368


def test_onehot_training_with_the_default_seed_fits_all_368_pairs():
    # (The DMLP's full fit takes several seconds; benchmarks/affordance_accuracy.py measures it.)
    model = affordance_training.train_model("onehot", seed=0)
    assert model.metadata["train_correct"] == 368
    assert int((model.predict_table() == task_model.TRANSITIONS).sum()) == 368


def test_shipped_report_matches_the_shipped_weights():
    report = json.loads((affordance_models.shipped_weights_folder() / "report.json").read_text())
    for name, entry in report["models"].items():
        model = affordance_models.load_affordance_model(name)
        correct = int((model.predict_table() == task_model.TRANSITIONS).sum())
        assert entry["all_pairs"]["correct"] == correct
        assert entry["held_out"]["pairs"] == 368


def test_dmlp_outputs_lie_within_the_fit_margin():
    model = affordance_models.load_affordance_model("dmlp")
    states, actions, targets = all_pairs()
    assert np.max(np.abs(model.outputs(states, actions) - targets)) < 0.5


def test_missing_weights_file_names_it_and_says_what_to_run(tmp_path):
    missing = tmp_path / "nope.pt"
    with pytest.raises(AffordanceWeightsError, match="nope.pt.*apprentice train-affordances"):
        affordance_models.load_affordance_model("dmlp", str(missing))


def test_corrupt_weights_file_is_a_clear_error(tmp_path):
    corrupt = tmp_path / "dmlp.pt"
    corrupt.write_bytes(b"\x00garbage" * 10)
    with pytest.raises(AffordanceWeightsError, match="dmlp.pt cannot be read.*train-affordances"):
        affordance_models.load_affordance_model("dmlp", str(corrupt))


def test_weights_of_the_other_model_are_refused():
    onehot_file = affordance_models.shipped_weights_folder() / "onehot.pt"
    with pytest.raises(AffordanceWeightsError, match="holds model 'onehot', not 'dmlp'"):
        affordance_models.load_affordance_model("dmlp", str(onehot_file))


def test_unknown_model_name_is_a_usage_error():
    with pytest.raises(UsageError, match="unknown affordance model 'mlp'"):
        affordance_models.load_affordance_model("mlp")


def test_save_and_load_round_trip(tmp_path):
    model = affordance_models.load_affordance_model("onehot")
    model.save(tmp_path / "copy.pt")
    again = affordance_models.load_affordance_model("onehot", str(tmp_path / "copy.pt"))
    np.testing.assert_array_equal(again.predict_table(), model.predict_table())
    assert again.metadata == model.metadata


def test_stratified_folds_partition_the_pairs_evenly():
    _, _, targets = all_pairs()
    folds = stratified_folds(targets, 5, seed=0)
    joined = np.concatenate(folds)
    np.testing.assert_array_equal(np.sort(joined), np.arange(368))
    afforded = [int((targets[f] != -1).sum()) for f in folds]
    assert max(afforded) - min(afforded) <= 1 and sum(afforded) == 118
    assert max(len(f) for f in folds) - min(len(f) for f in folds) <= 1


def test_accuracy_splits_afforded_and_not_afforded():
    result = accuracy(np.array([3, -1, 5, -1]), np.array([3, 4, -1, -1]))
    assert result["correct"] == 2 and result["exact"] == 0.5
    assert result["afforded"] == 0.5 and result["not_afforded"] == 0.5
    assert result["decision"] == 0.5


def test_train_affordances_command_writes_weights_and_report(tmp_path, monkeypatch, capsys):
    # Short training keeps the test fast; the full run is benchmarks/affordance_accuracy.py.
    monkeypatch.setitem(
        affordance_training.TRAINERS,
        "dmlp",
        lambda *a, **k: train_dmlp(*a, **k, restarts=1, max_epochs=3),
    )
    monkeypatch.setitem(
        affordance_training.TRAINERS, "onehot", lambda *a, **k: train_onehot(*a, **k, max_epochs=3)
    )
    status = cli.main(["train-affordances", "--out", str(tmp_path), "--folds", "2", "--quiet"])
    assert status == 0
    report = json.loads((tmp_path / "report.json").read_text())
    assert set(report["models"]) == {"dmlp", "onehot"} and report["folds"] == 2
    for name in ("dmlp", "onehot"):
        model = affordance_models.load_affordance_model(name, str(tmp_path / f"{name}.pt"))
        assert report["models"][name]["all_pairs"]["correct"] == int(
            (model.predict_table() == task_model.TRANSITIONS).sum()
        )
    printed = capsys.readouterr().out
    assert "held_out" in printed and "onehot" in printed


@pytest.mark.parametrize(
    "argv, message",
    [
        (["--folds", "1"], "--folds 1"),
        (["--seed", "-3"], "--seed -3"),
    ],
)
def test_train_affordances_bad_arguments_exit_2(argv, message, capsys):
    assert cli.main(["train-affordances", *argv]) == 2
    error = capsys.readouterr().err
    assert message in error and error.count("\n") == 1
