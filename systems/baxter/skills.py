"""The Baxter's skills as lists of steps: what each symbolic action does with the arm.

A plain-Python core (no Drake state): ``plan_action`` turns an action, the estimated task state
and what stands on the table into the steps the ``SkillExecutor`` walks, or a reason why the
action cannot be done. It decides nothing from the task model; only the executor's walking of
the steps (and the physics) decides whether an action takes effect: ``effect_failure`` reads
each action's post-condition back from the plant's estimated scene.

What ``go``, ``get``, ``drop`` and ``clean`` do, when each fails and each post-condition are in
docs/baxter_station.md (*How an action runs*).
"""

from __future__ import annotations

import dataclasses

import numpy as np
from pydrake.math import RigidTransform
from pydrake.trajectories import PiecewisePolynomial

from apprentice.models.drake_models import SPONGE_SIZE
from apprentice.systems.baxter.arm_planner import R_TIP_DOWN, PlanningError
from apprentice.systems.task.task_model import (
    CLEAN,
    DROP_CUP,
    DROP_SPONGE,
    GET_CUP,
    GET_SPONGE,
    GO_HOME,
    GO_LEFT,
    GO_RIGHT,
)

SPOTS = {"home": "home", "left": "left_zone", "right": "right_zone"}
GO_SPOTS = {GO_HOME: "home", GO_LEFT: "left", GO_RIGHT: "right"}
GET_OBJECTS = {GET_SPONGE: "sponge", GET_CUP: "cup"}
DROP_OBJECTS = {DROP_SPONGE: "sponge", DROP_CUP: "cup"}
OBJECT_PLACES = {"sponge": ("home",), "cup": ("left", "right")}
APPROACH_GAP = 0.002
RELEASE_GAP = 0.003
STANDING_RADIUS = 0.05
PRESS_START = 0.005
"""How far (m) above the sponge's resting height the press begins."""
PRESS_SPEED = 0.02
"""How fast (m/s) the tip goes down while pressing."""
STROKE_LIFT = 0.06
"""Height (m) of the tip above the table when it enters and leaves the strokes."""


def wiping_strokes(xy, zone_size: float) -> list:
    """The sponge's path over a square zone centred at ``xy``: the (x, y) ends of strokes along
    y, back and forth, at most a sponge's width apart in x so that together they cover the
    zone (three strokes for an 18 cm zone), each running past the zone's edges."""
    sponge_x = SPONGE_SIZE[0]
    span_x = max(0.0, zone_size - sponge_x)
    rows = int(np.ceil(span_x / sponge_x - 1e-9)) + 1
    half_y = max(0.0, zone_size / 2 - 0.02)
    strokes = []
    for k, dx in enumerate(np.linspace(-span_x / 2, span_x / 2, rows)):
        ys = (-half_y, half_y) if k % 2 == 0 else (half_y, -half_y)
        strokes += [np.asarray(xy) + (dx, ys[0]), np.asarray(xy) + (dx, ys[1])]
    return strokes


def tip_poses(steps) -> list:
    """The tip poses a skill's straight-path steps go through, in order: a line's target, a
    press's deepest pose, a stroke's end at the press's depth (its height force-controlled
    above that)."""
    poses, depth = [], None
    for step in steps:
        if step.kind in ("line", "press"):
            poses.append(step.target)
            depth = step.target.translation()[2] if step.kind == "press" else depth
        elif step.kind == "stroke":
            poses.append(RigidTransform(R_TIP_DOWN, [*step.xy, depth]))
    return poses


