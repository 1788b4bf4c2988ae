"""``apprentice sweep`` end to end on tiny grids: files, determinism across workers and
backends, resume after a kill, refused folders, failures retried and reported, bad grids."""

import csv
import os
import signal
import subprocess
import sys

import numpy as np
import pytest

from apprentice import sweep, worker
from apprentice.cli import main
from apprentice.results import RunFolder

SMALL = ["--runs", "2", "--episodes", "5", "--quiet", "--set", "runs_per_task=1"]
GRID = ["--grid", "L=0.2,1", "--grid", "C=0.5,1"]
OUTPUTS = ("episodes.csv", "summary.csv")


def run_sweep(out, *extra):
    return main(["sweep", *SMALL, "--out", str(out), *extra])


def rows(path):
    with open(path) as handle:
        return list(csv.DictReader(handle))


def outputs(folder):
    return {name: (folder / name).read_bytes() for name in OUTPUTS}


def parts(folder):
    return sorted((folder / "points").rglob("*.npz"))


def test_writes_the_tables_and_figures_with_a_column_per_swept_field(tmp_path):
    out = tmp_path / "s"
    assert run_sweep(out, *GRID, "--workers", "2") == 0
    episodes = rows(out / "episodes.csv")
    assert list(episodes[0]) == [
        "point",
        "teacher.feedback_probability",
        "teacher.consistency",
        "setup",
        "run",
        "episode",
        "actions",
        "reward",
    ]
    assert len(episodes) == 4 * 2 * 5
    assert {(r["teacher.feedback_probability"], r["teacher.consistency"]) for r in episodes} == {
        ("0.2", "0.5"),
        ("0.2", "1.0"),
        ("1.0", "0.5"),
        ("1.0", "1.0"),
    }
    assert {r["setup"] for r in episodes} == {"irl_pro1_1m"}
    summary = rows(out / "summary.csv")
    assert [r["point"] for r in summary] == ["0", "1", "2", "3"]
    assert all(r["runs"] == "2" and r["failed_runs"] == "0" for r in summary)
    for name in ("heatmap.png", "curves.png"):
        assert (out / name).read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    assert len(parts(out)) == 4 * 2
    assert not (out / "failures.csv").exists()


def test_a_point_equal_to_the_scenario_gives_the_numbers_of_reproduce(tmp_path):
    assert run_sweep(tmp_path / "s", "--grid", "C=0.5,0.9", "--workers", "1") == 0
    assert (
        main(
            [
                "reproduce",
                *SMALL,
                "--setups",
                "irl_pro1_1m",
                "--workers",
                "1",
                "--out",
                str(tmp_path / "r"),
            ]
        )
        == 0
    )
    swept = [
        (r["run"], r["episode"], r["actions"])
        for r in rows(tmp_path / "s/episodes.csv")
        if r["teacher.consistency"] == "0.9"
    ]
    reproduced = [(r["run"], r["episode"], r["actions"]) for r in rows(tmp_path / "r/episodes.csv")]
    assert swept == reproduced


def test_microphone_placement_and_learner_fields(tmp_path):
    out = tmp_path / "s"
    assert (
        run_sweep(
            out,
            "--grid",
            "mic=snowflake:normal,pro1:1m",
            "--grid",
            "learner.epsilon=0.1",
            "--setup",
            "irl_snowflake_1m",
        )
        == 0
    )
    summary = rows(out / "summary.csv")
    assert [
        (r["setup.microphone"], r["setup.placement"], r["learner.epsilon"]) for r in summary
    ] == [("snowflake", "normal", "0.1"), ("pro1", "1m", "0.1")]
    assert {r["setup"] for r in summary} == {"irl_snowflake_1m"}
    assert not (out / "heatmap.png").exists()
    assert float(summary[0]["feedback_rate"]) > float(summary[1]["feedback_rate"])


def test_a_point_without_its_speech_pool_fails_before_any_work(tmp_path, capsys):
    out = tmp_path / "s"
    assert (
        run_sweep(
            out,
            "--grid",
            "hearing.noise_draws=3,7",
            "--set",
            "hearing.mode=speech",
            "--setup",
            "irl_snowflake_1m",
        )
        == 2
    )
    error = capsys.readouterr().err.strip().splitlines()
    assert len(error) == 1 and "hearing.noise_draws=7" in error[0]
    assert "build-speech-cache" in error[0]
    assert not out.exists()


