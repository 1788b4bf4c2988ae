"""The face on the Baxter's display: the status line says what the executor does, the pupils
turn towards the suction tip, and a station with a Meshcat draws it."""

import numpy as np
import pytest
from pydrake.geometry import Meshcat

from apprentice.diagrams.baxter_station import MakeBaxterStation
from apprentice.diagrams.config import ExperimentConfig
from apprentice.systems.baxter.baxter_face import PATH, PUPIL_TRAVEL, face_label, pupil_offset
from apprentice.systems.task.task_model import CLEAN, GO_LEFT


def test_the_status_line_names_the_action_in_progress_and_a_failure():
    assert face_label(-1, False, False) == "ready"
    assert face_label(CLEAN, True, False) == "clean"
    assert face_label(CLEAN, False, False) == "ready"
    assert face_label(GO_LEFT, False, True) == "failed: go left"
    assert face_label(GO_LEFT, True, True) == "go left"  # a new action is under way


@pytest.mark.parametrize(
    "target, direction",
    [
        ([0.0, -0.5, 0.3], [0.0, -1.0]),  # straight below the eye on the screen
        ([0.4, 0.0, 0.1], [1.0, 0.0]),  # to the display's +x (the robot's left)
    ],
)
def test_the_pupils_look_towards_the_target(target, direction):
    offset = pupil_offset(np.zeros(3), np.array(target))
    assert np.linalg.norm(offset) == pytest.approx(PUPIL_TRAVEL)
    np.testing.assert_allclose(offset / np.linalg.norm(offset), direction, atol=1e-9)
    ahead = pupil_offset(np.zeros(3), np.array([0.0, 0.0, 1.0]))
    np.testing.assert_allclose(ahead, [0.0, 0.0], atol=1e-12)  # straight ahead: centred


def test_a_station_with_a_meshcat_draws_the_face():
    meshcat = Meshcat()
    station = MakeBaxterStation(ExperimentConfig().baxter, meshcat)
    context = station.CreateDefaultContext()
    station.ForcedPublish(context)
    for part in ("left_eye", "right_pupil", "left_brow", "strip/0"):
        assert meshcat.HasPath(f"{PATH}/{part}")
