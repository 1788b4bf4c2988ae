"""``apprentice teach`` end to end: a scripted person types free words through a pipe, and
hostile input to a session is held."""

import csv
import json
import os
import signal
import subprocess
import sys
import time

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


def start_teach(tmp_path, *args, stdin=subprocess.PIPE):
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
        stdin=stdin,
        stdout=subprocess.PIPE,
        stderr=open(tmp_path / "stderr.txt", "w"),
        text=True,
        bufsize=1,
        env=dict(os.environ, PYTHONUNBUFFERED="1"),
    )


def waiting(line: str) -> tuple[int, int] | None:
    """(decision id, state code) of a "waiting for advice" line, or None for any other."""
    if "| waiting" not in line:
        return None
    head, described = line.split(" | waiting")[0].split(": ", 1)
    return int(head.split()[1]), DESCRIBED[described]


def optimal(state: int) -> str:
    return ACTIONS[int(np.flatnonzero(OPTIMAL_ACTIONS[state])[0])]


def read_csv(path):
    with open(path, newline="") as handle:
        return list(csv.DictReader(handle))


@pytest.mark.slow
def test_a_person_typing_the_optimal_action_teaches_the_13_action_policy(tmp_path):
    teach = start_teach(
        tmp_path, "--channels", "keyboard", "--pace", "until_advised", "--episodes", "12"
    )
    typed = 0
    for line in teach.stdout:
        shown = waiting(line)
        if shown is not None:
            time.sleep(0.3)  # a program, but not faster than a person reacts
            teach.stdin.write(SAID[optimal(shown[1])] + "\n")
            teach.stdin.flush()
            typed += 1
    assert teach.wait(timeout=60) == 0, (tmp_path / "stderr.txt").read_text()
    out = tmp_path / "out"
    advice = read_csv(out / "advice.csv")
    assert len(advice) == typed > 12 * 11
    assert all(row["channel"] == "typed" and row["fate"] == "followed" for row in advice)
    assert all(row["applied_to"] == row["for_decision"] for row in advice)
    assert {row["understood"] for row in advice} == set(ACTIONS)
    assert {row["said"] for row in advice} <= set(SAID.values())
    episodes = read_csv(out / "episodes.csv")
    assert [row["episode"] for row in episodes] == [str(e) for e in range(1, 13)]
    assert all(row["setup"] == "teach" and row["reward"] == "1" for row in episodes)
    assert len(read_csv(out / "decisions.csv")) == sum(int(r["actions"]) for r in episodes)
    assert len(list((out / "qtables").glob("episode_*.npy"))) == 12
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
def test_a_person_typing_with_human_reaction_times_at_the_default_pace(tmp_path):
    """Reaction times 1.5-4.5 s (seeded), the default pace: each line is applied to the
    decision it was typed for, and the terminal says what became of it."""
    rng = np.random.default_rng(18)
    teach = start_teach(
        tmp_path, "--channels", "keyboard", "--episodes", "1", "--participant", "P7"
    )
    lines = iter(teach.stdout)
    typed, printed = {}, []
    try:
        for line in lines:
            printed.append(line)
            shown = waiting(line)
            if shown is None:
                continue
            if len(typed) == 4:
                teach.stdin.write("stop\n")
                teach.stdin.flush()
                break
            time.sleep(rng.uniform(1.5, 4.5))
            teach.stdin.write(SAID[optimal(shown[1])] + "\n")
            teach.stdin.flush()
            typed[shown[0]] = optimal(shown[1])
        printed += list(lines)
        assert teach.wait(timeout=60) == 0, (tmp_path / "stderr.txt").read_text()
    finally:
        if teach.poll() is None:
            teach.kill()
    rest = "".join(printed)
    out = tmp_path / "out"
    advice = read_csv(out / "advice.csv")
    assert [int(row["for_decision"]) for row in advice] == list(typed)
    assert all(row["applied_to"] == row["for_decision"] for row in advice)
    assert [row["fate"] for row in advice] == ["followed"] * 4
    assert all(1.5 <= float(row["reaction_time"]) <= 5.0 for row in advice)
    for row in advice:
        assert f"advice {row['advice']} [typed] {row['said']!r} -> {row['understood']}" in rest
    decisions = {row["decision"]: row for row in read_csv(out / "decisions.csv")}
    for row in advice:
        assert decisions[row["for_decision"]]["advice_applied"] == row["advice"]
        assert decisions[row["for_decision"]]["action"] == typed[int(row["for_decision"])]
    session = json.loads((out / "session.json").read_text())
    assert session["participant"] == "P7" and session["pace"] == 5.0
    assert session["started_at"].endswith("+00:00") or session["started_at"][-6] in "+-"
    events = [row["event"] for row in read_csv(out / "events.csv")]
    assert events[0] == "start" and "stop" in events and events[-1] == "end"


