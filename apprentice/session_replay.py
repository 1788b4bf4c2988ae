"""A recorded teaching session read back, and played again in Meshcat.

``load_session(folder)`` reads the records ``apprentice teach --out DIR`` writes
(``session.json``, ``decisions.csv``, ``advice.csv``; the columns are in the README's teaching
section) and refuses, in one line naming the file and what is wrong, a folder that is not a
session. ``timeline(records)`` turns them into frames in the order they happened: each decision
shown (its state drawn, the panel says which episode and action), each piece of advice as it
arrived (what was said, understood as what, its fate), each action taken (the state it led to,
worked out from the task model). ``play`` shows the frames on a scene, one by one, either live
(sleeping the time between them) or into a Meshcat recording at their session times, which
``StaticHtml`` turns into one standalone page.

The symbolic replay draws the frames on the symbolic table (``TableScene``); the Baxter
replay re-runs each recorded action on the station, recorded as ``apprentice simulate --html``
records, with the same panel (the station takes the actions' own physical time, so the panel's
times are the session's, not the animation's).
"""

from __future__ import annotations

import csv
import dataclasses
import json
import math
import typing
from pathlib import Path

import numpy as np

from apprentice.systems.errors import UsageError
from apprentice.systems.task.task_model import (
    ACTIONS,
    FINAL,
    NOT_AFFORDED,
    NUM_STATES,
    START,
    STATES,
    TRANSITIONS,
)

DECISION_COLUMNS = (
    "decision",
    "episode",
    "step",
    "state",
    "shown_at",
    "decided_at",
    "action",
    "explored",
    "advice_applied",
    "reward",
)
ADVICE_COLUMNS = (
    "advice",
    "arrived_at",
    "channel",
    "said",
    "understood",
    "confidence",
    "for_decision",
    "applied_to",
    "fate",
    "reaction_time",
)
"""The advice columns read (the file has more: nbest, detail)."""
PANEL_PATH = "/replay/panel"
RECORDING_FPS = 64.0
"""Frames per second of the replay's Meshcat recording (Meshcat's default)."""


class NotASession(UsageError):
    """The folder is not a teaching session, or its records cannot be read."""


@dataclasses.dataclass(frozen=True)
class Decision:
    """One row of ``decisions.csv``."""

    decision: int
    episode: int
    step: int
    state: int
    shown_at: float
    decided_at: float
    action: int
    explored: bool
    advice_applied: int | None
    reward: float


@dataclasses.dataclass(frozen=True)
class Advice:
    """One row of ``advice.csv`` (the columns replay shows, and the reaction time)."""

    advice: int
    arrived_at: float
    channel: str
    said: str
    understood: str
    confidence: float | None
    for_decision: int | None
    applied_to: int | None
    fate: str
    reaction_time: float | None


@dataclasses.dataclass(frozen=True)
class SessionRecords:
    """A session's folder read back: ``session.json`` as a dict, and the rows in file order."""

    folder: Path
    session: dict
    decisions: tuple[Decision, ...]
    advice: tuple[Advice, ...]

    @property
    def robot(self) -> str:
        return str(self.session.get("robot", "symbolic"))


@dataclasses.dataclass(frozen=True)
class Frame:
    """What the replay shows from ``time`` (s since the session's start) on: the task state
    drawn, the panel's lines, and what happened (``kind``: shown | advice | acted)."""

    time: float
    kind: str
    state: int
    lines: tuple[str, ...]
    decision: int


def _rows(path: Path, columns: typing.Sequence[str]) -> list[dict]:
    try:
        with path.open(newline="", encoding="utf-8") as file:
            reader = csv.DictReader(file)
            missing = [c for c in columns if c not in (reader.fieldnames or ())]
            if missing:
                raise NotASession(
                    f"{path} lacks the column(s) {', '.join(missing)}: it was not written by "
                    "apprentice teach"
                )
            return list(reader)
    except UnicodeDecodeError:
        raise NotASession(
            f"{path} is not UTF-8 text: it was not written by apprentice teach"
        ) from None


def _field(path: Path, line: int, column: str, text: str, parse):
    try:
        return parse(text)
    except (TypeError, ValueError):
        raise NotASession(
            f"{path}, line {line}: {column} = {text!r} cannot be read; the record is damaged"
        ) from None


def _optional_int(text: str) -> int | None:
    return int(text) if text.strip() else None


def _optional_float(text: str) -> float | None:
    return float(text) if text.strip() else None


def _finite(text: str) -> float:
    value = float(text)
    if not math.isfinite(value):
        raise ValueError(text)
    return value


def _state(text: str) -> int:
    value = int(text)
    if not 0 <= value < NUM_STATES:
        raise ValueError(text)
    return value


