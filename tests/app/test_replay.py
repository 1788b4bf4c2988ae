"""``apprentice replay``: a recorded teaching session read back and played in Meshcat.

The sessions here are written by hand as ``apprentice teach`` writes its records (two episodes
of the shortest plan, some advice followed, one late, one not understood), so the replay is
checked against known rows: every decision's state drawn in order, the advice shown at the time
it came, and the HTML page holding the recording (its animation decoded from the page).
"""

import base64
import csv
import json
import re

import msgpack
import pytest

from apprentice.cli import main
from apprentice.recorded_session import NotASession, load_session
from apprentice.session_replay import (
    SymbolicReplayScene,
    final_frames,
    play,
    state_after,
    timeline,
)
from apprentice.systems.task.task_model import ACTIONS, FINAL, START, TRANSITIONS, optimal_plan

DECISION_FIELDS = (
    "decision,episode,step,state,shown_at,decided_at,action,explored,advice_applied,reward"
).split(",")
ADVICE_FIELDS = (
    "advice,arrived_at,channel,said,nbest,understood,confidence,for_decision,applied_to,fate,"
    "reaction_time"
).split(",")


def write_session(folder, episodes=2, pace=3.0):
    """Two episodes of the shortest plan at ``pace``; advice at every third decision (followed),
    one late (arrived after its decision was taken) and one not understood."""
    folder.mkdir(parents=True, exist_ok=True)
    session = {
        "participant": "p01",
        "started_at": "2026-12-20T10:00:00.000+00:00",
        "robot": "symbolic",
        "channels": ["buttons"],
        "pace": pace,
        "episodes": episodes,
        "seed": 0,
    }
    (folder / "session.json").write_text(json.dumps(session))
    decisions, advice = [], []
    t, number = 0.0, 0

    def add_advice(at, said, understood, for_decision, applied_to, fate, shown):
        advice.append(
            {
                "advice": len(advice) + 1,
                "arrived_at": f"{at:.3f}",
                "channel": "button" if understood else "typed",
                "said": said,
                "nbest": "",
                "understood": understood,
                "confidence": "1.00" if understood else "",
                "for_decision": for_decision,
                "applied_to": applied_to,
                "fate": fate,
                "reaction_time": f"{at - shown:.3f}",
            }
        )

    for episode in range(1, episodes + 1):
        state = START
        for step, action in enumerate(optimal_plan(START), start=1):
            number += 1
            shown, decided = t, t + pace
            applied = ""
            if number % 3 == 0:
                add_advice(
                    shown + 1.5, ACTIONS[action], ACTIONS[action], number, number, "followed", shown
                )
                applied = len(advice)
            if number == 5:
                add_advice(shown + 0.5, "what time is it", "", number, "", "not_understood", shown)
            following = int(TRANSITIONS[state, action])
            decisions.append(
                {
                    "decision": number,
                    "episode": episode,
                    "step": step,
                    "state": state,
                    "shown_at": f"{shown:.3f}",
                    "decided_at": f"{decided:.3f}",
                    "action": ACTIONS[action],
                    "explored": 0,
                    "advice_applied": applied,
                    "reward": 1.0 if following == FINAL else 0.0,
                }
            )
            if number == 7:  # late: the person answered decision 7 after the robot went on
                add_advice(decided + 0.1, "go home", "go home", number, "", "late", shown)
            state = following
            t = decided + 0.2
    for name, fields, rows in (
        ("decisions.csv", DECISION_FIELDS, decisions),
        ("advice.csv", ADVICE_FIELDS, sorted(advice, key=lambda row: float(row["arrived_at"]))),
    ):
        with (folder / name).open("w", newline="") as file:
            writer = csv.DictWriter(file, fieldnames=fields, lineterminator="\n")
            writer.writeheader()
            writer.writerows(rows)
    return folder


def animation_of(page: str) -> dict:
    """The ``set_animation`` command a Meshcat StaticHtml page carries, by path: track name ->
    list of (frame, value)."""
    pattern = r'fetch\("data:application/octet-binary;base64,([A-Za-z0-9+/=]+)"\)'
    for match in re.finditer(pattern, page):
        command = msgpack.unpackb(base64.b64decode(match.group(1)), strict_map_key=False)
        if command.get("type") == "set_animation":
            return {
                entry["path"]: {
                    track["name"]: [(key["time"], key["value"]) for key in track["keys"]]
                    for track in entry["clip"]["tracks"]
                }
                for entry in command["animations"]
            }
    raise AssertionError("the page holds no Meshcat animation")


def test_the_timeline_shows_every_decision_in_order_and_the_advice_when_it_came(tmp_path):
    records = load_session(write_session(tmp_path / "session"))
    frames = timeline(records)
    shown = [frame for frame in frames if frame.kind == "shown"]
    assert [frame.decision for frame in shown] == [d.decision for d in records.decisions]
    assert [frame.state for frame in shown] == [d.state for d in records.decisions]
    assert [frame.time for frame in frames] == sorted(frame.time for frame in frames)
    advice_frames = [frame for frame in frames if frame.kind == "advice"]
    assert [frame.time for frame in advice_frames] == [a.arrived_at for a in records.advice]
    late = next(a for a in records.advice if a.fate == "late")
    frame = next(f for f in advice_frames if f.time == late.arrived_at)
    acted_late = next(f for f in frames if f.kind == "acted" and f.decision == late.for_decision)
    assert frames.index(frame) > frames.index(acted_late)  # after the robot went on
    assert any("'go home' -> go home 1.00: late" in line for line in frame.lines)
    refused = next(a for a in records.advice if a.fate == "not_understood")
    frame = next(f for f in advice_frames if f.time == refused.arrived_at)
    assert any("not understood: not_understood" in line for line in frame.lines)
    acted = [frame for frame in frames if frame.kind == "acted"]
    assert [frame.state for frame in acted] == [state_after(d) for d in records.decisions]
    assert acted[12].state == FINAL and acted[-1].state == FINAL