@dataclasses.dataclass(frozen=True)
class Step:
    """One step of a skill (immutable: the executor's state shares them between copies).

    kinds: ``joints`` (follow ``trajectory``), ``line`` (the tip straight to ``target`` at
    ``speed``), ``stroke`` (to ``xy`` at the pressed height), ``press`` (down at ``PRESS_SPEED``
    until the sponge presses with ``force``, at most to ``target``'s height; ``force`` is then
    held through the strokes), ``suction`` (switch to ``on``),
    ``check_held`` (fail unless the cup holds ``name``); a ``press`` or ``stroke`` with a
    ``name`` fails as soon as the cup lets go of that object. Each waits ``settle`` s after it.
    ``cleanup`` steps run even after an earlier step failed (e.g. backing up)."""

    kind: str
    trajectory: PiecewisePolynomial | None = None
    target: RigidTransform | None = None
    xy: tuple | None = None
    speed: float = 0.0
    force: float = 0.0
    on: bool = False
    name: str = ""
    settle: float = 0.0
    cleanup: bool = False


class SkillPlanner:
    """Builds each action's steps (``config``: a BaxterStationConfig; ``planner``: an
    ArmPlanner; ``grasp_heights``: each object's grasp height)."""

    def __init__(self, config, planner, grasp_heights: dict):
        self.config = config
        self.planner = planner
        self.grasp_heights = dict(grasp_heights)

    def _xy(self, spot: str) -> np.ndarray:
        return np.asarray(getattr(self.config, SPOTS[spot]), dtype=float)

    def _pose(self, xy, height: float) -> RigidTransform:
        return RigidTransform(R_TIP_DOWN, [xy[0], xy[1], self.config.table_top_z + height])

    def _line(self, xy, height: float, settle: float = 0.15, cleanup: bool = False) -> Step:
        return Step(
            "line",
            target=self._pose(xy, height),
            speed=self.config.cartesian_speed,
            settle=settle,
            cleanup=cleanup,
        )

    def _back_up(self, spot: str) -> Step:
        return self._line(self._xy(spot), self.config.hover_height, cleanup=True)

    def plan_action(
        self, action: int, state, arm_q: np.ndarray, standing: dict, seed: int
    ) -> tuple:
        """``(steps, "")`` for ``action`` from the estimated ``state`` with the arm at
        ``arm_q`` and the objects not held at ``standing`` (``{name: X_WO}``), or ``((),
        reason)`` when it cannot be done. ``seed`` seeds OMPL (a ``go``)."""
        if state.is_final:
            return (), "the task is already done"
        try:
            if action in GO_SPOTS:
                return self.go(GO_SPOTS[action], state, arm_q, standing, seed)
            if action in GET_OBJECTS:
                planned = self.get(GET_OBJECTS[action], state, standing)
                return self._checked(planned, state, arm_q, standing)
            if action in DROP_OBJECTS:
                planned = self.drop(DROP_OBJECTS[action], state)
                return self._checked(planned, state, arm_q, standing)
            if action == CLEAN:
                return self._checked(self.clean(state), state, arm_q, standing)
        except PlanningError as error:
            return (), str(error)
        raise ValueError(f"unknown action {action}; actions are 0..7")

    def _checked(self, planned: tuple, state, arm_q, standing: dict) -> tuple:
        """``planned`` (steps, reason), or no steps and the reason why its straight tip path
        would collide (``ArmPlanner.tip_path_failure``, with what is held and what stands)."""
        steps, reason = planned
        if reason:
            return planned
        self.planner.set_held_object(state.held if state.held != "free" else None)
        self.planner.set_obstacles(standing)
        reason = self.planner.tip_path_failure(arm_q, tip_poses(steps))
        return ((), reason) if reason else planned

    def go(self, target: str, state, arm_q, standing: dict, seed: int) -> tuple:
        if state.hand == target:
            return (), f"the hand is already at {target}"
        self.planner.set_held_object(state.held if state.held != "free" else None)
        self.planner.set_obstacles(standing)
        goal = self.planner.hover_q(SPOTS[target], self._xy(target))
        path = self.planner.plan(arm_q, goal, seed)
        return (Step("joints", trajectory=self.planner.time_parameterize(path), settle=0.25),), ""

    def get(self, name: str, state, standing: dict) -> tuple:
        if state.held != "free":
            return (), f"the suction cup already holds the {state.held}"
        xy = self._xy(state.hand)
        tops = [
            self.grasp_heights[n]
            for n, X in standing.items()
            if np.linalg.norm(X.translation()[:2] - xy) < STANDING_RADIUS
        ]
        height = max(tops) if tops else self.grasp_heights[name]
        return (
            self._line(xy, height + APPROACH_GAP),
            Step("suction", on=True, settle=0.15),
            Step("check_held", name=name),
            self._back_up(state.hand),
        ), ""

    def drop(self, name: str, state) -> tuple:
        if state.held != name:
            return (), f"not holding the {name}"
        if state.hand not in OBJECT_PLACES[name]:
            return (), f"the {name} is not put down at {state.hand}"
        return (
            self._line(self._xy(state.hand), self.grasp_heights[name] + RELEASE_GAP),
            Step("suction", on=False, settle=0.2),
            self._back_up(state.hand),
        ), ""

    def clean(self, state) -> tuple:
        if state.held != "sponge" or state.hand not in ("left", "right"):
            return (), "cleaning needs the sponge over a zone"
        if state.cup == state.hand:
            return (), f"the cup stands on the {state.hand} zone"
        strokes = wiping_strokes(self._xy(state.hand), self.config.zone_size)
        resting = self.grasp_heights["sponge"]
        steps = [
            self._line(strokes[0], STROKE_LIFT, settle=0.0),
            self._line(strokes[0], resting + PRESS_START, settle=0.05),
            Step(
                "press",
                target=self._pose(strokes[0], resting - self.config.press_depth),
                force=self.config.press_force,
                name="sponge",
            ),
        ]
        steps += [
            Step(
                "stroke",
                xy=tuple(p),
                speed=self.config.cartesian_speed,
                force=self.config.press_force,
                name="sponge",
            )
            for p in strokes[1:]
        ]
        steps += [
            self._line(strokes[-1], STROKE_LIFT, settle=0.0, cleanup=True),
            self._back_up(state.hand),
        ]
        return tuple(steps), ""


