"""The figures of ``benchmarks/teaching_persons.py``: the greedy policy's length, and advice
counted as misapplied exactly when it was applied to another decision than the one the person
saw (and in another state), on records written by hand and on a real scripted session."""

import csv
import sys
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parents[2] / "benchmarks"))
import teaching_persons  # noqa: E402

from apprentice.systems.task.task_model import (  # noqa: E402
    ACTIONS,
    NUM_ACTIONS,
    NUM_STATES,
    START,
    TRANSITIONS,
    optimal_plan,
)


def plan_q(actions) -> np.ndarray:
    """A Q-table whose greedy policy follows ``actions`` from the start."""
    q = np.zeros((NUM_STATES, NUM_ACTIONS))
    state = START
    for action in actions:
        q[state, action] = 1.0
        state = int(TRANSITIONS[state, action])
    return q


def test_greedy_length_follows_the_q_table():
    assert teaching_persons.greedy_length(plan_q(optimal_plan(START))) == 13
    assert teaching_persons.greedy_length(np.zeros((NUM_STATES, NUM_ACTIONS))) is None


class Person:
    """What ``measure`` reads of a ``DelayedPerson``: (decision seen, delay after it was
    shown, action) of each piece of advice it gave."""

    def __init__(self, given):
        self.given = given


def write_records(folder: Path, decisions, advice) -> None:
    folder.mkdir()
    (folder / "qtables").mkdir()
    for name, rows in (("decisions.csv", decisions), ("advice.csv", advice)):
        with (folder / name).open("w", newline="") as file:
            writer = csv.DictWriter(file, fieldnames=list(rows[0]), lineterminator="\n")
            writer.writeheader()
            writer.writerows(rows)


def test_advice_applied_to_a_later_decision_is_misapplied(tmp_path):
    def decision(number, state, shown, decided, action, applied=""):
        return {
            "decision": number,
            "state": state,
            "shown_at": shown,
            "decided_at": decided,
            "action": action,
            "advice_applied": applied,
        }

    def advice(number, at, understood, for_decision, applied_to, fate):
        return {
            "advice": number,
            "arrived_at": at,
            "understood": understood,
            "for_decision": for_decision,
            "applied_to": applied_to,
            "fate": fate,
        }

    decisions = [
        decision(1, 0, 0.0, 0.0, "get sponge"),
        decision(2, 2, 0.0, 5.0, "go right"),
        decision(3, 12, 5.0, 6.5, "clean", applied=1),
        decision(4, 42, 6.5, 8.0, "go home", applied=2),
    ]
    advice_rows = [
        advice(1, 6.0, "go right", 3, 3, "followed"),  # chosen for decision 2, landed on 3
        advice(2, 7.5, "go home", 4, 4, "followed"),  # chosen for decision 4: right
        advice(3, 8.5, "drop sponge", 4, "", "late"),
    ]
    write_records(tmp_path / "s", decisions, advice_rows)
    person = Person(
        [
            (2, 6.0, ACTIONS.index("go right")),
            (4, 1.0, ACTIONS.index("go home")),
            (4, 2.0, ACTIONS.index("drop sponge")),
        ]
    )
    figures = teaching_persons.measure(tmp_path / "s", person)
    assert figures["misapplied"] == 1 and figures["other_state"] == 1
    assert figures["followed_there"] == 1  # the robot was taught 'go right' in state 12
    assert figures["followed"] == 2 and figures["late"] == 1 and figures["given"] == 3
    assert figures["unmatched"] == 0


def test_a_real_session_is_measured(tmp_path):
    figures = teaching_persons.run_one("fast", 0, 2, 5.0, tmp_path)
    assert figures["unmatched"] == 0
    assert figures["given"] >= 24 and figures["misapplied"] == 0
