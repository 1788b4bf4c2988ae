"""A results folder has one writer at a time, and a command refused at its start leaves no
new folder behind (``apprentice.folder_lock``)."""

import fcntl
import os
import shutil
import subprocess
import sys
import time

import pytest

from apprentice import folder_lock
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


# The owner is what the folder holds, not one editable line.


def files(folder):
    return {p.relative_to(folder): p.read_bytes() for p in sorted(folder.rglob("*")) if p.is_file()}


@pytest.fixture(scope="module")
def finished(tmp_path_factory):
    """A finished sweep, reproduce and simulate folder (built once)."""
    root = tmp_path_factory.mktemp("finished")
    assert main(["sweep", *SMALL, "--grid", "L=0,1", "--out", str(root / "S")]) == 0
    assert main(["reproduce", *SMALL, "--setups", "irl_pro1_1m", "--out", str(root / "R")]) == 0
    simulate = ["simulate", "--robot", "symbolic", "--policy", "optimal", "--episodes", "1"]
    assert main([*simulate, "--out", str(root / "M")]) == 0
    return root


def spoof(finished, tmp_path, name, owner):
    copy = tmp_path / f"{name}-as-{owner}"
    shutil.copytree(finished / name, copy)
    (copy / "command.txt").write_text(f"{owner}\n")
    return copy


@pytest.mark.parametrize(
    "name, command, named",
    [
        ("S", ["reproduce", *SMALL, "--setups", "irl_pro1_1m"], "grid.yaml"),
        ("R", ["sweep", *SMALL, "--grid", "L=0,1"], "`apprentice reproduce`"),
        ("M", ["reproduce", *SMALL, "--setups", "rl"], "`apprentice simulate`"),
        ("R", ["simulate", "--robot", "symbolic", "--policy", "optimal"], "`apprentice reproduce`"),
    ],
)
def test_a_spoofed_command_txt_does_not_make_a_folder_anothers(
    finished, tmp_path, capsys, name, command, named
):
    copy = spoof(finished, tmp_path, name, command[0])
    before = files(copy)
    capsys.readouterr()
    assert main([*command, "--out", str(copy)]) == 2
    assert named in one_line_error(capsys)
    assert files(copy) == before


def test_a_partial_reproduce_folder_spoofed_as_a_sweep_is_refused(finished, tmp_path, capsys):
    # Only what a killed reproduce leaves (config, parts), command.txt edited: the config's
    # own first line still names reproduce.
    copy = spoof(finished, tmp_path, "R", "sweep")
    for name in ("episodes.csv", "summary.json", "qtables.npz", "fig11.png"):
        (copy / name).unlink()
    before = files(copy)
    assert main(["sweep", *SMALL, "--grid", "L=0,1", "--out", str(copy)]) == 2
    assert "`apprentice reproduce`" in one_line_error(capsys)
    assert files(copy) == before


def test_a_teaching_folder_spoofed_as_reproduce_is_refused(tmp_path, capsys):
    out = tmp_path / "T"
    out.mkdir()
    (out / "command.txt").write_text("reproduce\n")
    (out / "advice.csv").write_text("advice,arrived_at\n")
    before = files(out)
    assert main(["reproduce", *SMALL, "--setups", "rl", "--out", str(out)]) == 2
    assert "advice.csv" in one_line_error(capsys)
    assert files(out) == before


def test_config_yaml_records_its_command_and_still_loads_as_a_scenario(finished, capsys):
    text = (finished / "R" / "config.yaml").read_text()
    assert text.startswith("# the resolved config of `apprentice reproduce`")
    assert main(["reproduce", *SMALL, "--scenario", str(finished / "R" / "config.yaml"),
                 "--out", str(finished / "R")]) == 0  # fmt: skip


# asr-eval owns its folder like every other command.


@pytest.mark.parametrize("name", ["R", "S", "M"])
def test_asr_eval_refuses_another_commands_folder_untouched(finished, capsys, name):
    before = files(finished / name)
    capsys.readouterr()
    assert main(["asr-eval", "--out", str(finished / name), "--microphones", "pro1"]) == 2
    assert "will not write there" in one_line_error(capsys)
    assert files(finished / name) == before