def test_the_symbolic_replay_draws_every_recorded_state_in_order(tmp_path):
    from pydrake.geometry import Meshcat

    records = load_session(write_session(tmp_path / "session"))
    frames = final_frames(records, timeline(records))
    scene = SymbolicReplayScene(Meshcat(), frames)
    play(scene, frames, speed=10.0)
    expected = []
    for decision in records.decisions:
        for state in (decision.state, state_after(decision)):
            if not expected or expected[-1] != state:
                expected.append(state)
    assert scene.drawn == expected
    assert scene.drawn.count(FINAL) == 2


def test_replay_writes_one_page_holding_the_recording(tmp_path, capsys):
    folder = write_session(tmp_path / "session")
    page = tmp_path / "replay.html"
    assert main(["replay", str(folder), "--html", str(page), "--speed", "2"]) == 0
    assert "replayed 26 decisions and 10 advice on the symbolic robot" in capsys.readouterr().out
    html = page.read_text()
    assert html.startswith("<!DOCTYPE html>")
    animation = animation_of(html)
    fps = 64
    # The hand visits home, right and left, at the (halved) times the actions were taken.
    hand = animation["/table_drawing/hand"][".position"]
    records = load_session(folder)
    moves = [d for d in records.decisions if ACTIONS[d.action].startswith("go ")]
    for decision in moves:
        assert any(abs(frame - decision.decided_at / 2 * fps) <= 1 for frame, _ in hand)
    # It jumps there (Meshcat interpolates between keyframes): no drift over a wait.
    for (before, old), (after, new) in zip(hand, hand[1:]):
        assert old == new or after - before <= 1, (before, after)
    # Every piece of advice shows a panel line at the time it came.
    panel_frames = {
        frame
        for path, tracks in animation.items()
        if path.startswith("/replay/panel/3/")
        for frame, visible in tracks.get(".visible", [])
        if visible
    }
    for advice in records.advice:
        assert any(abs(frame - advice.arrived_at / 2 * fps) <= 1 for frame in panel_frames)


@pytest.mark.parametrize(
    "damage, message",
    [
        (lambda folder: (folder / "session.json").unlink(), "has no session.json"),
        (lambda folder: (folder / "decisions.csv").write_text("a,b\n1,2\n"), "lacks the column"),
        (
            lambda folder: (folder / "decisions.csv").write_text(
                ",".join(DECISION_FIELDS) + "\n1,1,1,99,0,1,clean,0,,0\n"
            ),
            "line 2: state = '99' cannot be read",
        ),
        (
            lambda folder: (folder / "decisions.csv").write_text(
                ",".join(DECISION_FIELDS) + "\n1,1,1,0,0,1,dance,0,,0\n"
            ),
            "action = 'dance' cannot be read",
        ),
        (lambda folder: (folder / "session.json").write_text("{"), "not valid JSON"),
    ],
)
def test_a_folder_that_is_not_a_session_is_refused_in_one_line(tmp_path, capsys, damage, message):
    folder = write_session(tmp_path / "session")
    damage(folder)
    with pytest.raises(NotASession, match=re.escape(message)):
        load_session(folder)
    assert main(["replay", str(folder), "--html", str(tmp_path / "r.html")]) == 2
    error = capsys.readouterr().err
    assert error.count("\n") == 1 and message in error
    assert not (tmp_path / "r.html").exists()


def test_a_plain_folder_is_refused(tmp_path, capsys):
    assert main(["replay", str(tmp_path), "--html", str(tmp_path / "r.html")]) == 2
    assert "is not a teaching session" in capsys.readouterr().err


def test_a_real_scripted_session_replays_every_decision_in_order(tmp_path):
    """A short session of ``TeachingSession`` with a scripted person (simulated time): its
    records replay, each decision's state drawn in the order the robot took them."""
    from pydrake.geometry import Meshcat

    from apprentice.diagrams.config import SetupConfig, load_config
    from apprentice.systems.learning.advice_channels import DelayedPerson
    from apprentice.systems.learning.human_teacher import SimulatedClock
    from apprentice.teaching import TeachingSession

    config = load_config(
        None,
        [
            "robot=symbolic",
            "runs=1",
            "runs_per_task=1",
            "episodes=2",
            "seed=0",
            "teacher.kind=human",
            "teacher.human.channels=[scripted]",
        ],
    )
    config.setups = [SetupConfig(name="teach")]
    person = DelayedPerson(lambda rng: rng.uniform(1.5, 4.5), seed=1)
    folder = tmp_path / "session"
    TeachingSession(
        config, folder, channels=[person], announce=lambda line: None, clock=SimulatedClock()
    ).run()
    records = load_session(folder)
    assert len(records.decisions) >= 26 and records.advice
    frames = final_frames(records, timeline(records))
    shown = [frame.state for frame in frames if frame.kind == "shown"]
    assert shown == [d.state for d in records.decisions]
    scene = SymbolicReplayScene(Meshcat(), frames)
    play(scene, frames)
    assert scene.drawn.count(FINAL) == 2
    page = tmp_path / "replay.html"
    assert main(["replay", str(folder), "--html", str(page)]) == 0
    assert "/table_drawing/hand" in animation_of(page.read_text())