def test_same_results_whatever_the_workers(tmp_path):
    assert run_sweep(tmp_path / "one", *GRID, "--workers", "1") == 0
    assert run_sweep(tmp_path / "two", *GRID, "--workers", "2") == 0
    assert outputs(tmp_path / "one") == outputs(tmp_path / "two")


def test_a_killed_sweep_reruns_only_the_missing_tasks(tmp_path, monkeypatch, capsys):
    out = tmp_path / "s"
    real_save = RunFolder.save_part
    saved = []

    def save_then_die(self, task, arrays):
        if len(saved) == 3:
            raise KeyboardInterrupt
        real_save(self, task, arrays)
        saved.append(task)

    monkeypatch.setattr(RunFolder, "save_part", save_then_die)
    assert run_sweep(out, *GRID, "--workers", "2") == 130  # Ctrl-C: what is kept, how to go on
    error = capsys.readouterr().err.strip().splitlines()
    assert error[-1] == (
        f"apprentice sweep: interrupted: 3 finished task(s) are kept in "
        f"{out}/; rerun the same command to run only the rest"
    )
    kept = {path: path.stat().st_mtime_ns for path in parts(out)}
    assert len(kept) == 3 and not (out / "episodes.csv").exists()
    monkeypatch.setattr(RunFolder, "save_part", real_save)
    ran = []
    real_run_missing = sweep.run_missing

    def counting(jobs, folders, make_backend, progress=True):
        failures, count = real_run_missing(jobs, folders, make_backend, progress)
        ran.append(count)
        return failures, count

    monkeypatch.setattr(sweep, "run_missing", counting)
    assert run_sweep(out, *GRID, "--workers", "2") == 0
    assert ran == [8 - 3]
    assert all(path.stat().st_mtime_ns == mtime for path, mtime in kept.items())
    assert run_sweep(tmp_path / "fresh", *GRID, "--workers", "2") == 0
    assert outputs(out) == outputs(tmp_path / "fresh")
    assert not list(out.rglob("*.tmp"))


@pytest.mark.parametrize(
    "change, named",
    [
        (["--grid", "L=0.2,1", "--grid", "C=0.5,0.7"], "another grid"),
        (GRID + ["--set", "learner.alpha=0.5"], "learner.alpha"),
    ],
)
def test_an_out_of_another_sweep_is_refused_untouched(tmp_path, capsys, change, named):
    out = tmp_path / "s"
    assert run_sweep(out, *GRID, "--workers", "2") == 0
    before = outputs(out)
    capsys.readouterr()
    assert run_sweep(out, *change) == 2
    error = capsys.readouterr().err.strip().splitlines()
    assert len(error) == 1 and named in error[0]
    assert outputs(out) == before


def failing_once_then(tmp_path, action, target_runs=(1,), times=1):
    """A simulate_task that does ``action`` for the first ``times`` attempts of the task of
    point C=1 with ``target_runs`` (counted in a file, since each attempt is a new process)."""
    real = worker.simulate_task
    counter = tmp_path / "attempts"

    def flaky(config, task):
        if config.teacher.consistency == 1.0 and task.runs == target_runs:
            attempts = len(counter.read_text()) if counter.exists() else 0
            counter.write_text("x" * (attempts + 1))
            if attempts < times:
                action()
        return real(config, task)

    return flaky


def raise_error():
    raise RuntimeError("injected failure")


def test_a_task_that_raises_is_reported_with_its_point_and_seed_and_retried(
    tmp_path, monkeypatch, capsys
):
    monkeypatch.setattr(worker, "simulate_task", failing_once_then(tmp_path, raise_error))
    assert run_sweep(tmp_path / "s", "--grid", "C=0.5,1", "--seed", "7") == 0
    error = capsys.readouterr().err
    assert "point 1 (C=1), set-up irl_pro1_1m, runs 1-1, seed 7" in error
    assert "RuntimeError: injected failure; retrying once" in error
    assert rows(tmp_path / "s/summary.csv")[1]["runs"] == "2"


def test_a_worker_that_dies_is_reported_and_retried(tmp_path, monkeypatch, capsys):
    die = failing_once_then(tmp_path, lambda: os.kill(os.getpid(), signal.SIGKILL))
    monkeypatch.setattr(worker, "simulate_task", die)
    assert run_sweep(tmp_path / "s", "--grid", "C=0.5,1", "--workers", "2") == 0
    assert "the worker process died (signal SIGKILL); retrying once" in capsys.readouterr().err


