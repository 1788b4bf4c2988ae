"""What hostile users tried on the commands, in two rounds: folders of another command,
crafted files and values, damaged or foreign files in a run folder, sizes that cannot fit,
FIFOs and folders where files belong, huge inputs, edited caches and answers, Ctrl-C at any
moment. Each is a one-line error and exit 2 that touches nothing (130 for Ctrl-C), or a result
computed again, never a traceback or a hang.
"""

import csv
import json
import os
import pathlib
import signal
import subprocess
import sys
import time
import types

import numpy as np
import pytest

from apprentice import interrupts, size_plan
from apprentice.cli import main
from apprentice.systems.atomic_file import is_temporary_name, write_atomically

SMALL = ["--runs", "2", "--episodes", "3", "--quiet", "--set", "runs_per_task=1", "--workers", "1"]


def files(folder):
    """Every file under ``folder`` and its bytes."""
    return {
        path.relative_to(folder): path.read_bytes()
        for path in sorted(folder.rglob("*"))
        if path.is_file()
    }


def one_line_error(capsys, *named):
    error = capsys.readouterr().err.strip().splitlines()
    assert len(error) == 1, error
    for text in named:
        assert text in error[0], error
    return error[0]


# Defect 1: a results folder belongs to one command.


def test_a_sweep_folder_is_refused_by_reproduce_untouched(tmp_path, capsys):
    out = tmp_path / "S"
    assert main(["sweep", *SMALL, "--grid", "L=0,1", "--out", str(out)]) == 0
    before = files(out)
    capsys.readouterr()
    # The same base config as the sweep's (its swept set-up alone), so only the owner differs.
    assert main(["reproduce", *SMALL, "--setups", "irl_pro1_1m", "--out", str(out)]) == 2
    one_line_error(capsys, f"--out {out}", "`apprentice sweep`", "another --out")
    assert files(out) == before


def test_a_reproduce_folder_is_refused_by_simulate_untouched(tmp_path, capsys):
    out = tmp_path / "R"
    assert (
        main(
            [
                "reproduce",
                "--runs",
                "1",
                "--episodes",
                "1",
                "--set",
                "runs_per_task=1",
                "--quiet",
                "--workers",
                "1",
                "--out",
                str(out),
            ]
        )
        == 0
    )
    before = files(out)
    capsys.readouterr()
    assert main(["simulate", "--robot", "symbolic", "--policy", "optimal", "--out", str(out)]) == 2
    one_line_error(capsys, f"--out {out}", "`apprentice reproduce`")
    assert files(out) == before


def test_a_folder_with_a_config_but_no_owner_is_refused(tmp_path, capsys):
    out = tmp_path / "R"
    assert main(["reproduce", *SMALL, "--out", str(out)]) == 0
    (out / "command.txt").unlink()
    before = files(out)
    capsys.readouterr()
    assert main(["reproduce", *SMALL, "--out", str(out)]) == 2
    one_line_error(capsys, "command.txt")
    assert files(out) == before


# Defect 4: one line and exit 2, not a traceback.


@pytest.fixture
def crafted(tmp_path):
    (tmp_path / "malformed.yaml").write_text("runs: [1\n")
    (tmp_path / "latin1.yaml").write_bytes("runs: 2 # réglé\n".encode("latin-1"))
    (tmp_path / "afile").write_text("a file, not a folder\n")
    return tmp_path


@pytest.mark.parametrize(
    "arguments, named",
    [
        (["--scenario", "{dir}/malformed.yaml"], "not valid YAML at line 2"),
        (["--scenario", "{dir}/latin1.yaml"], "not UTF-8"),
        (["--set", "learner=5"], "learner must be a mapping"),
        (["--set", "setups=[5]"], "setups[0] must be a mapping"),
        (["--out", "/proc/apprentice-x"], "--out /proc/apprentice-x cannot be created"),
        (["--out", "{dir}/afile/sub"], "afile is a file"),
        (["--set", "baxter.table_top_z=.nan"], "baxter.table_top_z = nan"),
        (["--set", "baxter.planning_timeout=.inf"], "baxter.planning_timeout = inf"),
        (["--set", "robot=baxter", "--set", "runs_per_task=2"], "runs_per_task = 2"),
    ],
)
def test_bad_input_is_one_line_and_exit_2_before_any_work(crafted, capsys, arguments, named):
    arguments = [argument.replace("{dir}", str(crafted)) for argument in arguments]
    out = crafted / "out"
    assert main(["reproduce", *SMALL, "--out", str(out), *arguments]) == 2
    one_line_error(capsys, named)
    assert not out.exists()


