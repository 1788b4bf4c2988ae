"""``--graphviz FILE``: the Diagram as Drake draws it, from reproduce and simulate."""

import os
import shutil
import subprocess

import pytest

from apprentice import cli

REPRODUCE = ["reproduce", "--runs", "1", "--episodes", "1", "--workers", "1", "--quiet"]


def test_reproduce_writes_every_setups_learning_diagram_in_the_one_file_named(tmp_path):
    path = tmp_path / "learning.dot"
    out = str(tmp_path / "out")
    status = cli.main(
        [*REPRODUCE, "--setups", "rl,irl_pro1_1m", "--out", out, "--graphviz", str(path)]
    )
    assert status == 0
    assert sorted(p.name for p in tmp_path.glob("*.dot")) == ["learning.dot"]
    text = path.read_text()
    assert text.startswith("digraph") and text.count("name=learner") == 2
    assert 'label="rl"' in text and 'label="irl_pro1_1m"' in text
    assert "name=speech_recognizer" in text and "name=microphone_pro1_1m" in text


@pytest.mark.skipif(shutil.which("dot") is None, reason="Graphviz's dot is not installed")
@pytest.mark.parametrize("setups", [None, "rl"])
def test_the_readmes_dot_command_renders_the_file_as_written(tmp_path, monkeypatch, setups):
    monkeypatch.chdir(tmp_path)
    # README: `apprentice reproduce --graphviz learning.dot && dot -Tsvg learning.dot`.
    chosen = ["--setups", setups] if setups else []
    out = str(tmp_path / "out")
    assert cli.main([*REPRODUCE, *chosen, "--out", out, "--graphviz", "learning.dot"]) == 0
    drawn = subprocess.run(
        ["dot", "-Tsvg", "learning.dot"], capture_output=True, text=True, timeout=60
    )
    assert drawn.returncode == 0, drawn.stderr
    assert drawn.stdout.count("<svg") == 1 and "learner" in drawn.stdout


def test_a_graphviz_file_inside_another_commands_folder_is_refused_before_any_write(
    tmp_path, capsys
):
    sweep = tmp_path / "S"
    assert cli.main(["sweep", *REPRODUCE[1:], "--grid", "L=0,1", "--out", str(sweep)]) == 0
    before = (sweep / "episodes.csv").read_bytes()
    capsys.readouterr()
    out = tmp_path / "R"
    target = sweep / "episodes.csv"
    assert (
        cli.main([*REPRODUCE, "--setups", "rl", "--out", str(out), "--graphviz", str(target)]) == 2
    )
    assert "--graphviz" in capsys.readouterr().err
    assert (sweep / "episodes.csv").read_bytes() == before
    assert not out.exists()
    # A new name in that folder is refused as well, and writes nothing.
    target = sweep / "new.dot"
    assert (
        cli.main([*REPRODUCE, "--setups", "rl", "--out", str(out), "--graphviz", str(target)]) == 2
    )
    assert "results folder" in capsys.readouterr().err
    assert not target.exists() and not out.exists()


@pytest.mark.parametrize("kind", ["csv", "folder", "fifo"])
def test_a_graphviz_path_that_is_not_a_dot_file_is_refused_untouched(tmp_path, capsys, kind):
    target = tmp_path / "target"
    if kind == "csv":
        target.write_text("setup,run\n")
    elif kind == "folder":
        target.mkdir()
    else:
        os.mkfifo(target)
    out = str(tmp_path / "R")
    assert cli.main([*REPRODUCE, "--setups", "rl", "--out", out, "--graphviz", str(target)]) == 2
    assert "--graphviz" in capsys.readouterr().err
    if kind == "csv":
        assert target.read_text() == "setup,run\n"


@pytest.mark.parametrize(
    "refused",
    [["--runs", "1000000000"], ["--set", "affordance.weights=/nonexistent.pt"], ["--workers", "0"]],
)
def test_a_refused_reproduce_writes_no_graphviz_file(tmp_path, capsys, refused):
    path = tmp_path / "g1.dot"
    out = str(tmp_path / "R")
    assert cli.main([*REPRODUCE, *refused, "--out", out, "--graphviz", str(path)]) == 2
    assert not list(tmp_path.iterdir())


def test_a_graphviz_file_is_rewritten_on_a_rerun(tmp_path):
    path, out = tmp_path / "g.dot", str(tmp_path / "R")
    for _ in range(2):
        assert cli.main([*REPRODUCE, "--setups", "rl", "--out", out, "--graphviz", str(path)]) == 0
    assert path.read_text().startswith("digraph")


def test_simulate_writes_the_diagram_it_runs(tmp_path):
    path = tmp_path / "simulate.dot"
    status = cli.main(
        ["simulate", "--robot", "symbolic", "--policy", "optimal", "--graphviz", str(path)]
    )
    assert status == 0
    assert "name=policy" in path.read_text()


def test_an_unwritable_graphviz_path_is_one_line_and_exit_2(tmp_path, capsys):
    (tmp_path / "afile").write_text("x")
    status = cli.main(
        [
            "reproduce",
            "--runs",
            "1",
            "--episodes",
            "1",
            "--setups",
            "rl",
            "--out",
            str(tmp_path / "out"),
            "--graphviz",
            str(tmp_path / "afile" / "sub.dot"),
        ]
    )
    assert status == 2
    assert "--graphviz" in capsys.readouterr().err
    assert not (tmp_path / "out").exists()