def _action(text: str) -> int:
    return ACTIONS.index(text.strip())


def _flag(text: str) -> bool:
    if text.strip() not in ("0", "1"):
        raise ValueError(text)
    return text.strip() == "1"


def load_session(folder: str | Path) -> SessionRecords:
    """Read a session's records; raise ``NotASession`` (one line) for anything else."""
    folder = Path(folder)
    if not folder.is_dir():
        raise NotASession(f"{str(folder)!r} is not a folder: give a folder apprentice teach wrote")
    files = [name for name in ("session.json", "decisions.csv") if not (folder / name).is_file()]
    if files:
        raise NotASession(
            f"{str(folder)!r} is not a teaching session: it has no {' or '.join(files)} "
            "(give the --out folder of apprentice teach)"
        )
    try:
        session = json.loads((folder / "session.json").read_text(encoding="utf-8"))
    except (UnicodeDecodeError, json.JSONDecodeError) as error:
        raise NotASession(f"{folder / 'session.json'} is not valid JSON ({error})") from None
    if not isinstance(session, dict):
        raise NotASession(f"{folder / 'session.json'} does not hold a JSON object")
    path = folder / "decisions.csv"
    decisions = []
    for line, row in enumerate(_rows(path, DECISION_COLUMNS), start=2):

        def get(column, parse, row=row, line=line):
            return _field(path, line, column, row[column] or "", parse)

        decisions.append(
            Decision(
                decision=get("decision", int),
                episode=get("episode", int),
                step=get("step", int),
                state=get("state", _state),
                shown_at=get("shown_at", _finite),
                decided_at=get("decided_at", _finite),
                action=get("action", _action),
                explored=get("explored", _flag),
                advice_applied=get("advice_applied", _optional_int),
                reward=get("reward", _finite),
            )
        )
    advice = []
    path = folder / "advice.csv"
    if path.is_file():
        for line, row in enumerate(_rows(path, ADVICE_COLUMNS), start=2):

            def get(column, parse, row=row, line=line):
                return _field(path, line, column, row[column] or "", parse)

            advice.append(
                Advice(
                    advice=get("advice", int),
                    arrived_at=get("arrived_at", _finite),
                    channel=row["channel"] or "",
                    said=row["said"] or "",
                    understood=row["understood"] or "",
                    confidence=get("confidence", _optional_float),
                    for_decision=get("for_decision", _optional_int),
                    applied_to=get("applied_to", _optional_int),
                    fate=row["fate"] or "",
                    reaction_time=get("reaction_time", _optional_float),
                )
            )
    return SessionRecords(folder, session, tuple(decisions), tuple(advice))


def state_after(decision: Decision) -> int:
    """The task state the decision's action led to (the same state where not afforded)."""
    following = int(TRANSITIONS[decision.state, decision.action])
    return decision.state if following == NOT_AFFORDED else following


def _advice_line(advice: Advice) -> str:
    understood = advice.understood or "not understood"
    confidence = "" if advice.confidence is None else f" {advice.confidence:.2f}"
    return (
        f"advice {advice.advice} ({advice.channel}) at {advice.arrived_at:.2f} s: "
        f"{advice.said!r} -> {understood}{confidence}: {advice.fate or '-'}"
    )


def timeline(records: SessionRecords) -> list[Frame]:
    """Every decision shown, every piece of advice arrived and every action taken, in time
    order (at equal times: shown, then advice, then acted)."""
    decisions = sorted(records.decisions, key=lambda d: (d.shown_at, d.decision))
    events: list[tuple[float, int, int, object]] = []
    for index, decision in enumerate(decisions):
        events.append((decision.shown_at, 0, index, decision))
        events.append((decision.decided_at, 2, index, decision))
    for index, advice in enumerate(records.advice):
        events.append((advice.arrived_at, 1, index, advice))
    events.sort(key=lambda event: event[:3])
    frames: list[Frame] = []
    on_show: Decision | None = None
    drawn = START
    header = "before the first decision"
    advice_lines: list[str] = []
    for time, kind, _, item in events:
        if kind == 0:
            on_show, drawn = item, item.state
            header = f"episode {item.episode}, action {item.step} (decision {item.decision})"
            advice_lines = []
            done = "waiting for advice"
            frames.append(_frame(time, "shown", drawn, header, done, advice_lines, item.decision))
        elif kind == 1:
            advice_lines = (advice_lines + [_advice_line(item)])[-2:]
            done = "waiting for advice"
            number = on_show.decision if on_show else 0
            frames.append(_frame(time, "advice", drawn, header, done, advice_lines, number))
        else:
            drawn = state_after(item)
            how = "explored" if item.explored else "greedy"
            if item.advice_applied is not None:
                how = f"advice {item.advice_applied} followed"
            done = f"did: {ACTIONS[item.action]} ({how}), reward {item.reward:g}"
            frames.append(_frame(time, "acted", drawn, header, done, advice_lines, item.decision))
    return frames


