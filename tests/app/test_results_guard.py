"""A results folder has one writer at a time, and a command refused at its start leaves no
new folder behind (``apprentice.folder_lock``)."""

import fcntl
import os
import subprocess
import sys
import time

import pytest

from apprentice.cli import main
from apprentice.folder_lock import LOCK_FILE, lock_folder

SMALL = ["--runs", "1", "--episodes", "1", "--quiet", "--set", "runs_per_task=1", "--workers", "1"]

HOLD = """
import sys, time
from apprentice.folder_lock import lock_folder
lock_folder(sys.argv[1], "teach")
print("locked", flush=True)
time.sleep(60)
"""


@pytest.fixture
def held(tmp_path):
    """A folder whose lock another process (an ``apprentice teach`` stand-in) holds."""
    out = tmp_path / "held"
    out.mkdir()
    holder = subprocess.Popen(
        [sys.executable, "-c", HOLD, str(out)], stdout=subprocess.PIPE, text=True
    )
    assert holder.stdout.readline().strip() == "locked"
    yield out, holder.pid
    holder.kill()
    holder.wait()


def one_line_error(capsys):
    lines = capsys.readouterr().err.strip().splitlines()
    assert len(lines) == 1, lines
    return lines[0]


@pytest.mark.parametrize(
    "command",
    [
        ["reproduce", *SMALL, "--setups", "rl"],
        ["simulate", "--robot", "symbolic", "--policy", "optimal", "--episodes", "1"],
        ["teach", "--channels", "scripted", "--episodes", "1", "--pace", "0"],
    ],
)
def test_a_folder_in_use_by_another_process_is_refused_naming_it(held, capsys, command):
    out, pid = held
    assert main([*command, "--out", str(out)]) == 2
    error = one_line_error(capsys)
    assert f"--out {out} is in use by `apprentice teach` (pid {pid})" in error
    assert sorted(path.name for path in out.iterdir()) == [LOCK_FILE]


def test_the_lock_is_free_again_when_its_process_ends(held, capsys):
    out, pid = held
    os.kill(pid, 9)
    os.waitpid(pid, 0)
    assert main(["reproduce", *SMALL, "--setups", "rl", "--out", str(out)]) == 0
    assert (out / "episodes.csv").is_file()


def test_a_lock_held_through_another_open_file_is_refused(tmp_path):
    out = tmp_path / "R"
    out.mkdir()
    with open(out / LOCK_FILE, "w") as other:
        fcntl.flock(other, fcntl.LOCK_EX | fcntl.LOCK_NB)
        with pytest.raises(Exception, match="is in use by another process"):
            lock_folder(out, "reproduce")


def test_two_reproduce_on_one_folder_at_once_one_is_refused(tmp_path):
    out = tmp_path / "R"
    command = [sys.executable, "-m", "apprentice.cli", "reproduce", "--runs", "4", "--episodes"]
    command += ["30", "--quiet", "--workers", "1", "--setups", "rl", "--out", str(out)]
    first = subprocess.Popen(command, stderr=subprocess.PIPE, text=True)
    deadline = time.monotonic() + 60
    while not (out / "config.yaml").exists() and first.poll() is None:
        assert time.monotonic() < deadline
        time.sleep(0.05)
    second = subprocess.run(command, stderr=subprocess.PIPE, text=True, timeout=120)
    first_error = first.communicate(timeout=120)[1]
    assert first.returncode == 0, first_error
    assert second.returncode == 2
    assert f"is in use by `apprentice reproduce` (pid {first.pid})" in second.stderr


def test_a_refused_start_leaves_no_new_folder(tmp_path, capsys):
    # The microphone channel is refused after the folder was claimed (no sounddevice or no
    # PortAudio here, or no such device): the new folders, parents included, are removed.
    out = tmp_path / "new" / "T"
    arguments = ["teach", "--out", str(out), "--channels", "scripted", "--microphone", "nosuch"]
    assert main([*arguments, "--episodes", "1", "--pace", "0"]) == 2
    assert "microphone" in one_line_error(capsys)
    assert not (tmp_path / "new").exists()


def test_a_refused_start_keeps_a_folder_that_was_there(tmp_path, capsys):
    out = tmp_path / "T"
    out.mkdir()
    arguments = ["teach", "--out", str(out), "--channels", "scripted", "--microphone", "nosuch"]
    assert main([*arguments, "--episodes", "1", "--pace", "0"]) == 2
    assert out.is_dir()