@pytest.mark.slow
def test_ctrl_c_keeps_everything_up_to_the_last_row(tmp_path):
    teach = start_teach(tmp_path, "--channels", "keyboard", "--pace", "until_advised")
    answered = 0
    for line in teach.stdout:
        shown = waiting(line)
        if shown is None:
            continue
        if answered == 5:
            teach.send_signal(signal.SIGINT)
            break
        time.sleep(0.3)
        teach.stdin.write(SAID[optimal(shown[1])] + "\n")
        teach.stdin.flush()
        answered += 1
    rest = teach.stdout.read()
    assert teach.wait(timeout=60) == 130, (tmp_path / "stderr.txt").read_text()
    assert "(interrupted)" in rest
    out = tmp_path / "out"
    advice = read_csv(out / "advice.csv")
    assert [row["fate"] for row in advice] == ["followed"] * 5
    assert [int(row["for_decision"]) for row in advice] == [2, 3, 4, 5, 6]
    assert len(read_csv(out / "decisions.csv")) >= 6
    assert read_csv(out / "episodes.csv") == []  # no episode finished
    assert [row["event"] for row in read_csv(out / "events.csv")][-2:] == ["interrupt", "end"]
    with np.load(out / "qtable.npz") as tables:
        assert tables["teach"].shape == (1, 46, 8)
    assert (out / "command.txt").read_text() == "teach\n"


def test_hostile_keyboard_input_is_refused_line_by_line_and_the_session_goes_on(tmp_path):
    """A non-UTF-8 byte, a 10 MB line and a million piped lines: each refused or dropped with
    a bounded record, and the session finishes its episode."""
    stdin = tmp_path / "stdin.bin"
    with open(stdin, "wb") as handle:
        handle.write(b"go \xff left\n")
        handle.write(b"y" * (10 * 2**20) + b"\n")
        handle.write(b"go left\n" * 1_000_000)
    started = time.monotonic()
    with open(stdin, "rb") as handle:
        teach = start_teach(
            tmp_path, "--channels", "keyboard", "--pace", "0", "--episodes", "1", stdin=handle
        )
        teach.stdout.read()
        assert teach.wait(timeout=120) == 0, (tmp_path / "stderr.txt").read_text()
    assert time.monotonic() - started < 120
    out = tmp_path / "out"
    assert (out / "advice.csv").stat().st_size < 200_000
    advice = read_csv(out / "advice.csv")
    refused = [row for row in advice if row["fate"] == "refused"]
    assert any("not UTF-8" in row["detail"] for row in refused)
    assert any("longer than 1000 bytes" in row["detail"] for row in refused)
    assert any("dropped" in row["detail"] for row in refused)
    assert read_csv(out / "episodes.csv")[0]["reward"] == "1"


@pytest.mark.parametrize(
    "args, message",
    [
        (["--pace", "-1"], "--pace '-1' is invalid"),
        (["--pace", "1e308"], "--pace '1e308' is invalid"),
        (["--pace", "nan"], "--pace 'nan' is invalid"),
        (["--pace", "soon"], "0 to 600, or until_advised"),
        (["--episodes", "0"], "--episodes 0 must be at least 1"),
        (["--episodes", "1000000000"], "use fewer --episodes"),
        (["--channels", "voice"], "needs --listen DIR"),
        (["--channels", "telepathy"], "teacher.human.channels"),
        (["--listen", "/no/such/folder"], "teacher.human.listen"),
    ],
)
def test_bad_options_are_refused_with_one_line_before_any_folder(args, message, capsys, tmp_path):
    assert main(["teach", "--out", str(tmp_path / "out"), *args]) == 2
    assert message in capsys.readouterr().err
    assert not (tmp_path / "out").exists()