@pytest.mark.baxter
def test_an_unreachable_table_top_is_one_line(capsys):
    assert (
        main(["simulate", "--robot", "baxter", "--no-viewer", "--set", "baxter.table_top_z=5"]) == 2
    )
    one_line_error(capsys, "baxter.home", "no IK solution")


def _npz(arrays):
    import io

    buffer = io.BytesIO()
    np.savez(buffer, allow_pickle=True, **arrays)
    return buffer.getvalue()


GOOD_NPZ = _npz({"rl": np.random.default_rng(0).random((2, 46, 8))})


@pytest.mark.parametrize(
    "content, named",
    [
        (bytes(np.random.default_rng(1).integers(0, 256, 3000, dtype=np.uint8)), "not an .npz"),
        (b"runs,q\n1,2\n", "not an .npz"),
        (b"", "not an .npz"),
        (GOOD_NPZ[: len(GOOD_NPZ) // 2], "truncated"),
        (_npz({"rl": np.array([{"q": 1}] * 2, dtype=object)}), "Object arrays"),
        (_npz({"rl": np.array(["a"] * 2 * 46 * 8).reshape(2, 46, 8)}), "<U1 array"),
        (_npz({"rl": np.full((2, 46, 8), np.nan)}), "NaN"),
        (_npz({"rl": np.zeros((2, 46, 8))}), "all zeros"),
    ],
    ids=[
        "random-bytes",
        "text",
        "empty",
        "truncated",
        "object-array",
        "strings",
        "nan",
        "all-zero",
    ],
)
def test_a_corrupt_or_meaningless_qtable_is_refused(tmp_path, capsys, content, named):
    tables = tmp_path / "qtables.npz"
    tables.write_bytes(content)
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
                "--max-actions",
                "20",
            ]
        )
        == 2
    )
    one_line_error(capsys, str(tables), named)


def test_ray_address_where_nothing_listens_is_one_line_not_a_hang(tmp_path):
    pytest.importorskip("ray")
    out = tmp_path / "s"
    command = [
        sys.executable,
        "-m",
        "apprentice.cli",
        "sweep",
        *SMALL,
        "--grid",
        "L=0,1",
        "--backend",
        "ray",
        "--address",
        "127.0.0.1:1",
        "--out",
        str(out),
    ]
    # The timeout only stops a hang (ray.init retried for minutes before); it is no speed test.
    finished = subprocess.run(command, capture_output=True, text=True, timeout=180)
    assert finished.returncode == 2
    error = finished.stderr.strip().splitlines()
    assert len(error) == 1 and "--address 127.0.0.1:1" in error[0]
    assert not out.exists()


# Defect 5: a zero-length or otherwise damaged part file is computed again.


def test_a_zero_length_or_damaged_part_file_is_computed_again(tmp_path):
    out = tmp_path / "run"
    assert main(["reproduce", *SMALL, "--out", str(out)]) == 0
    results = {name: (out / name).read_bytes() for name in ("episodes.csv", "qtables.npz")}
    parts = sorted((out / "parts").rglob("*.npz"))
    parts[0].write_bytes(b"")
    parts[1].write_bytes(b"PK\x03\x04" + bytes(40))
    parts[2].write_bytes(_npz({"runs": np.array([0])}))  # an .npz holding a wrong task
    assert main(["reproduce", *SMALL, "--out", str(out)]) == 0
    assert all(path.stat().st_size > 100 for path in parts[:3])
    assert {name: (out / name).read_bytes() for name in results} == results


# Defect 6: the stale-temporary cleanup deletes only this project's temporary names.