def _frame(time, kind, state, header, done, advice_lines, decision) -> Frame:
    lines = (header, STATES[state].describe(), done, *advice_lines)
    return Frame(float(time), kind, int(state), tuple(lines), int(decision))


class TimedMeshcat:
    """A Meshcat whose ``SetTransform`` and ``SetProperty`` calls land in its recording at
    ``time`` (when set); everything else goes to the Meshcat unchanged. It lets a scene that
    draws with plain calls (``TableScene``) draw into an animation."""

    def __init__(self, meshcat):
        self._meshcat = meshcat
        self.time: float | None = None

    def SetTransform(self, path, X, time_in_recording=None):
        if not hasattr(X, "GetAsMatrix4"):  # a 4x4 matrix: Meshcat does not record those
            self._meshcat.SetTransform(path, X)
            return
        self._meshcat.SetTransform(path, X, time_in_recording=self._at(time_in_recording))

    def SetProperty(self, path, name, value, time_in_recording=None):
        self._meshcat.SetProperty(path, name, value, time_in_recording=self._at(time_in_recording))

    def _at(self, time):
        return self.time if time is None else time

    def __getattr__(self, name):
        return getattr(self._meshcat, name)


class RecordedPanel:
    """The replay's text panel, one strip per line. Each strip has one Meshcat panel per
    distinct text it shows, all made at the start and shown one at a time by their "visible"
    property, which Meshcat animations record (a panel's text itself, a new mesh, cannot be
    animated). The strips are drawn at half size and the panel scaled up twice (a Meshcat
    transform may scale), so a page with hundreds of texts stays a few megabytes."""

    ROWS = 5
    SHRINK = 2.0

    def __init__(self, meshcat, X_WP, width: float, height: float, font_size: float):
        self._meshcat = meshcat
        matrix = np.asfortranarray(X_WP.GetAsMatrix4())
        matrix[:3, :3] *= self.SHRINK
        meshcat.SetTransform(PANEL_PATH, matrix)
        self._width = width / self.SHRINK
        self._row = height / self.ROWS / self.SHRINK
        self._font = font_size / self.SHRINK
        self._panels: list[dict[str, str]] = [{} for _ in range(self.ROWS)]
        self._shown: list[str | None] = [None] * self.ROWS

    def _row_pose(self, row: int):
        from pydrake.math import RigidTransform

        return RigidTransform([0.0, 0.0, (self.ROWS / 2 - row - 0.5) * self._row])

    def prepare(self, texts: typing.Iterable[tuple[str, ...]]) -> None:
        """Make a hidden panel for each distinct line of each row, hidden at time 0 of the
        recording."""
        from apprentice.systems.task.meshcat_text import TextPanel

        for lines in texts:
            for row, line in enumerate(self._rows(lines)):
                panels = self._panels[row]
                if line in panels:
                    continue
                path = f"{PANEL_PATH}/{row}/{len(panels)}"
                panel = TextPanel(
                    self._meshcat, path, self._row_pose(row), self._width, self._row, self._font
                )
                panel.SetText([line])
                self._meshcat.SetProperty(path, "visible", False, time_in_recording=0.0)
                panels[line] = path

    def _rows(self, lines: tuple[str, ...]) -> list[str]:
        return [*lines, *[""] * self.ROWS][: self.ROWS]

    def show(self, lines: tuple[str, ...], time: float) -> None:
        for row, line in enumerate(self._rows(lines)):
            path = self._panels[row][line]
            if path == self._shown[row]:
                continue
            if self._shown[row] is not None:
                self._meshcat.SetProperty(
                    self._shown[row], "visible", False, time_in_recording=time
                )
            self._meshcat.SetProperty(path, "visible", True, time_in_recording=time)
            self._shown[row] = path


class SymbolicReplayScene:
    """The symbolic table and the replay's panel in one Meshcat; ``show(frame, time)`` draws
    a frame (into the recording at ``time`` when recording). ``drawn`` lists the states drawn,
    in order."""

    def __init__(self, meshcat, frames: typing.Sequence[Frame]):
        from apprentice.systems.task.table_drawing import TableScene

        self.meshcat = TimedMeshcat(meshcat)
        self.meshcat.time = 0.0
        self.table = TableScene(self.meshcat)
        self.panel = RecordedPanel(self.meshcat, *panel_place("symbolic"))
        self.panel.prepare(frame.lines for frame in frames)
        self.drawn: list[int] = []
        self._drawn_at = 0.0

    def show(self, frame: Frame, time: float) -> None:
        if not self.drawn or self.drawn[-1] != frame.state:
            if self.drawn:
                # Meshcat interpolates a pose between keyframes: hold the last state until
                # one recording frame before the new one, so that objects jump, not drift.
                self.meshcat.time = max(self._drawn_at, time - 1.0 / RECORDING_FPS)
                self.table.Draw(STATES[self.drawn[-1]])
            self.meshcat.time = time
            self.table.Draw(STATES[frame.state])
            self.drawn.append(frame.state)
            self._drawn_at = time
        self.meshcat.time = time
        self.panel.show(frame.lines, time)


