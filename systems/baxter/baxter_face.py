"""BaxterFace: the Baxter's display in Meshcat shows a face that watches the arm, and a status
line naming the action in progress.

Rethink's Baxter shows a pair of cartoon eyes on its head's screen; ours are drawn in Meshcat on
the model's ``display`` frame (models/baxter/baxter.urdf: Rethink's 218 mm x 160 mm display):
two white eyes whose pupils turn towards the suction tip, and brows that tilt into a frown while
the last action failed. Below them a text strip reads the action the executor carries out
("clean", "go right", ...), "ready" while it waits, or "failed: <action>". Everything is set
with ``time_in_recording``, so a Meshcat recording replays the face with the arm: the pupils are
poses, the strip's labels are panels made once and shown or hidden.

The face only draws; it is in the station Diagram when the station has a Meshcat.
"""

from __future__ import annotations

import numpy as np
from pydrake.geometry import Box, Cylinder, Rgba
from pydrake.math import RigidTransform, RotationMatrix
from pydrake.systems.framework import LeafSystem

from apprentice.systems.task.meshcat_text import TextPanel
from apprentice.systems.task.task_model import ACTIONS

PATH = "/baxter_face"
PERIOD = 0.05
"""How often (s) the face redraws (the pupils follow the arm at 20 frames a second)."""
DISPLAY_TILT = 0.2617993878
"""The display box's tilt (rad) about its frame's x axis (Rethink's ``display`` visual)."""
EYE_RADIUS, PUPIL_RADIUS, PUPIL_TRAVEL = 0.026, 0.011, 0.013
"""The eyes' and pupils' radii and how far (m) a pupil moves from the eye's centre."""
EYES_X, EYES_Y = 0.048, 0.018
"""The eyes' centres on the display (m): at +-x (the robot's left is +x) and y up."""
STRIP_SIZE, STRIP_Y, STRIP_FONT = (0.19, 0.036), -0.052, 21
"""The status strip's (width, height), its centre's height on the display (m), its font."""
WHITE = Rgba(0.96, 0.96, 0.94, 1.0)
INK = Rgba(0.05, 0.05, 0.06, 1.0)


R_BP = RotationMatrix(np.array([[0.0, -1.0, 0.0], [0.0, 0.0, 1.0], [-1.0, 0.0, 0.0]]))
"""A text panel (read from its -x, top at +z) lying on the display, read from the front."""


def face_label(action: int, busy: bool, failed: bool) -> str:
    """What the status strip says: the action in progress, "failed: <action>" after a failed
    action, "ready" otherwise (``action``: the executor's latest, -1 before any)."""
    if not 0 <= action < len(ACTIONS):
        return "ready"
    if busy:
        return ACTIONS[action]
    return f"failed: {ACTIONS[action]}" if failed else "ready"


def pupil_offset(eye_B: np.ndarray, target_B: np.ndarray) -> np.ndarray:
    """The pupil's (x, y) offset from the centre of the eye at ``eye_B`` looking at
    ``target_B`` (both in the display's frame, z out of the screen): along the target's
    direction on the screen, at most ``PUPIL_TRAVEL``, all of it once the target lies 30 deg
    or more off the screen's normal."""
    direction = target_B - eye_B
    norm = float(np.linalg.norm(direction))
    if norm < 1e-9:
        return np.zeros(2)
    sideways = direction[:2] / norm
    return PUPIL_TRAVEL * sideways / max(float(np.linalg.norm(sideways)), 0.5)