def test_a_microphone_that_cannot_start_leaves_no_folder(capsys, tmp_path):
    args = ["--channels", "scripted", "--microphone", "no such device 18"]
    assert main(["teach", "--out", str(tmp_path / "out"), *args]) == 2
    assert "microphone" in capsys.readouterr().err
    assert not (tmp_path / "out").exists()
    assert main(["teach", "--out", str(tmp_path / "out"), *args]) == 2  # the rerun: same line
    assert "microphone" in capsys.readouterr().err


@pytest.mark.slow
def test_two_sessions_started_at_once_on_one_folder_one_is_refused(tmp_path):
    both = [
        start_teach(tmp_path, "--channels", "keyboard", "--pace", "until_advised") for _ in range(2)
    ]
    try:
        deadline = time.monotonic() + 90
        while all(teach.poll() is None for teach in both) and time.monotonic() < deadline:
            time.sleep(0.2)
        refused = next(teach for teach in both if teach.poll() is not None)
        running = next(teach for teach in both if teach is not refused)
        assert refused.wait() == 2
        running.stdin.write("stop\n")
        running.stdin.flush()
        assert running.wait(timeout=60) == 0
    finally:
        for teach in both:
            if teach.poll() is None:
                teach.kill()
    assert [row["event"] for row in read_csv(tmp_path / "out" / "events.csv")][-1] == "end"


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


def test_each_row_is_in_the_file_as_soon_as_its_event_happened(tmp_path):
    from apprentice.systems.learning.human_teacher import AdviceRecord, DecisionRecord
    from apprentice.teaching import FolderRecords

    records = FolderRecords(tmp_path)
    records.event(0.0, "start", "at once")
    records.decision(DecisionRecord(1, 1, 1, 0, 0.1, 0.1, "get sponge", 1, "", 0.0))
    heard = AdviceRecord(
        1,
        2.5,
        "voice",
        "1.wav: get the sponge",
        "get the sponge|get a sponge",
        "get sponge",
        0.9,
        2,
        2,
        "followed",
        2.4,
        audio=b"RIFF....",
    )
    records.advice_done(heard)
    # Read while the session is still open (a tool following it live, or a killed session).
    assert read_csv(tmp_path / "events.csv") == [
        {"at": "0.0", "event": "start", "detail": "at once"}
    ]
    assert read_csv(tmp_path / "decisions.csv")[0]["action"] == "get sponge"
    (row,) = read_csv(tmp_path / "advice.csv")
    assert row["nbest"] == "get the sponge|get a sponge" and row["fate"] == "followed"
    assert (tmp_path / "heard" / "advice_0001_1.wav").read_bytes() == b"RIFF...."
    records.close()


@pytest.mark.speech
def test_spoken_advice_keeps_its_wav_and_its_nbest_list(tmp_path):
    import soundfile

    from apprentice.systems.speech.instructions import load_instructions
    from apprentice.systems.speech.voices import shared_synthesizer

    listen, staging = tmp_path / "listen", tmp_path / "staging"
    listen.mkdir()
    staging.mkdir()
    instructions = load_instructions()
    synthesizer = shared_synthesizer(instructions)
    teach = start_teach(
        tmp_path, "--channels", "keyboard", "--listen", str(listen), "--pace", "until_advised"
    )
    spoken = 0
    for line in teach.stdout:
        shown = waiting(line)
        if shown is None:
            continue
        if spoken:
            teach.stdin.write("stop\n")
            teach.stdin.flush()
            break
        advised = optimal(shown[1])
        action = ACTIONS.index(advised)
        sentence = instructions.sentences[list(instructions.classes).index(action)]
        soundfile.write(staging / "1.wav", synthesizer.render(sentence, "piper:joe"), 16000)
        os.replace(staging / "1.wav", listen / "1.wav")
        spoken += 1
    assert teach.wait(timeout=60) == 0, (tmp_path / "stderr.txt").read_text()
    out = tmp_path / "out"
    (row,) = read_csv(out / "advice.csv")
    assert (row["channel"], row["fate"], row["understood"]) == ("voice", "followed", advised)
    assert row["for_decision"] == row["applied_to"]
    assert row["said"].startswith("1.wav: ") and row["said"][7:] in row["nbest"].split("|")
    assert (out / "heard" / "advice_0001_1.wav").read_bytes() == (listen / "1.wav").read_bytes()