def test_asr_eval_does_not_overwrite_a_users_file(tmp_path, capsys):
    out = tmp_path / "UA"
    out.mkdir()
    (out / "table2.csv").write_text("mine\n")
    assert main(["asr-eval", "--out", str(out), "--microphones", "pro1", "--quiet"]) == 2
    assert "not empty" in one_line_error(capsys)
    assert (out / "table2.csv").read_text() == "mine\n"
    assert sorted(p.name for p in out.iterdir()) == ["table2.csv"]


def test_an_asr_eval_folder_is_its_own_and_refused_by_reproduce(tmp_path, capsys):
    out = tmp_path / "A"
    for _ in range(2):  # a rerun with the same config writes its tables again
        assert main(["asr-eval", "--out", str(out), "--microphones", "pro1", "--quiet"]) == 0
    assert (out / "command.txt").read_text() == "asr-eval\n"
    capsys.readouterr()
    assert main(["reproduce", *SMALL, "--setups", "rl", "--out", str(out)]) == 2
    assert "`apprentice asr-eval`" in one_line_error(capsys)
    assert main(["asr-eval", "--out", str(out), "--set", "hearing.language_model=grammar"]) == 2
    assert "different config" in one_line_error(capsys)


# The closing line counts only the work done now.


def test_a_finished_folder_reports_no_work_and_a_partial_one_the_runs_it_computed(tmp_path, capsys):
    out = tmp_path / "R"
    arguments = ["reproduce", *SMALL, "--runs", "3", "--setups", "rl", "--out", str(out)]
    assert main(arguments) == 0
    assert "3 of 3 runs computed now on 1 worker(s) in" in capsys.readouterr().out
    assert main(arguments) == 0
    printed = capsys.readouterr().out
    assert "every run was already done" in printed and " s;" not in printed
    next((out / "parts" / "rl").glob("*.npz")).unlink()
    assert main(arguments) == 0
    assert "1 of 3 runs computed now (2 were kept from before)" in capsys.readouterr().out


def test_a_folder_another_process_holds_is_never_removed_as_unused(tmp_path):
    out = tmp_path / "new" / "R"
    mark = folder_lock.created_count()
    folder_lock.make_folder(out)
    holder = subprocess.Popen([sys.executable, "-c", HOLD, str(out)], stdout=subprocess.PIPE)
    try:
        assert holder.stdout.readline().strip() == b"locked"
        folder_lock.forget_unused_folders(mark)
        assert (out / LOCK_FILE).is_file()
    finally:
        holder.kill()
        holder.wait()


def test_make_folder_remembers_only_what_it_made(tmp_path):
    (tmp_path / "there").mkdir()
    mark = folder_lock.created_count()
    folder_lock.make_folder(tmp_path / "there" / "a" / "b")
    folder_lock.forget_unused_folders(mark)
    assert (tmp_path / "there").is_dir() and not (tmp_path / "there" / "a").exists()


def test_simulate_refuses_a_graphviz_file_in_another_commands_folder(finished, capsys):
    target = finished / "R" / "episodes.csv"
    before = target.read_bytes()
    simulate = ["simulate", "--robot", "symbolic", "--policy", "optimal", "--episodes", "1"]
    assert main([*simulate, "--graphviz", str(target)]) == 2
    assert "--graphviz" in one_line_error(capsys)
    assert target.read_bytes() == before


@pytest.mark.parametrize("name", ["R", "S", "M"])
def test_train_affordances_refuses_another_commands_folder_even_without_its_command_txt(
    finished, tmp_path, capsys, name
):
    copy = tmp_path / name
    shutil.copytree(finished / name, copy)
    (copy / "command.txt").unlink()  # left: the config's first line, the files it holds
    before = files(copy)
    capsys.readouterr()
    assert main(["train-affordances", "--out", str(copy), "--folds", "2", "--quiet"]) == 2
    assert "will not write there" in one_line_error(capsys)
    assert files(copy) == before