def panel_place(robot: str):
    """Where the replay's panel stands for ``robot`` (pose, width and height in m, font size),
    read by the robot's camera: behind the symbolic table, tilted towards the drawing's camera;
    beyond the Baxter station's table, facing the station's camera."""
    from pydrake.math import RigidTransform, RollPitchYaw

    if robot == "baxter":
        from apprentice.diagrams.baxter_recording import CAMERA_POSITION

        p_WP = np.array([1.2, -0.30, 0.12])
        to_camera = np.array(CAMERA_POSITION) - p_WP
        yaw = float(np.arctan2(-to_camera[1], -to_camera[0]))
        pitch = float(np.arctan2(to_camera[2], np.hypot(to_camera[0], to_camera[1])))
        return RigidTransform(RollPitchYaw(0.0, pitch, yaw), p_WP), 1.0, 0.2, 18
    return RigidTransform(RollPitchYaw(0.0, 0.55, 0.0), [0.62, 0.0, 0.42]), 1.5, 0.26, 26


def play(
    scene,
    frames: typing.Sequence[Frame],
    speed: float = 1.0,
    sleep: typing.Callable[[float], None] | None = None,
) -> None:
    """Show ``frames`` on ``scene`` at their session times divided by ``speed``; with
    ``sleep`` (e.g. ``time.sleep``) wait out the gaps between them, live."""
    previous = 0.0
    for frame in frames:
        at = frame.time / speed
        if sleep is not None and at > previous:
            sleep(at - previous)
        previous = max(previous, at)
        scene.show(frame, at)


def final_frames(records: SessionRecords, frames: list[Frame]) -> list[Frame]:
    """``frames`` followed, a second after the last, by one that says how the session ended
    (the last state stays)."""
    if not frames:
        return frames
    last = frames[-1]
    episodes = len({d.episode for d in records.decisions if state_after(d) == FINAL})
    lines = (
        f"end of the session: {len(records.decisions)} decisions, "
        f"{len(records.advice)} advice, {episodes} episode(s) finished",
        STATES[last.state].describe(),
    )
    return [*frames, Frame(last.time + 1.0, "end", last.state, lines, last.decision)]


class BaxterReplayScene:
    """The Baxter station re-running each recorded action, with the replay's panel, recorded
    into the station's Meshcat animation. The animation's clock is the station's: a frame is
    shown when the station gets there (an action takes its physical time; a piece of advice
    is shown half a second after the one before). ``drawn`` lists the recorded states shown;
    ``station_states`` the station's own state at each decision shown (they differ only
    where a skill failed on the station)."""

    ADVICE_GAP = 0.5

    def __init__(self, meshcat, frames: typing.Sequence[Frame], records: SessionRecords, config):
        from apprentice.diagrams.baxter_driver import BaxterDriver
        from apprentice.diagrams.baxter_station import MakeBaxterStation

        self.driver = BaxterDriver(MakeBaxterStation(config.baxter, meshcat))
        self.driver.station.recording.start()
        self.panel = RecordedPanel(meshcat, *panel_place("baxter"))
        self.panel.prepare(frame.lines for frame in frames)
        self._decisions = {d.decision: d for d in records.decisions}
        self._episode: int | None = None
        self.drawn: list[int] = []
        self.station_states: list[int] = []

    def show(self, frame: Frame, time: float) -> None:
        from apprentice.systems.task.task_model import STATE_CODE

        decision = self._decisions.get(frame.decision)
        if frame.kind == "shown" and decision is not None:
            if self._episode is not None and decision.episode != self._episode:
                self.driver.reset()
            self._episode = decision.episode
            self.drawn.append(frame.state)
            self.station_states.append(STATE_CODE[self.driver.task_state()])
        elif frame.kind in ("advice", "end"):
            self.driver.advance_to(self.driver.time + self.ADVICE_GAP)
        elif frame.kind == "acted" and decision is not None:
            # The panel names the action while the arm carries it out.
            self.panel.show(frame.lines, self.driver.time)
            self.driver.execute(decision.action)
            return
        self.panel.show(frame.lines, self.driver.time)