def test_a_task_that_fails_twice_is_listed_and_a_rerun_completes_it(tmp_path, monkeypatch, capsys):
    out = tmp_path / "s"
    monkeypatch.setattr(worker, "simulate_task", failing_once_then(tmp_path, raise_error, times=2))
    assert run_sweep(out, "--grid", "C=0.5,1") == 1
    error = capsys.readouterr().err
    assert "giving up" in error and "failed twice" in error
    failed = rows(out / "failures.csv")
    assert [(r["point"], r["first_run"], r["seed"], r["attempts"]) for r in failed] == [
        ("1", "1", "0", "2")
    ]
    assert rows(out / "summary.csv")[1]["failed_runs"] == "1"
    assert len(rows(out / "episodes.csv")) == (2 + 1) * 5
    assert run_sweep(out, "--grid", "C=0.5,1") == 0
    assert not (out / "failures.csv").exists()
    assert len(rows(out / "episodes.csv")) == 4 * 5


@pytest.mark.parametrize(
    "grid, named",
    [
        (["--grid", "C=0.5,1.5"], "teacher.consistency = 1.5"),
        (["--grid", "learner.alpah=0.1"], "alpah"),
        (["--grid", "learner.alpha=abc"], "learner.alpha=abc"),
        (["--grid", "L=0.1,0.10"], "repeated"),
        (["--grid", "L=0.1,"], "empty"),
        (["--grid", "L"], "FIELD=v1,v2"),
        (["--grid", "mic=snowflake"], "snowflake"),
        (["--grid", "mic=ub2:1m"], "ub2"),
        (["--grid", "setup.name=a,b"], "--setup"),
        (["--grid", "setups=1,2"], "not a single value"),
        (["--grid", "learner=1,2"], "is a section"),
        (["--grid", "L=0,1", "--grid", "teacher.feedback_probability=0.5"], "both sweep"),
        ([], "--grid"),
        (["--grid", "L=0,1", "--setup", "irl_ub2"], "irl_ub2"),
        (["--grid", "L=0,1", "--curves", "9"], "--curves"),
        (["--grid", "L=0,1", "--address", "auto"], "--backend ray"),
    ],
)
def test_a_bad_grid_is_one_line_and_exit_2(tmp_path, capsys, grid, named):
    out = tmp_path / "bad"
    assert main(["sweep", *SMALL, "--out", str(out), *grid]) == 2
    error = capsys.readouterr().err.strip().splitlines()
    assert len(error) == 1 and named in error[0], error
    assert not out.exists()


def test_ray_backend_without_ray_says_how_to_install_it(tmp_path, capsys, monkeypatch):
    monkeypatch.setitem(sys.modules, "ray", None)
    assert run_sweep(tmp_path / "s", *GRID, "--backend", "ray") == 2
    error = capsys.readouterr().err.strip()
    assert 'pip install -e ".[ray]"' in error and "\n" not in error


def test_ray_and_the_local_pool_give_identical_results(tmp_path):
    pytest.importorskip("ray")
    assert run_sweep(tmp_path / "local", *GRID, "--workers", "2") == 0
    command = [
        sys.executable,
        "-m",
        "apprentice.cli",
        "sweep",
        *SMALL,
        *GRID,
        "--backend",
        "ray",
        "--workers",
        "2",
        "--out",
        str(tmp_path / "ray"),
    ]
    finished = subprocess.run(command, capture_output=True, text=True, timeout=240)
    assert finished.returncode == 0, finished.stderr[-2000:]
    assert outputs(tmp_path / "ray") == outputs(tmp_path / "local")


def test_summary_measures_of_known_curves():
    from apprentice.sweep_summary import first_near_optimal_episode, point_measures

    actions = np.array([[100] * 5 + [14] + [20] * 14, [30] * 10 + [13] * 10, [50] * 20])
    arrays = {
        "episode_actions": actions,
        "decisions": np.array([10, 10, 20]),
        "advice_correct": np.array([1, 2, 3]),
    }
    first = first_near_optimal_episode(actions)
    assert first[0] == 6 and first[1] == 11 and np.isnan(first[2])
    row = point_measures(arrays)
    assert row["runs"] == 3 and row["episodes"] == 20
    assert row["early"] == pytest.approx(((500 + 14 + 80) / 10 + 30 + 50) / 3)
    assert row["near_optimal_episode"] == 8.5 and row["near_optimal_episode_std"] == 2.5
    assert row["near_optimal_missed"] == 1
    assert row["final"] == pytest.approx((20 + 13 + 50) / 3)
    assert row["feedback_rate"] == pytest.approx(6 / 40)
