"""The Baxter view and the symbolic drawing agree: the robot's left is on the viewer's left in
both, the Baxter's zones and home carry labels, and each zone has a patch of its own that stays
when its dirt is wiped (the dirt cells are separate objects)."""

import numpy as np
from pydrake.geometry import Meshcat

from apprentice.diagrams.baxter_config import BaxterStationConfig
from apprentice.diagrams.baxter_recording import (
    CAMERA_POSITION,
    CAMERA_TARGET,
    SPOTS_PATH,
    DrawTableSpots,
)
from apprentice.systems.task.table_drawing import SPOTS, TableScene


def viewer_right(position, target) -> np.ndarray:
    """The direction (x, y) that points to the viewer's right on the page, for a camera at
    ``position`` looking at ``target`` with z up (Meshcat's camera)."""
    forward = np.asarray(target, float) - np.asarray(position, float)
    return np.cross(forward, [0.0, 0.0, 1.0])[:2]


class CameraSpy:
    """Stands in for Meshcat: keeps the camera pose set, swallows every other call."""

    def SetCameraPose(self, position, target):
        self.pose = (position, target)

    def __getattr__(self, name):
        return lambda *args, **kwargs: None


def test_the_robots_left_is_on_the_viewers_left_in_both_views():
    spy = CameraSpy()
    TableScene(spy)
    drawing_right = viewer_right(*spy.pose)
    # The drawing's left zone lies to the viewer's left of its right zone ...
    assert (SPOTS["left"] - SPOTS["right"]) @ drawing_right < 0
    # ... and so does the Baxter station's, seen from the Baxter camera.
    config = BaxterStationConfig()
    baxter_right = viewer_right(CAMERA_POSITION, CAMERA_TARGET)
    left, right = np.asarray(config.left_zone), np.asarray(config.right_zone)
    assert (left - right) @ baxter_right < 0
    # The robot's own +y (its left) points to the viewer's left in both.
    assert np.array([0.0, 1.0]) @ drawing_right < 0
    assert np.array([0.0, 1.0]) @ baxter_right < 0


def test_the_baxter_zones_and_home_are_labelled_and_have_patches():
    meshcat = Meshcat()
    labels = DrawTableSpots(meshcat, BaxterStationConfig())
    assert [label.lines for label in labels] == [["left zone"], ["right zone"], ["home"]]
    for path in ("left_zone", "right_zone", "labels/left_zone", "labels/right_zone", "labels/home"):
        assert meshcat.HasPath(f"{SPOTS_PATH}/{path}"), path
