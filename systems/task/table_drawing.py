"""``TableDrawing``: the symbolic robot's table drawn in Meshcat, redrawn after every action.

The symbolic robot has no geometry, so this is a diagram of its state, not a simulation: the
table with its two zones (left at +y, right at -y, as seen from the robot standing at -x) and
the home spot near the robot where the sponge is kept; dirt on each zone until it is cleaned;
the sponge and the cup where they are (under the hand when held); the hand above its spot.
The camera looks from behind the robot, so the left zone is on the left of the page.

A periodic publish (after the robot has executed) redraws the scene when the observation's step
has changed. FINAL says nothing about the hand and the objects; they stay where the last state
had them (the last action was ``clean``, which moves nothing) and both zones show clean.
"""

from __future__ import annotations

import numpy as np
from pydrake.common.value import AbstractValue
from pydrake.geometry import Box, Cylinder, Rgba, Sphere
from pydrake.math import RigidTransform, RollPitchYaw
from pydrake.systems.framework import LeafSystem

from apprentice.systems.task.meshcat_text import TextPanel
from apprentice.systems.task.messages import Observation
from apprentice.systems.task.task_model import START, STATES, TaskState

ROOT = "/table_drawing"
SPOTS = {
    "home": np.array([-0.30, 0.0]),
    "left": np.array([0.10, 0.40]),
    "right": np.array([0.10, -0.40]),
}
"""Where each hand position is on the table top (x, y in metres; the robot stands at -x)."""
TABLE_SIZE = (1.0, 1.4, 0.04)
ZONE_SIZE = (0.5, 0.45)
HAND_HEIGHT = 0.20
HELD_HEIGHT = 0.135
DIRT_SPOTS = np.array(
    [[-0.12, -0.10], [0.05, 0.12], [0.14, -0.05], [-0.04, 0.02], [0.10, 0.16], [-0.15, 0.13]]
)
"""Dirt patches, relative to a zone's centre."""
CUP_OFFSET = np.array([0.16, 0.0])
"""The cup stands at the back of its zone."""

WOOD = Rgba(0.72, 0.55, 0.36, 1.0)
ZONE = Rgba(0.88, 0.88, 0.84, 1.0)
DIRT = Rgba(0.36, 0.24, 0.12, 1.0)
SPONGE = Rgba(0.98, 0.85, 0.15, 1.0)
CUP = Rgba(0.20, 0.45, 0.85, 1.0)
HAND = Rgba(0.35, 0.35, 0.38, 1.0)


def _at(xy, z: float) -> RigidTransform:
    return RigidTransform([float(xy[0]), float(xy[1]), z])


class TableScene:
    """The Meshcat objects of the drawing; ``Draw(state)`` moves them to a task state."""

    def __init__(self, meshcat):
        self._meshcat = meshcat
        self.drawn: TaskState | None = None
        meshcat.Delete(ROOT)
        length, width, thickness = TABLE_SIZE
        meshcat.SetObject(f"{ROOT}/table", Box(length, width, thickness), WOOD)
        meshcat.SetTransform(f"{ROOT}/table", RigidTransform([0, 0, -thickness / 2]))
        flat = RollPitchYaw(0, np.pi / 2, 0)
        for side in ("left", "right"):
            meshcat.SetObject(f"{ROOT}/zones/{side}", Box(*ZONE_SIZE, 0.004), ZONE)
            meshcat.SetTransform(f"{ROOT}/zones/{side}", _at(SPOTS[side], 0.002))
            for index, offset in enumerate(DIRT_SPOTS):
                path = f"{ROOT}/dirt/{side}/{index}"
                meshcat.SetObject(path, Cylinder(0.035 + 0.01 * (index % 3), 0.004), DIRT)
                meshcat.SetTransform(path, _at(SPOTS[side] + offset, 0.005))
        meshcat.SetObject(f"{ROOT}/home_spot", Box(0.18, 0.18, 0.003), ZONE)
        meshcat.SetTransform(f"{ROOT}/home_spot", _at(SPOTS["home"], 0.0015))
        self._labels = []
        for name, xy, text in (
            ("left", SPOTS["left"] + [-0.31, 0], "left zone"),
            ("right", SPOTS["right"] + [-0.31, 0], "right zone"),
            ("home", SPOTS["home"] + [-0.14, 0], "home"),
        ):
            label = TextPanel(
                meshcat,
                f"{ROOT}/labels/{name}",
                RigidTransform(flat, [xy[0], xy[1], 0.003]),
                0.30,
                0.07,
                22,
            )
            label.SetText([text])
            self._labels.append(label)
        meshcat.SetObject(f"{ROOT}/sponge", Box(0.12, 0.08, 0.04), SPONGE)
        meshcat.SetObject(f"{ROOT}/cup", Cylinder(0.045, 0.11), CUP)
        meshcat.SetObject(f"{ROOT}/hand/wrist", Cylinder(0.03, 0.20), HAND)
        meshcat.SetTransform(f"{ROOT}/hand/wrist", RigidTransform([0, 0, 0.10]))
        meshcat.SetObject(f"{ROOT}/hand/suction", Sphere(0.035), HAND)
        meshcat.SetProperty("/Grid", "visible", False)
        meshcat.SetProperty("/Axes", "visible", False)
        meshcat.SetCameraPose([-1.05, 0.0, 0.95], [0.25, 0.0, 0.12])

    def Draw(self, state: TaskState) -> None:
        """Show ``state`` (a FINAL state keeps the objects where they were, zones clean)."""
        if state.is_final:
            previous = self.drawn or STATES[START]
            state = TaskState(
                hand=previous.hand, held=previous.held, cup=previous.cup, table="both clean"
            )
        meshcat = self._meshcat
        hand = SPOTS[state.hand]
        meshcat.SetTransform(f"{ROOT}/hand", _at(hand, HAND_HEIGHT))
        sponge = _at(hand, HELD_HEIGHT) if state.held == "sponge" else _at(SPOTS["home"], 0.02)
        meshcat.SetTransform(f"{ROOT}/sponge", sponge)
        cup = (
            _at(hand, HELD_HEIGHT - 0.02)
            if state.held == "cup"
            else _at(SPOTS[state.cup] + CUP_OFFSET, 0.055)
        )
        meshcat.SetTransform(f"{ROOT}/cup", cup)
        for side in ("left", "right"):
            clean = state.table in (f"{side} clean", "both clean")
            meshcat.SetProperty(f"{ROOT}/dirt/{side}", "visible", not clean)
        self.drawn = state


class TableDrawing(LeafSystem):
    """Input "observation" (run 0 is drawn); redraws at ``offset`` of every ``period``."""

    def __init__(self, meshcat, period: float, offset: float):
        super().__init__()
        self.scene = TableScene(meshcat)
        self.scene.Draw(STATES[START])
        self._drawn_step = -1
        self._observation = self.DeclareAbstractInputPort(
            "observation", AbstractValue.Make(Observation.initial(1, START))
        )
        self.DeclarePeriodicPublishEvent(period, offset, self._draw)

    def _draw(self, context) -> None:
        observation = self._observation.Eval(context)
        step = int(observation.step[0])
        if step == self._drawn_step:
            return
        self._drawn_step = step
        self.scene.Draw(STATES[int(observation.state[0])])
