"""The table-cleaning task as a plain model: states, actions, transitions, reward, optimal policy.

This is a reconstruction (the paper gives only the counts: 46 states, 8 actions): a state is
the hand position, the held object, the cup position and the table condition, plus one
absorbing FINAL state; 8 action classes with preconditions ("affordances") and effects.
Everything here is computed once by enumeration and exposed as numpy tables, so the learner,
the teacher and the symbolic robot can look transitions up for many runs at once.

State codes are the numbers the affordance network sees as input and predicts as output
(``-1`` = not afforded). They are fixed by the enumeration order below and must not change:
trained weights under ``models/`` depend on them.
"""

from __future__ import annotations

import dataclasses
import functools
from collections import deque

import numpy as np

HAND_POSITIONS = ("home", "left", "right")
HELD_OBJECTS = ("free", "sponge", "cup")
CUP_POSITIONS = ("left", "right", "hand")
TABLE_CONDITIONS = ("both dirty", "left clean", "right clean")

ACTIONS = (
    "get sponge",
    "get cup",
    "drop sponge",
    "drop cup",
    "go home",
    "go left",
    "go right",
    "clean",
)
GET_SPONGE, GET_CUP, DROP_SPONGE, DROP_CUP, GO_HOME, GO_LEFT, GO_RIGHT, CLEAN = range(8)
NUM_ACTIONS = len(ACTIONS)

NOT_AFFORDED = -1
"""The affordance code for an action that cannot be performed in a state (the paper's -1)."""


@dataclasses.dataclass(frozen=True)
class TaskState:
    """One state of the cleaning task; ``is_final`` marks the absorbing goal state."""

    hand: str = "home"
    held: str = "free"
    cup: str = "left"
    table: str = "both dirty"
    is_final: bool = False

    def describe(self) -> str:
        """A short human-readable form, e.g. ``hand=home held=free cup=left table=both dirty``."""
        if self.is_final:
            return "FINAL (both zones clean)"
        return f"hand={self.hand} held={self.held} cup={self.cup} table={self.table}"


FINAL_STATE = TaskState(hand="", held="", cup="", table="both clean", is_final=True)
START_STATE = TaskState()


def _enumerate_states() -> tuple[TaskState, ...]:
    """All 46 states in code order: 3 conditions x 3 hands x 5 (held, cup) cases, then FINAL."""
    held_cup = (
        ("free", "left"),
        ("free", "right"),
        ("sponge", "left"),
        ("sponge", "right"),
        ("cup", "hand"),
    )
    states = [
        TaskState(hand=hand, held=held, cup=cup, table=table)
        for table in TABLE_CONDITIONS
        for hand in HAND_POSITIONS
        for held, cup in held_cup
    ]
    return tuple(states) + (FINAL_STATE,)


STATES = _enumerate_states()
NUM_STATES = len(STATES)
STATE_CODE = {state: code for code, state in enumerate(STATES)}
START = STATE_CODE[START_STATE]
FINAL = STATE_CODE[FINAL_STATE]


def apply_action(state: TaskState, action: int) -> TaskState | None:
    """The state reached by ``action`` from ``state``, or None where the action is not afforded.

    Preconditions and effects: one suction cup holds at most one object, the
    sponge lives at home, a held cup travels with the hand, and cleaning a zone needs the
    sponge, the hand over that zone, the cup elsewhere and the zone still dirty.
    """
    if state.is_final:
        return None
    replace = functools.partial(dataclasses.replace, state)
    if action in (GO_HOME, GO_LEFT, GO_RIGHT):
        target = HAND_POSITIONS[action - GO_HOME]
        return None if target == state.hand else replace(hand=target)
    if action == GET_SPONGE:
        ok = state.held == "free" and state.hand == "home"
        return replace(held="sponge") if ok else None
    if action == GET_CUP:
        ok = state.held == "free" and state.hand == state.cup
        return replace(held="cup", cup="hand") if ok else None
    if action == DROP_SPONGE:
        ok = state.held == "sponge" and state.hand == "home"
        return replace(held="free") if ok else None
    if action == DROP_CUP:
        ok = state.held == "cup" and state.hand in ("left", "right")
        return replace(held="free", cup=state.hand) if ok else None
    if action == CLEAN:
        side = state.hand
        already_clean = state.table == f"{side} clean"
        ok = (
            state.held == "sponge"
            and side in ("left", "right")
            and state.cup != side
            and not already_clean
        )
        if not ok:
            return None
        if state.table == "both dirty":
            return replace(table=f"{side} clean")
        return FINAL_STATE
    raise ValueError(f"action {action!r} is not an action code 0..{NUM_ACTIONS - 1}")