def test_the_stale_temporary_cleanup_deletes_only_our_own(tmp_path):
    out = tmp_path / "run"
    assert main(["reproduce", *SMALL, "--out", str(out)]) == 0
    ours = out / "parts" / "rl" / ".runs_0000-0000.npz.apprentice-k3x_9q2z.tmp"
    theirs = [
        out / ".notes.tmp",
        out / "parts" / "rl" / ".runs_0000-0000.npz.abc123.tmp",
        out / "parts" / ".my draft.tmp",
    ]
    for path in [ours, *theirs]:
        path.write_bytes(b"half")
    assert main(["reproduce", *SMALL, "--out", str(out)]) == 0
    assert not ours.exists()
    assert all(path.read_bytes() == b"half" for path in theirs)


def test_write_atomically_makes_only_names_the_cleanup_knows(tmp_path, monkeypatch):
    import os

    seen = []
    real_replace = os.replace
    monkeypatch.setattr(os, "replace", lambda src, dst: (seen.append(src), real_replace(src, dst)))
    write_atomically(tmp_path / "episodes.csv", "a,b\n")
    assert len(seen) == 1 and is_temporary_name(os.path.basename(seen[0]))
    assert not is_temporary_name(".episodes.csv.tmp") and not is_temporary_name("x.tmp")


# Defect 7: --setups edge cases.


@pytest.mark.parametrize(
    "setups, named",
    [
        ("rl,rl", "--setups 'rl,rl' names rl more than once"),
        ("rl, irl_pro1_1m ,rl", "names rl more than once"),
        (",", "--setups ',' names no set-up"),
        ("", "names no set-up"),
        ("rl,", "--setups 'rl,' has an empty entry"),
        (",rl", "--setups ',rl' has an empty entry"),
        ("rl,,irl_pro1_1m", "has an empty entry"),
        ("rl, ", "has an empty entry"),
    ],
)
def test_setups_naming_none_or_one_twice_are_refused(tmp_path, capsys, setups, named):
    out = tmp_path / "out"
    assert main(["reproduce", *SMALL, "--setups", setups, "--out", str(out)]) == 2
    one_line_error(capsys, named)
    assert not out.exists()


# Defect 8: plan for size.


@pytest.mark.parametrize(
    "command",
    [
        ["reproduce", "--runs", "1000000000"],
        ["reproduce", "--episodes", "1000000000"],
        ["sweep", "--grid", "L=0,1", "--episodes", "1000000000"],
        ["simulate", "--robot", "symbolic", "--episodes", "1000000000"],
    ],
)
def test_an_experiment_too_big_for_memory_is_refused_before_claiming(tmp_path, capsys, command):
    out = tmp_path / "out"
    assert (
        main(
            [*command, "--quiet" if command[0] != "simulate" else "--no-viewer", "--out", str(out)]
        )
        == 2
    )
    error = one_line_error(capsys, "would need about", "GiB of memory", "the limit is")
    assert "1000000000" in error
    assert not out.exists()


def test_the_size_estimate_grows_with_runs_and_episodes_and_names_the_limit():
    default = [size_plan.Block(100, 100, 50)] * 3
    assert size_plan.check_fits(default, 2, "default", available=4 * 2**30).total < 2 * 2**30
    bigger = size_plan.estimate([size_plan.Block(100, 1000, 50)] * 3, 2)
    assert bigger.total > size_plan.estimate(default, 2).total
    with pytest.raises(size_plan.UsageError, match=r"the limit is 0.8 GiB \(80% of the 1.0 GiB"):
        size_plan.check_fits([size_plan.Block(10**6, 100, 50)] * 3, 2, "big", available=2**30)


# Defect 9: one column per name, weights never into the package by default, atomic pages.


def test_a_swept_runs_field_is_one_column_of_summary_csv(tmp_path):
    out = tmp_path / "s"
    assert main(["sweep", *SMALL, "--grid", "runs=1,2", "--out", str(out)]) == 0
    with open(out / "summary.csv") as handle:
        header = next(csv.reader(handle))
        rows = list(csv.DictReader(open(out / "summary.csv")))
    assert len(header) == len(set(header))
    assert [row["grid.runs"] for row in rows] == ["1", "2"]
    assert [row["runs"] for row in rows] == ["1", "2"]


