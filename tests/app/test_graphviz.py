"""``--graphviz FILE``: the Diagram as Drake draws it, from reproduce and simulate."""

from apprentice import cli


def test_reproduce_writes_each_setups_learning_diagram(tmp_path):
    path = tmp_path / "learning.dot"
    status = cli.main(
        [
            "reproduce",
            "--runs",
            "1",
            "--episodes",
            "1",
            "--workers",
            "1",
            "--quiet",
            "--setups",
            "rl,irl_pro1_1m",
            "--out",
            str(tmp_path / "out"),
            "--graphviz",
            str(path),
        ]
    )
    assert status == 0
    rl = (tmp_path / "learning.rl.dot").read_text()
    irl = (tmp_path / "learning.irl_pro1_1m.dot").read_text()
    assert rl.startswith("digraph") and "name=learner" in rl and "name=teacher" in rl
    assert "name=speech_recognizer" in irl and "name=microphone_pro1_1m" in irl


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
