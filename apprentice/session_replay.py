"""A recorded teaching session played again in Meshcat.

``timeline(records)`` (a session read by ``apprentice.recorded_session.load_session``) turns
the records into frames in the order they happened: each decision shown (its state drawn, the
panel says which episode and action), each piece of advice as it arrived (what was said,
understood as what, its fate), each action taken (the state it led to, worked out from the task
model). ``play`` shows the frames on a scene, one by one, either live
(sleeping the time between them) or into a Meshcat recording at their session times, which
``StaticHtml`` turns into one standalone page.

The symbolic replay draws the frames on the symbolic table (``TableScene``); the Baxter
replay re-runs each recorded action on the station, recorded as ``apprentice simulate --html``
records, with the same panel (the station takes the actions' own physical time, so the panel's
times are the session's, not the animation's).
"""

from __future__ import annotations

import dataclasses
import typing

import numpy as np

from apprentice.recorded_session import Advice, Decision, RecordedSession
from apprentice.systems.task.task_model import (
    ACTIONS,
    FINAL,
    NOT_AFFORDED,
    START,
    STATES,
    TRANSITIONS,
)

PANEL_PATH = "/replay/panel"
RECORDING_FPS = 64.0
"""Frames per second of the replay's Meshcat recording (Meshcat's default)."""


@dataclasses.dataclass(frozen=True)
class Frame:
    """What the replay shows from ``time`` (s since the session's start) on: the task state
    drawn, the panel's lines, and what happened (``kind``: shown | advice | acted)."""

    time: float
    kind: str
    state: int
    lines: tuple[str, ...]
    decision: int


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


def timeline(records: RecordedSession) -> list[Frame]:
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


def final_frames(records: RecordedSession, frames: list[Frame]) -> list[Frame]:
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

    def __init__(self, meshcat, frames: typing.Sequence[Frame], records: RecordedSession, config):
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