def test_train_affordances_writes_to_the_user_cache_not_the_package(tmp_path, monkeypatch):
    from apprentice.systems.affordance import common, training
    from apprentice.systems.affordance.dmlp import train_dmlp
    from apprentice.systems.affordance.models import shipped_weights_folder
    from apprentice.systems.affordance.onehot import train_onehot

    monkeypatch.setitem(
        training.TRAINERS, "dmlp", lambda *a, **k: train_dmlp(*a, **k, restarts=1, max_epochs=2)
    )
    monkeypatch.setitem(
        training.TRAINERS, "onehot", lambda *a, **k: train_onehot(*a, **k, max_epochs=2)
    )
    saved, real_save = [], common.AffordanceModel.save
    shipped = {path: path.read_bytes() for path in shipped_weights_folder().iterdir()}

    def save(self, path):  # records where; the real save writes there (a temporary folder)
        assert pathlib.Path(path).resolve().parent != shipped_weights_folder().resolve()
        saved.append(path)
        real_save(self, path)

    monkeypatch.setattr(common.AffordanceModel, "save", save)
    monkeypatch.setenv("XDG_CACHE_HOME", str(tmp_path / "cache"))
    assert main(["train-affordances", "--folds", "2", "--quiet"]) == 0
    folder = tmp_path / "cache" / "apprentice" / "affordance"
    assert sorted(path.name for path in saved) == ["dmlp.pt", "onehot.pt"]
    assert {path.parent for path in saved} == {folder} and (folder / "report.json").is_file()
    saved.clear()
    assert main(["train-affordances", "--folds", "2", "--quiet", "--out", str(tmp_path / "w")]) == 0
    assert {path.parent for path in saved} == {tmp_path / "w"}
    assert {path: path.read_bytes() for path in shipped_weights_folder().iterdir()} == shipped


def test_the_html_recording_is_written_whole_or_not_at_all(tmp_path):
    from apprentice.diagrams.baxter_recording import Recording

    def page_that_fails():
        raise RuntimeError("the page could not be made")

    visualizer = types.SimpleNamespace(StopRecording=lambda: None, PublishRecording=lambda: None)
    meshcat = types.SimpleNamespace(StaticHtml=page_that_fails)
    recording = Recording(visualizer, meshcat, wiper=None)
    page = tmp_path / "episode.html"
    page.write_text("the previous recording")
    with pytest.raises(RuntimeError):
        recording.save(page)
    assert page.read_text() == "the previous recording"
    meshcat.StaticHtml = lambda: "<!DOCTYPE html>new"
    recording.save(page)
    assert page.read_text() == "<!DOCTYPE html>new"


# Second round. Ctrl-C at any moment: the one line and exit 130.

START_THEN_MAIN = (
    "import sys; print('started', flush=True); from apprentice.cli import main; "
    "sys.exit(main(sys.argv[1:]))"
)
"""A process that says when the interpreter is up, then runs the CLI (the moments of a Ctrl-C
below count from there: before it, SIGINT meets Python's own start-up)."""


CTRL_C_COMMANDS = {
    "reproduce": ["--runs", "20", "--episodes", "50", "--workers", "2", "--quiet", "--out"],
    "sweep": ["--runs", "4", "--episodes", "30", "--grid", "L=0,1", "--quiet", "--out"],
    "simulate": ["--robot", "symbolic", "--policy", "learn", "--episodes", "200", "--out"],
}


