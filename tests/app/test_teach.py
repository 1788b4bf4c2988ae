"""``apprentice teach`` end to end: a scripted person types free words through a pipe."""

import csv
import os
import signal
import subprocess
import sys

import numpy as np
import pytest

from apprentice.cli import main
from apprentice.systems.task.task_model import ACTIONS, OPTIMAL_ACTIONS, STATES

DESCRIBED = {state.describe(): code for code, state in enumerate(STATES)}
SAID = {
    "get sponge": "could you grab the sponge",
    "get cup": "please take the cup",
    "drop sponge": "put the sponge down",
    "drop cup": "place the cup here",
    "go home": "go back home",
    "go left": "move over to the left",
    "go right": "head to the right side please",
    "clean": "scrub it",
}
"""What the scripted person types for each class: free words, not the instruction sentences
(except where the free words are one: "put the sponge down", "go back home")."""


def start_teach(tmp_path, *args):
    command = [
        sys.executable,
        "-m",
        "apprentice.cli",
        "teach",
        "--out",
        str(tmp_path / "out"),
        *args,
    ]
    return subprocess.Popen(
        command,
        stdin=subprocess.PIPE,
        stdout=subprocess.PIPE,
        stderr=open(tmp_path / "stderr.txt", "w"),
        text=True,
        bufsize=1,
        env=dict(os.environ, PYTHONUNBUFFERED="1"),
    )


def waiting_state(line: str) -> int | None:
    """The state code of a "waiting for advice" line, or None for any other line."""
    if "| waiting" not in line:
        return None
    described = line.split(": ", 1)[1].split(" | waiting")[0]
    return DESCRIBED[described]


def read_csv(path):
    with open(path, newline="") as handle:
        return list(csv.DictReader(handle))


@pytest.mark.slow
def test_a_person_typing_the_optimal_action_teaches_the_13_action_policy(tmp_path):
    teach = start_teach(tmp_path, "--channels", "keyboard", "--pace", "30", "--episodes", "14")
    typed = 0
    for line in teach.stdout:
        state = waiting_state(line)
        if state is not None:
            action = ACTIONS[int(np.flatnonzero(OPTIMAL_ACTIONS[state])[0])]
            teach.stdin.write(SAID[action] + "\n")
            teach.stdin.flush()
            typed += 1
    assert teach.wait(timeout=60) == 0, (tmp_path / "stderr.txt").read_text()
    out = tmp_path / "out"
    advice = read_csv(out / "advice.csv")
    assert len(advice) == typed > 14 * 11
    assert all(row["channel"] == "keyboard" and row["followed"] == "yes" for row in advice)
    assert {row["understood"] for row in advice} == set(ACTIONS)
    assert {row["said"] for row in advice} <= set(SAID.values())
    episodes = read_csv(out / "episodes.csv")
    assert [row["episode"] for row in episodes] == [str(e) for e in range(1, 15)]
    assert all(row["setup"] == "teach" and row["reward"] == "1" for row in episodes)
    assert (out / "actions_per_episode.png").stat().st_size > 10_000
    # The greedy policy of what was learnt cleans the table on a shortest path.
    simulate = subprocess.run(
        [
            sys.executable,
            "-m",
            "apprentice.cli",
            "simulate",
            "--robot",
            "symbolic",
            "--policy",
            "qtable",
            "--qtable",
            str(out / "qtable.npz"),
            "--qtable-setup",
            "teach",
            "--no-viewer",
        ],
        capture_output=True,
        text=True,
        timeout=300,
    )
    assert "episode 1: 13 actions, reward 1" in simulate.stdout, simulate.stderr


@pytest.mark.slow
def test_ctrl_c_keeps_everything_up_to_the_last_finished_action(tmp_path):
    teach = start_teach(tmp_path, "--channels", "keyboard", "--pace", "60")
    answered = 0
    for line in teach.stdout:
        state = waiting_state(line)
        if state is None:
            continue
        if answered == 5:
            teach.send_signal(signal.SIGINT)
            break
        action = ACTIONS[int(np.flatnonzero(OPTIMAL_ACTIONS[state])[0])]
        teach.stdin.write(SAID[action] + "\n")
        teach.stdin.flush()
        answered += 1
    rest = teach.stdout.read()
    assert teach.wait(timeout=60) == 130, (tmp_path / "stderr.txt").read_text()
    assert "(interrupted)" in rest
    assert (
        f"interrupted: everything up to the last finished action is kept in {tmp_path / 'out'}/"
    ) in (tmp_path / "stderr.txt").read_text()
    out = tmp_path / "out"
    advice = read_csv(out / "advice.csv")
    assert [row["followed"] for row in advice] == ["yes"] * 5
    assert [int(row["step"]) for row in advice] == [2, 3, 4, 5, 6]
    assert read_csv(out / "episodes.csv") == []  # no episode finished
    with np.load(out / "qtable.npz") as tables:
        assert tables["teach"].shape == (1, 46, 8)
    assert (out / "config.yaml").is_file() and (out / "actions_per_episode.png").is_file()
    assert (out / "command.txt").read_text() == "teach\n"


@pytest.mark.parametrize(
    "args, message",
    [
        (["--pace", "-1"], "--pace -1 must be at least 0"),
        (["--episodes", "0"], "--episodes 0 must be at least 1"),
        (["--channels", "voice"], "needs --listen DIR"),
        (["--channels", "telepathy"], "teacher.human.channels"),
        (["--listen", "/no/such/folder"], "teacher.human.listen"),
    ],
)
def test_bad_options_are_refused_with_one_line(args, message, capsys, tmp_path):
    assert main(["teach", "--out", str(tmp_path / "out"), *args]) == 2
    assert message in capsys.readouterr().err


def test_an_out_folder_holding_a_session_is_refused(capsys, tmp_path):
    (tmp_path / "advice.csv").write_text("time\n")
    assert main(["teach", "--out", str(tmp_path), "--channels", "scripted"]) == 2
    assert "already holds a teaching session" in capsys.readouterr().err


def test_another_commands_folder_is_refused_untouched(capsys, tmp_path):
    (tmp_path / "command.txt").write_text("reproduce\n")
    (tmp_path / "episodes.csv").write_text("setup,run,episode,actions,reward\n")
    assert main(["teach", "--out", str(tmp_path), "--channels", "scripted"]) == 2
    assert "holds the results of `apprentice reproduce`" in capsys.readouterr().err
    assert sorted(p.name for p in tmp_path.iterdir()) == ["command.txt", "episodes.csv"]