def _transition_table() -> np.ndarray:
    table = np.full((NUM_STATES, NUM_ACTIONS), NOT_AFFORDED, dtype=np.int64)
    for code, state in enumerate(STATES):
        for action in range(NUM_ACTIONS):
            nxt = apply_action(state, action)
            if nxt is not None:
                table[code, action] = STATE_CODE[nxt]
    return table


TRANSITIONS = _transition_table()
"""``TRANSITIONS[s, a]`` is the next state's code, or ``NOT_AFFORDED``; shape (46, 8)."""
TRANSITIONS.setflags(write=False)

AFFORDED = TRANSITIONS != NOT_AFFORDED
"""Boolean (46, 8) mask of the 118 afforded state-action pairs."""
AFFORDED.setflags(write=False)


def reward(next_state: np.ndarray | int, succeeded: np.ndarray | bool = True) -> np.ndarray:
    """The reward of an action (the paper's eq. 4): 1 on reaching FINAL, else 0.

    ``next_state``: the state the action left the task in; ``succeeded``: whether the action
    was carried out (one that was not earns 0). The one reward of the project: the symbolic
    robot, the Baxter station's executor and the Gymnasium env all give this, so changing it
    here changes what every learner learns from. Vectorised: arrays of runs in, an array out.
    """
    return np.where((np.asarray(next_state) == FINAL) & succeeded, 1.0, 0.0)


def _distances_to_final() -> np.ndarray:
    """Shortest number of actions from each state to FINAL (breadth-first on reversed edges)."""
    distance = np.full(NUM_STATES, np.iinfo(np.int64).max, dtype=np.int64)
    distance[FINAL] = 0
    queue = deque([FINAL])
    while queue:
        target = queue.popleft()
        sources, _ = np.nonzero(TRANSITIONS == target)
        for source in sources:
            if distance[source] > distance[target] + 1:
                distance[source] = distance[target] + 1
                queue.append(source)
    return distance


DISTANCE_TO_FINAL = _distances_to_final()
DISTANCE_TO_FINAL.setflags(write=False)

OPTIMAL_ACTIONS = np.zeros((NUM_STATES, NUM_ACTIONS), dtype=bool)
"""``OPTIMAL_ACTIONS[s, a]``: action a starts a shortest path from s to FINAL (the teacher's
policy; ties are broken at random by the teacher)."""
for _s in range(NUM_STATES):
    for _a in np.flatnonzero(AFFORDED[_s]):
        OPTIMAL_ACTIONS[_s, _a] = (
            DISTANCE_TO_FINAL[TRANSITIONS[_s, _a]] == DISTANCE_TO_FINAL[_s] - 1
        )
OPTIMAL_ACTIONS.setflags(write=False)


def optimal_plan(state: int = START, rng: np.random.Generator | None = None) -> list[int]:
    """A shortest action sequence from ``state`` to FINAL; ties broken by ``rng`` (else first)."""
    plan = []
    while state != FINAL:
        choices = np.flatnonzero(OPTIMAL_ACTIONS[state])
        action = int(choices[0] if rng is None else rng.choice(choices))
        plan.append(action)
        state = int(TRANSITIONS[state, action])
    return plan


def expected_random_walk_length(start: int = START) -> float:
    """Exact expected number of actions of a walk that picks uniformly among afforded actions.

    FINAL is absorbing; the expected hitting time solves (I - P_transient) t = 1.
    """
    transient = [s for s in range(NUM_STATES) if s != FINAL]
    index = {s: i for i, s in enumerate(transient)}
    matrix = np.eye(len(transient))
    for s in transient:
        actions = np.flatnonzero(AFFORDED[s])
        for a in actions:
            nxt = int(TRANSITIONS[s, a])
            if nxt != FINAL:
                matrix[index[s], index[nxt]] -= 1.0 / len(actions)
    hitting = np.linalg.solve(matrix, np.ones(len(transient)))
    return float(hitting[index[start]])


def action_code(name: str) -> int:
    """The code of an action given by its name (e.g. ``"get sponge"``), with a clear error."""
    try:
        return ACTIONS.index(name)
    except ValueError:
        raise ValueError(
            f"unknown action {name!r}; the actions are: {', '.join(ACTIONS)}"
        ) from None