@pytest.mark.parametrize(
    "name, delay",
    [("reproduce", 0.3), ("reproduce", 0.7), ("reproduce", 1.2), ("sweep", 0.7)]
    + [("simulate", 1.2)],
)
def test_ctrl_c_in_the_first_second_is_one_line_and_130(tmp_path, name, delay):
    command = [sys.executable, "-c", START_THEN_MAIN, name, *CTRL_C_COMMANDS[name]]
    command.append(str(tmp_path / "X"))
    process = subprocess.Popen(command, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    assert process.stdout.readline().strip() == "started"
    time.sleep(delay)
    process.send_signal(signal.SIGINT)
    _, error = process.communicate(timeout=120)
    assert process.returncode == 130, error
    assert error.strip().splitlines() == [error.strip()], error
    assert error.startswith(f"apprentice {name}: interrupted"), error


def test_ctrl_c_inside_a_deferred_import_is_raised_when_it_ends(tmp_path, monkeypatch):
    # Like pydrake: an extension whose initialisation turns a KeyboardInterrupt into an
    # ImportError. Its import finishes whole; the Ctrl-C is raised after.
    package = tmp_path / "fake_extension"
    package.mkdir()
    (package / "__init__.py").write_text(
        "import os, signal\n"
        "try:\n"
        "    os.kill(os.getpid(), signal.SIGINT)\n"
        "    for _ in range(1000):\n"
        "        pass\n"
        "except KeyboardInterrupt:\n"
        "    raise ImportError('initialization failed')\n"
        "READY = True\n"
    )
    monkeypatch.syspath_prepend(str(tmp_path))
    monkeypatch.setattr(interrupts, "DEFERRED_IMPORTS", ("fake_extension",))
    with interrupts.catching_interrupts():
        with pytest.raises(KeyboardInterrupt):
            import fake_extension  # noqa: F401
        assert interrupts.interrupted()
    sys.modules.pop("fake_extension", None)


def test_an_error_a_ctrl_c_caused_is_reported_as_the_interrupt(monkeypatch, capsys):
    def run(args):
        try:
            raise KeyboardInterrupt
        except KeyboardInterrupt:
            raise ImportError("initialization failed")  # noqa: B904

    monkeypatch.setattr("apprentice.commands.recognize.run", run)
    assert main(["recognize", "a.wav"]) == 130
    assert capsys.readouterr().err.strip() == "apprentice recognize: interrupted"


# Second round: a part path, or an output, that is not a regular file.


@pytest.mark.parametrize("kind", ["folder", "fifo"])
def test_a_part_path_that_is_not_a_file_is_one_line_before_any_work(tmp_path, capsys, kind):
    out = tmp_path / "run"
    assert main(["reproduce", *SMALL, "--out", str(out)]) == 0
    part = out / "parts" / "rl" / "runs_0001-0001.npz"
    part.unlink()
    part.mkdir() if kind == "folder" else os.mkfifo(part)
    (out / "episodes.csv").unlink()
    capsys.readouterr()
    assert main(["reproduce", *SMALL, "--out", str(out)]) == 2
    one_line_error(capsys, str(part), "move it away")
    assert not (out / "episodes.csv").exists()  # refused before any work
    part.rmdir() if kind == "folder" else part.unlink()
    assert main(["reproduce", *SMALL, "--out", str(out)]) == 0
    assert part.is_file()


def test_a_sweep_points_part_that_is_a_folder_is_one_line(tmp_path, capsys):
    out = tmp_path / "S"
    assert main(["sweep", *SMALL, "--grid", "L=0,1", "--out", str(out)]) == 0
    part = sorted((out / "points").rglob("*.npz"))[0]
    part.unlink()
    part.mkdir()
    capsys.readouterr()
    assert main(["sweep", *SMALL, "--grid", "L=0,1", "--out", str(out)]) == 2
    one_line_error(capsys, str(part))


def test_an_output_that_is_a_folder_is_one_line(tmp_path, capsys):
    out = tmp_path / "run"
    assert main(["reproduce", *SMALL, "--out", str(out)]) == 0
    (out / "summary.json").unlink()
    (out / "summary.json").mkdir()
    capsys.readouterr()
    assert main(["reproduce", *SMALL, "--out", str(out)]) == 2
    one_line_error(capsys, "summary.json is a folder")


# Second round: the cleanup deletes only temporaries of the folder's own outputs, older than
# the run that finds them.


def test_the_cleanup_keeps_a_temporary_being_written_and_one_of_a_foreign_name(tmp_path):
    out = tmp_path / "run"
    assert main(["reproduce", *SMALL, "--out", str(out)]) == 0
    old = out / ".episodes.csv.apprentice-aaaaaaaa.tmp"
    foreign = out / ".notes.txt.apprentice-bbbbbbbb.tmp"  # a name reproduce never writes
    being_written = out / "parts" / "rl" / ".runs_0000-0000.npz.apprentice-cccccccc.tmp"
    for path in (old, foreign, being_written):
        path.write_bytes(b"half")
    os.utime(old, (time.time() - 60, time.time() - 60))
    os.utime(foreign, (time.time() - 60, time.time() - 60))
    os.utime(being_written, (time.time() + 30, time.time() + 30))  # written after the start
    assert main(["reproduce", *SMALL, "--out", str(out)]) == 0
    assert not old.exists()
    assert foreign.read_bytes() == b"half" and being_written.read_bytes() == b"half"


# Second round: recognize reads only regular files, and names what it did not read.


def test_recognize_names_a_fifo_a_folder_and_a_missing_file_and_goes_on(tmp_path):
    import soundfile

    soundfile.write(tmp_path / "a.wav", np.zeros(16_000), 16_000)
    os.mkfifo(tmp_path / "f.wav")
    (tmp_path / "d.wav").mkdir()
    names = ["f.wav", "d.wav", "missing.wav", "a.wav"]
    finished = subprocess.run(
        [sys.executable, "-m", "apprentice.cli", "recognize", *names],
        cwd=tmp_path,
        capture_output=True,
        text=True,
        timeout=120,  # a FIFO opened for reading would block here forever
    )
    assert finished.returncode == 2, finished.stderr
    records = [json.loads(line) for line in finished.stdout.splitlines()]
    assert [record["file"] for record in records] == names
    failures = [record["failure"] for record in records]
    assert "FIFO" in failures[0] and "folder" in failures[1] and failures[2] == "no such file"
    assert failures[3] != "no such file" and "truncated" not in failures[3]  # a.wav was read
    assert finished.stderr.splitlines() == [
        "apprentice recognize: error: f.wav: not a regular file (a FIFO, socket or device); "
        "not read",
        "apprentice recognize: error: d.wav: a folder, not a file",
        "apprentice recognize: error: missing.wav: no such file",
    ]


def test_recognize_of_one_missing_file_says_so_and_exits_2(tmp_path, capsys):
    assert main(["recognize", str(tmp_path / "missing.wav")]) == 2
    assert "missing.wav: no such file" in one_line_error(capsys)


@pytest.mark.parametrize(
    "command, named",
    [
        (["sweep", *SMALL, "--grid", "L=0,1", "--curves", "0,"], "--curves '0,' has an empty"),
        (["sweep", *SMALL, "--grid", "L=0,1", "--curves", ",1"], "--curves ',1' has an empty"),
        (["asr-eval", "--microphones", "pro1,"], "--microphones 'pro1,' has an empty entry"),
        (["asr-eval", "--microphones", ""], "--microphones '' names no microphone"),
    ],
)
def test_other_comma_lists_refuse_an_empty_entry(tmp_path, capsys, command, named):
    out = tmp_path / "out"
    assert main([*command, "--out", str(out)]) == 2
    one_line_error(capsys, named)
    assert not out.exists()


# Second round: an edited affordance answers table is not used, and results name the answers.


def test_an_edited_answers_table_is_recomputed_said_and_recorded(tmp_path, capsys):
    from apprentice.systems.affordance.models import answers_path, shipped_weights_folder

    weights = tmp_path / "dmlp.pt"
    weights.write_bytes((shipped_weights_folder() / "dmlp.pt").read_bytes())
    shipped = json.loads(answers_path(shipped_weights_folder() / "dmlp.pt").read_text())
    edited = dict(shipped, table=[[0 if v == -1 else v for v in row] for row in shipped["table"]])
    answers_path(weights).write_text(json.dumps(edited))
    arguments = ["reproduce", *SMALL, "--setups", "rl"]
    assert main([*arguments, "--out", str(tmp_path / "shipped")]) == 0
    capsys.readouterr()
    own = ["--set", f"affordance.weights={weights}", "--out", str(tmp_path / "edited")]
    assert main([*arguments, *own]) == 0
    assert "do not match their own hash" in capsys.readouterr().err
    episodes = [(tmp_path / name / "episodes.csv").read_text() for name in ("shipped", "edited")]
    assert episodes[0] == episodes[1]  # the table recomputed from the weights, not the edit
    recorded = [
        json.loads((tmp_path / name / "summary.json").read_text())["affordance"]
        for name in ("shipped", "edited")
    ]
    assert recorded[0]["answers_sha256"] == recorded[1]["answers_sha256"] == shipped["table_sha256"]
    assert json.loads(answers_path(weights).read_text())["table"] == shipped["table"]


# Second round: a user speech cache that replaces shipped entries is said and recorded.


def _user_cache_replacing_one_entry(xdg, failure=None):
    """A user cache whose one recognition (of the pro1 1 m pool) differs from the shipped."""
    from apprentice.diagrams.config import load_config
    from apprentice.diagrams.speech_settings import speech_settings
    from apprentice.systems.speech.microphone_model import microphone_key
    from apprentice.systems.speech.speech_cache import SpeechCache, render_key, user_cache_path

    settings = speech_settings(load_config().hearing)
    shipped = SpeechCache.load()
    voice = settings.voices[0]
    key = render_key(
        settings.instructions.sentences[0],
        voice,
        shipped.identities[voice],
        microphone_key("pro1", "1m"),
        0,
    )
    audio = shipped.renders[key]
    recognition = f"{settings.decoder.settings_key}/{audio}"
    entry = {"h": ["go home"], "f": 0 if failure is None else failure}
    user = SpeechCache(
        renders={key: audio},
        recognitions={recognition: entry},
        identities={voice: shipped.identities[voice]},
        path=user_cache_path(),
    )
    user._write()


@pytest.fixture
def xdg(tmp_path, monkeypatch):
    from apprentice.diagrams import speech_settings
    from apprentice.systems.speech import speech_cache

    monkeypatch.setenv("XDG_CACHE_HOME", str(tmp_path / "xdg"))
    speech_settings._cache.cache_clear()
    speech_settings._REPLAY_TABLES.clear()
    speech_cache._SAID_REPLACING.clear()
    yield tmp_path / "xdg"
    speech_settings._cache.cache_clear()
    speech_settings._REPLAY_TABLES.clear()


def test_a_user_speech_cache_replacing_shipped_entries_is_said_and_recorded(xdg, capsys):
    arguments = ["reproduce", *SMALL, "--setups", "irl_pro1_1m"]
    assert main([*arguments, "--out", str(xdg.parent / "shipped")]) == 0
    capsys.readouterr()
    from apprentice.diagrams import speech_settings

    speech_settings._cache.cache_clear()
    speech_settings._REPLAY_TABLES.clear()
    _user_cache_replacing_one_entry(xdg)
    assert main([*arguments, "--out", str(xdg.parent / "user")]) == 0
    said = [line for line in capsys.readouterr().err.splitlines() if "speech cache" in line]
    assert len(said) == 1 and "1 entries of" in said[0] and "replace shipped ones" in said[0]
    records = [
        json.loads((xdg.parent / name / "summary.json").read_text())["speech_cache"]["irl_pro1_1m"]
        for name in ("shipped", "user")
    ]
    assert records[0]["user_entries"] == 0 and records[1]["user_entries"] == 1
    assert records[0]["replayed_sha256"] != records[1]["replayed_sha256"]


@pytest.mark.parametrize("failure", [999, -1])
def test_a_speech_cache_with_an_unknown_failure_code_is_refused(xdg, capsys, failure):
    _user_cache_replacing_one_entry(xdg, failure)
    out = xdg.parent / "R"
    assert main(["reproduce", *SMALL, "--setups", "irl_pro1_1m", "--out", str(out)]) == 2
    one_line_error(capsys, "speech_cache.json.gz", str(failure), "failure")
    assert not out.exists()


# Second round: input files are refused by their size before they are read.


def _sparse(path, size):
    with open(path, "wb") as handle:
        handle.truncate(size)  # a hole: no disk used, and read whole it would be `size` bytes
    return path


@pytest.mark.parametrize(
    "arguments, named",
    [
        (["--scenario", "{big}"], "scenario file"),
        (["--set", "affordance.weights={big}"], "affordance weights file"),
    ],
)
def test_a_huge_input_file_is_refused_by_its_size_before_it_is_read(
    tmp_path, capsys, arguments, named
):
    big = _sparse(tmp_path / "big", 1 << 30)
    arguments = [argument.replace("{big}", str(big)) for argument in arguments]
    out = tmp_path / "out"
    assert main(["reproduce", *SMALL, "--out", str(out), *arguments]) == 2
    one_line_error(capsys, named, str(big), "1024.0 MB")
    assert not out.exists()


def test_huge_qtables_are_refused_by_their_size_unpacked(tmp_path, capsys):
    tables = tmp_path / "qtables.npz"
    np.savez_compressed(tables, rl=np.zeros((400, 46, 8, 800)))  # 0.9 MB, 900 MB unpacked
    assert main(["simulate", "--policy", "qtable", "--qtable", str(tables)]) == 2
    one_line_error(capsys, str(tables), "more than the 256 MB")


def test_a_scenario_that_is_a_fifo_is_refused_not_waited_on(tmp_path, capsys):
    os.mkfifo(tmp_path / "scenario.yaml")
    assert main(["reproduce", *SMALL, "--scenario", str(tmp_path / "scenario.yaml")]) == 2
    one_line_error(capsys, "scenario")


# Second round: a --set typo names the known fields, as --grid does.


@pytest.mark.parametrize(
    "override, named",
    [
        ("learner.alpah=0.3", "learner has no field 'alpah' (known: alpha, gamma, epsilon"),
        ("lerner.alpha=0.3", "the config has no field 'lerner' (known: runs, episodes"),
        ("setups=[{name: x, placment: 1m}]", "setups[0] has no field 'placment' (known: name"),
        ("teacher.human.pacee=3", "teacher.human has no field 'pacee' (known: pace"),
    ],
)
def test_a_set_typo_names_the_known_fields(tmp_path, capsys, override, named):
    assert main(["reproduce", *SMALL, "--set", override, "--out", str(tmp_path / "o")]) == 2
    one_line_error(capsys, named)


def test_a_scenario_typo_names_the_known_fields(tmp_path, capsys):
    (tmp_path / "s.yaml").write_text("learner:\n  epsilom: 0.1\n")
    assert main(["reproduce", *SMALL, "--scenario", str(tmp_path / "s.yaml")]) == 2
    one_line_error(capsys, "learner has no field 'epsilom'")


# Second round: build-speech-cache names only a file it wrote, and leaves no blank lines.


def test_build_speech_cache_with_nothing_to_decode_names_no_file_it_did_not_write(xdg, capsys):
    from apprentice.systems.speech.speech_cache import SHIPPED_CACHE, user_cache_path

    assert main(["build-speech-cache", "--corpus", "reproduce"]) == 0
    printed = capsys.readouterr()
    assert printed.out.strip().splitlines() == [
        f"decoded 0 utterances: every one needed is already in {SHIPPED_CACHE}; nothing written"
    ]
    assert not user_cache_path().exists()
    assert "\n" not in printed.err  # a bar, if one was shown, is cleared: no line left behind


def test_a_speech_cache_that_unpacks_too_large_is_refused_before_it_is_parsed(
    xdg, capsys, monkeypatch
):
    import gzip

    from apprentice.systems.speech import speech_cache

    monkeypatch.setattr(speech_cache, "CACHE_LIMIT", 2 * 1024 * 1024)  # the shipped: 1.5 MB
    path = speech_cache.user_cache_path()
    path.parent.mkdir(parents=True)
    path.write_bytes(gzip.compress(b" " * (3 * 1024 * 1024)))  # 3 kB on disk, 3 MB unpacked
    out = xdg.parent / "R"
    assert main(["reproduce", *SMALL, "--setups", "irl_pro1_1m", "--out", str(out)]) == 2
    one_line_error(capsys, str(path), "unpacks to more than 2 MB")
    assert not out.exists()
