"""``reproduce`` and ``sweep`` run each learning rule (``learner.algorithm``)."""

import csv

import numpy as np

from apprentice.cli import main

SMALL = ["--runs", "2", "--episodes", "4", "--quiet", "--set", "hearing.mode=channel"]


def test_reproduce_runs_q_learning_and_records_the_rule(tmp_path):
    for algorithm in ("sarsa", "q_learning"):
        out = tmp_path / algorithm
        args = ["reproduce", *SMALL, "--setups", "rl", "--workers", "1", "--out", str(out)]
        assert main([*args, "--set", f"learner.algorithm={algorithm}"]) == 0
        assert f"algorithm: {algorithm}" in (out / "config.yaml").read_text()
    with np.load(tmp_path / "sarsa" / "qtables.npz") as sarsa:
        with np.load(tmp_path / "q_learning" / "qtables.npz") as q_learning:
            assert not np.array_equal(sarsa["rl"], q_learning["rl"])


def test_a_sweep_over_the_learning_rule(tmp_path):
    out = tmp_path / "sweep"
    grid = ["--grid", "learner.algorithm=sarsa,q_learning,expected_sarsa"]
    assert main(["sweep", *SMALL, "--workers", "1", "--out", str(out), *grid]) == 0
    with open(out / "summary.csv") as handle:
        rows = list(csv.DictReader(handle))
    assert [row["learner.algorithm"] for row in rows] == ["sarsa", "q_learning", "expected_sarsa"]