class BaxterFace(LeafSystem):
    """Inputs ``plant_state`` (the plant's state) and ``activity`` (the executor's: latest
    action, busy, failed); draws the face at ``PATH`` in ``meshcat`` every ``PERIOD``.
    ``X_WD``: the display frame's pose; ``tip_body``: the suction tip's body."""

    def __init__(self, meshcat, plant, tip_body, X_WD: RigidTransform):
        super().__init__()
        self._meshcat = meshcat
        self._plant = plant
        self._scratch = plant.CreateDefaultContext()
        self._tip = tip_body
        self._X_WB = X_WD @ RigidTransform(RotationMatrix.MakeXRotation(DISPLAY_TILT))
        self._state_in = self.DeclareVectorInputPort("plant_state", plant.num_multibody_states())
        self._activity = self.DeclareVectorInputPort("activity", 3)
        self._labels = ["ready"] + list(ACTIONS) + [f"failed: {name}" for name in ACTIONS]
        self._shown: str | None = None
        self._draw_still_parts()
        self.DeclarePeriodicPublishEvent(PERIOD, 0.0, self._draw)
        self.DeclareInitializationPublishEvent(self._draw)

    def _eyes(self) -> list[tuple[str, np.ndarray]]:
        return [
            (side, np.array([x, EYES_Y, 0.0])) for side, x in (("left", EYES_X), ("right", -EYES_X))
        ]

    def _draw_still_parts(self) -> None:
        m = self._meshcat
        m.Delete(PATH)
        m.SetTransform(PATH, self._X_WB)
        for side, centre in self._eyes():
            m.SetObject(f"{PATH}/{side}_eye", Cylinder(EYE_RADIUS, 0.002), WHITE)
            m.SetTransform(f"{PATH}/{side}_eye", RigidTransform(centre + [0, 0, 0.002]))
            m.SetObject(f"{PATH}/{side}_pupil", Cylinder(PUPIL_RADIUS, 0.002), INK)
            m.SetObject(f"{PATH}/{side}_brow", Box(0.042, 0.006, 0.002), WHITE)
        for index, label in enumerate(self._labels):
            panel = TextPanel(
                m,
                f"{PATH}/strip/{index}",
                RigidTransform(R_BP, [0.0, STRIP_Y, 0.003]),
                *STRIP_SIZE,
                STRIP_FONT,
            )
            panel.SetText([f" {label}"])
            m.SetProperty(f"{PATH}/strip/{index}", "visible", False)

    def _draw(self, context) -> None:
        time = context.get_time()
        action, busy, failed = self._activity.Eval(context)
        label = face_label(int(action), bool(busy), bool(failed))
        self._plant.SetPositionsAndVelocities(self._scratch, self._state_in.Eval(context))
        tip_W = self._plant.EvalBodyPoseInWorld(self._scratch, self._tip).translation()
        tip_B = self._X_WB.inverse().multiply(tip_W)
        frown = 0.35 if label.startswith("failed") else 0.0
        for side, centre in self._eyes():
            offset = pupil_offset(centre, tip_B)
            self._meshcat.SetTransform(
                f"{PATH}/{side}_pupil",
                RigidTransform([centre[0] + offset[0], centre[1] + offset[1], 0.004]),
                time_in_recording=time,
            )
            # A frown: each brow's inner end lower than its outer end.
            tilt = frown if side == "left" else -frown
            self._meshcat.SetTransform(
                f"{PATH}/{side}_brow",
                RigidTransform(
                    RotationMatrix.MakeZRotation(tilt),
                    [centre[0], centre[1] + EYE_RADIUS + 0.012, 0.003],
                ),
                time_in_recording=time,
            )
        if label != self._shown:  # every panel, so that a recording begun since has them all
            for index, name in enumerate(self._labels):
                self._meshcat.SetProperty(
                    f"{PATH}/strip/{index}", "visible", name == label, time_in_recording=time
                )
            self._shown = label


def AddBaxterFace(builder, plant, tip_body, state_port, activity_port, meshcat) -> BaxterFace:
    """Add the face to ``builder`` reading ``state_port`` (the plant's state) and
    ``activity_port`` (the executor's ``activity``), drawn on the plant's ``display`` frame."""
    X_WD = plant.GetFrameByName("display").CalcPoseInWorld(plant.CreateDefaultContext())
    face = builder.AddNamedSystem("baxter_face", BaxterFace(meshcat, plant, tip_body, X_WD))
    builder.Connect(state_port, face.GetInputPort("plant_state"))
    builder.Connect(activity_port, face.GetInputPort("activity"))
    return face