def effect_failure(action: int, before, scene, config) -> str:
    """Why ``action``, begun in the estimated state ``before`` and ended with the scene read as
    ``scene`` (a ``SceneReading``), did not have its effect; "" when it did. ``config``: the
    station config (the spots, the clean share)."""
    if action in GO_SPOTS:
        target = GO_SPOTS[action]
        if scene.state.hand != target:
            return f"the hand did not reach {target} (it is at {scene.state.hand})"
        if before.held != "free" and scene.held != before.held:
            return f"the {before.held} left the suction cup on the way to {target}"
        return ""
    if action in GET_OBJECTS:
        name = GET_OBJECTS[action]
        if scene.held != name:
            return f"the suction cup did not lift the {name}"
        return ""
    if action in DROP_OBJECTS:
        name = DROP_OBJECTS[action]
        if scene.held != "free":
            return f"the suction cup still holds the {scene.held}"
        if not scene.resting[name]:
            return f"the {name} does not stand still and upright on the table"
        spot = np.asarray(getattr(config, SPOTS[before.hand]), dtype=float)
        off = float(np.linalg.norm(np.asarray(scene.xy[name]) - spot))
        if off > STANDING_RADIUS:
            return f"the {name} landed {100 * off:.0f} cm from the {before.hand} spot"
        return ""
    if action == CLEAN:
        if scene.held != "sponge":
            return "the sponge left the suction cup while cleaning"
        share = scene.wiped[0 if before.hand == "left" else 1]
        if share < config.clean_fraction:
            return (
                f"the {before.hand} zone is {100 * share:.0f} % wiped, short of "
                f"baxter.clean_fraction ({100 * config.clean_fraction:.0f} %)"
            )
        return ""
    return ""
