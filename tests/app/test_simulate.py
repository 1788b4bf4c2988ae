"""``apprentice simulate``: the Baxter cleans the table in 13 actions in Meshcat (with a saved
recording), the other policies run, and bad input is a one-line usage error."""

import csv
import io
import re
import sys
import urllib.request

import numpy as np

from apprentice import episode_progress
from apprentice.cli import main
from apprentice.systems.learning.policy_driver import optimal_policy


def _episodes(folder):
    with open(folder / "episodes.csv") as stream:
        return list(csv.DictReader(stream))


class _WaitingTerminal(io.StringIO):
    """A terminal's stdin: at the prompt, the Meshcat page it names is fetched, then Enter."""

    def __init__(self, capsys):
        super().__init__()
        self.capsys, self.printed, self.stderr_text, self.pages = capsys, "", "", []

    def isatty(self):
        return True

    def readline(self, *args):
        captured = self.capsys.readouterr()
        self.printed, self.stderr_text = (
            self.printed + captured.out,
            self.stderr_text + captured.err,
        )
        url = re.search(r"Meshcat stays at (\S+): press Enter", self.printed).group(1)
        with urllib.request.urlopen(url, timeout=10) as page:
            self.pages.append((page.status, b"meshcat" in page.read().lower()))
        return "\n"


def test_baxter_optimal_episode_with_recording(tmp_path, capsys, monkeypatch):
    """Progress lines while the episode runs; at a terminal, the Meshcat page still served after
    the episode ended, until Enter."""
    monkeypatch.setattr(episode_progress, "EVERY", 0.5)
    terminal = _WaitingTerminal(capsys)
    monkeypatch.setattr(sys, "stdin", terminal)
    html = tmp_path / "episode.html"
    assert (
        main(
            [
                "simulate",
                "--robot",
                "baxter",
                "--policy",
                "optimal",
                "--html",
                str(html),
                "--out",
                str(tmp_path),
            ]
        )
        == 0
    )
    captured = capsys.readouterr()
    out = terminal.printed + captured.out
    assert "Meshcat: http" in out
    assert terminal.pages == [(200, True)]
    errors = terminal.stderr_text + captured.err
    progress = [line for line in errors.splitlines() if "real-time factor" in line]
    assert progress and all(line.startswith("  episode 1 of 1: ") for line in progress)
    rows = _episodes(tmp_path)
    assert rows == [
        {"setup": "optimal", "run": "0", "episode": "1", "actions": "13", "reward": "1"}
    ]
    page = html.read_text()
    assert page.startswith("<!DOCTYPE html>") and "dirt" in page
    assert (tmp_path / "config.yaml").read_text().count("robot: baxter") == 1


def test_baxter_learning_episode_with_the_teacher(tmp_path, capsys, monkeypatch):
    """A teacher that always speaks, heard perfectly, guides every action after the learner's
    own first one, so the Baxter cleans the table on a shortest path from there (13 actions,
    or 15 after a first `go`). The learner's progress shows while the episode runs."""
    monkeypatch.setattr(episode_progress, "EVERY", 0.5)
    assert (
        main(
            [
                "simulate",
                "--robot",
                "baxter",
                "--policy",
                "learn",
                "--episodes",
                "1",
                "--max-actions",
                "30",
                "--no-viewer",
                "--out",
                str(tmp_path),
                "--set",
                "teacher.feedback_probability=1",
                "--set",
                "teacher.consistency=1",
                "--set",
                "hearing.mode=channel",
                "--set",
                "hearing.sentence_accuracy=1",
            ]
        )
        == 0
    )
    (row,) = _episodes(tmp_path)
    assert row["setup"] == "irl_snowflake_1m" and row["reward"] == "1"
    assert int(row["actions"]) in (13, 15)
    progress = [line for line in capsys.readouterr().err.splitlines() if "simulated in" in line]
    counts = [int(re.search(r"of 1: (\d+) actions", line).group(1)) for line in progress]
    assert len(counts) >= 3 and counts == sorted(counts) and counts[-1] > 0


def test_symbolic_learning_and_qtable_policies(tmp_path):
    assert (
        main(
            [
                "simulate",
                "--robot",
                "symbolic",
                "--policy",
                "learn",
                "--episodes",
                "3",
                "--out",
                str(tmp_path / "learn"),
            ]
        )
        == 0
    )
    rows = _episodes(tmp_path / "learn")
    assert [row["episode"] for row in rows] == ["1", "2", "3"]
    assert all(row["setup"] == "irl_snowflake_1m" for row in rows)
    tables = tmp_path / "qtables.npz"
    np.savez(tables, rl=optimal_policy(np.random.default_rng(0))[None])
    assert (
        main(
            [
                "simulate",
                "--robot",
                "symbolic",
                "--policy",
                "qtable",
                "--qtable",
                str(tables),
                "--qtable-setup",
                "rl",
                "--out",
                str(tmp_path / "q"),
            ]
        )
        == 0
    )
    assert _episodes(tmp_path / "q")[0]["actions"] == "13"


def test_an_out_of_another_config_is_refused_before_any_work(tmp_path, capsys):
    out = tmp_path / "run"
    assert main(["simulate", "--robot", "symbolic", "--policy", "optimal", "--out", str(out)]) == 0
    before = (out / "episodes.csv").read_bytes()
    assert (
        main(
            [
                "simulate",
                "--robot",
                "symbolic",
                "--policy",
                "optimal",
                "--seed",
                "5",
                "--out",
                str(out),
            ]
        )
        == 2
    )
    assert "different config" in capsys.readouterr().err
    assert (out / "episodes.csv").read_bytes() == before


def test_bad_input_is_a_usage_error(tmp_path, capsys):
    assert main(["simulate", "--policy", "qtable", "--no-viewer"]) == 2
    assert "--qtable FILE" in capsys.readouterr().err
    assert main(["simulate", "--robot", "symbolic", "--html", str(tmp_path / "x.html")]) == 2
    assert "--html" in capsys.readouterr().err
    assert main(["simulate", "--set", "baxter.planner=Dijkstra", "--no-viewer"]) == 2
    assert "baxter.planner" in capsys.readouterr().err
    tables = tmp_path / "bad.npz"
    np.savez(tables, rl=np.zeros((2, 3)))
    assert (
        main(
            [
                "simulate",
                "--policy",
                "qtable",
                "--qtable",
                str(tables),
                "--qtable-setup",
                "rl",
                "--robot",
                "symbolic",
            ]
        )
        == 2
    )
    assert "shape" in capsys.readouterr().err
