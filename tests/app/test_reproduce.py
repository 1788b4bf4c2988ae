"""``apprentice reproduce`` end to end: files, determinism across workers, resume, bad input."""

import csv
import json

import numpy as np
import pytest

from apprentice import experiment
from apprentice.cli import main

SMALL = ["--runs", "4", "--episodes", "6", "--quiet", "--set", "runs_per_task=2"]
RESULT_FILES = ("config.yaml", "episodes.csv", "summary.json", "qtables.npz", "fig11.png")


def reproduce(out, *extra):
    return main(["reproduce", *SMALL, "--out", str(out), *extra])


def contents(folder):
    return {name: (folder / name).read_bytes() for name in RESULT_FILES}


def test_writes_every_result_file(tmp_path):
    assert reproduce(tmp_path / "a", "--workers", "1") == 0
    out = tmp_path / "a"
    with open(out / "episodes.csv") as handle:
        rows = list(csv.DictReader(handle))
    assert list(rows[0]) == ["setup", "run", "episode", "actions", "reward"]
    assert len(rows) == 3 * 4 * 6
    assert {row["setup"] for row in rows} == {"rl", "irl_pro1_1m", "irl_snowflake_1m"}
    summary = json.loads((out / "summary.json").read_text())
    assert len(summary["setups"]["rl"]["mean_actions"]) == 6
    with np.load(out / "qtables.npz") as q:
        assert q["rl"].shape == (4, 46, 8)
    assert (out / "fig11.png").read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


def test_same_seed_same_files_whatever_the_workers(tmp_path):
    assert reproduce(tmp_path / "one", "--workers", "1") == 0
    assert reproduce(tmp_path / "two", "--workers", "2") == 0
    assert contents(tmp_path / "one") == contents(tmp_path / "two")


def test_a_killed_run_finishes_the_missing_tasks_and_keeps_the_rest(tmp_path, monkeypatch, capsys):
    out = tmp_path / "run"
    real_save = experiment.RunFolder.save_part
    saved = []

    def save_then_die(self, task, arrays):
        if len(saved) == 2:
            raise KeyboardInterrupt
        real_save(self, task, arrays)
        saved.append(task)

    monkeypatch.setattr(experiment.RunFolder, "save_part", save_then_die)
    assert reproduce(out, "--workers", "1") == 130  # Ctrl-C: what is kept, how to resume
    error = capsys.readouterr().err.strip().splitlines()
    assert error == [
        f"apprentice reproduce: interrupted: 2 finished task(s) are kept in "
        f"{out}/; rerun the same command to run only the rest"
    ]
    parts = sorted((out / "parts").rglob("*.npz"))
    assert len(parts) == 2 and not (out / "episodes.csv").exists()
    kept = {path: path.stat().st_mtime_ns for path in parts}
    monkeypatch.setattr(experiment.RunFolder, "save_part", real_save)
    stale = out / "parts" / "rl" / ".runs_0002-0003.npz.apprentice-abc12345.tmp"  # cut short
    stale.write_bytes(b"half")
    assert reproduce(out, "--workers", "1") == 0
    assert not stale.exists()
    assert {path: path.stat().st_mtime_ns for path in parts} == kept
    assert reproduce(tmp_path / "fresh", "--workers", "1") == 0
    assert contents(out) == contents(tmp_path / "fresh")
    assert not list(out.rglob("*.tmp"))


def test_a_failing_task_is_retried_reported_and_the_rest_kept(tmp_path, capsys, monkeypatch):
    from apprentice import worker

    real_simulate = worker.simulate_task

    def fail_for_pro1(config, task):
        if task.setup == "irl_pro1_1m":
            raise RuntimeError("the simulated worker broke")
        return real_simulate(config, task)

    monkeypatch.setattr(worker, "simulate_task", fail_for_pro1)  # inherited by forked workers
    out = tmp_path / "run"
    assert reproduce(out, "--workers", "2") == 1
    error = capsys.readouterr().err
    assert "retrying once" in error and "failed twice" in error
    assert "set-up irl_pro1_1m, runs 0-1" in error and "the simulated worker broke" in error
    assert len(list((out / "parts" / "rl").glob("*.npz"))) == 2
    assert not (out / "parts" / "irl_pro1_1m").exists()
    monkeypatch.setattr(worker, "simulate_task", real_simulate)
    assert reproduce(out, "--workers", "2") == 0


def test_an_out_of_another_config_is_refused_untouched(tmp_path, capsys):
    out = tmp_path / "run"
    assert reproduce(out, "--workers", "1") == 0
    before = contents(out)
    assert reproduce(out, "--workers", "1", "--set", "learner.alpha=0.5") == 2
    error = capsys.readouterr().err.strip().splitlines()
    assert len(error) == 1 and "learner.alpha" in error[0] and "different config" in error[0]
    assert contents(out) == before


@pytest.mark.parametrize(
    "arguments, named",
    [
        (["--setups", "rl,irl_ub2"], "irl_ub2"),
        (["--set", "learner.epsilon=2"], "learner.epsilon"),
        (["--set", "teacher.colour=red"], "colour"),
        (["--runs", "0"], "runs"),
        (["--workers", "0"], "--workers"),
    ],
)
def test_bad_input_is_one_line_and_exit_2(tmp_path, capsys, arguments, named):
    out = tmp_path / "bad"
    assert main(["reproduce", *SMALL, "--out", str(out), *arguments]) == 2
    error = capsys.readouterr().err.strip().splitlines()
    assert len(error) == 1 and named in error[0]
    assert not out.exists()


def test_a_corrupt_weights_file_is_named_before_any_work(tmp_path, capsys):
    weights = tmp_path / "broken.pt"
    weights.write_bytes(b"not a torch file")
    out = tmp_path / "run"
    assert (
        main(["reproduce", *SMALL, "--out", str(out), "--set", f"affordance.weights={weights}"])
        == 2
    )
    error = capsys.readouterr().err.strip().splitlines()
    assert len(error) == 1 and "broken.pt" in error[0]
    assert not out.exists()


def test_help_lists_the_commands(capsys):
    with pytest.raises(SystemExit):
        main(["--help"])
    assert "reproduce" in capsys.readouterr().out
