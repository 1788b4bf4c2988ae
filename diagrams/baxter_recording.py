"""The Baxter station in Meshcat: the view, the visualizer, and the recording of a whole run.

One MeshcatVisualizer in the station Diagram draws the robot and the objects, the
``DirtWiper`` draws the dirt; both on the one clock of the one Simulator, so a recording
started before the run covers all of it (every action, every RESET).

The view is the symbolic drawing's (``systems/task/table_drawing.py``): the camera stands
behind the robot and looks over its right shoulder at the table, so the robot's left (+y) is
on the viewer's left and the left zone is drawn left of the right zone, as in the drawing.
Each zone is a pale patch under its dirt (it stays when the dirt is wiped), and the zones and
the home spot carry text labels lying on the table top, read from the camera.
"""

from pathlib import Path

import numpy as np
from pydrake.geometry import Box, MeshcatVisualizer, MeshcatVisualizerParams, Rgba, Role
from pydrake.math import RigidTransform, RollPitchYaw

from apprentice.systems.atomic_file import write_atomically
from apprentice.systems.errors import ApprenticeError
from apprentice.systems.task.meshcat_text import TextPanel

CAMERA_POSITION, CAMERA_TARGET, CAMERA_ZOOM = [-0.05, -1.3, 1.4], [0.66, -0.44, -0.14], 2.0
"""Behind the robot and above its right shoulder (base frame, m), looking at the table."""
SPOTS_PATH = "/table_spots"
ZONE_COLOR = Rgba(0.90, 0.90, 0.86, 1.0)
LABEL_SIZE, LABEL_FONT = (0.17, 0.045), 18
"""A label's (width, height) in m and its font size."""


def DrawTableSpots(meshcat, config) -> list[TextPanel]:
    """Draw the zones' patches, and the labels of the zones and home standing on the table
    top facing the camera (home's and the left zone's behind them, the right zone's beside
    it), for the station of ``config`` (a BaxterStationConfig); return the label panels."""
    meshcat.Delete(SPOTS_PATH)
    top = config.table_top_z
    width, height = LABEL_SIZE
    labels = []
    beside = config.zone_size / 2 + width / 2 + 0.01
    behind = config.zone_size / 2 + height / 2 + 0.01
    for name, text, xy, offset in (
        # Behind the left zone (the arm at home hides the table beside it), beside the right.
        ("left_zone", "left zone", config.left_zone, (behind, 0.04)),
        ("right_zone", "right zone", config.right_zone, (0.0, -beside)),
        ("home", "home", config.home, (0.07, 0.0)),
    ):
        x, y = float(xy[0]), float(xy[1])
        if name != "home":
            path = f"{SPOTS_PATH}/{name}"
            meshcat.SetObject(path, Box(config.zone_size, config.zone_size, 0.0008), ZONE_COLOR)
            meshcat.SetTransform(path, RigidTransform([x, y, top + 0.0004]))
        p_WL = np.array([x + offset[0], y + offset[1], top + height / 2 + 0.002])
        to_camera = np.array(CAMERA_POSITION) - p_WL
        yaw = float(np.arctan2(-to_camera[1], -to_camera[0]))
        pitch = float(np.arctan2(to_camera[2], np.hypot(to_camera[0], to_camera[1])))
        label = TextPanel(
            meshcat,
            f"{SPOTS_PATH}/labels/{name}",
            RigidTransform(RollPitchYaw(0.0, pitch, yaw), p_WL),
            width,
            height,
            LABEL_FONT,
        )
        label.SetText([text])
        labels.append(label)
    return labels


def AddBaxterVisualizer(builder, scene_graph, meshcat, config):
    """Frame the view on the robot and the table, draw the zones and labels of ``config``
    (a BaxterStationConfig), add the visualizer; return it."""
    meshcat.SetCameraPose(CAMERA_POSITION, CAMERA_TARGET)
    meshcat.SetProperty("/Cameras/default/rotated/<object>", "zoom", CAMERA_ZOOM)
    DrawTableSpots(meshcat, config)
    return MeshcatVisualizer.AddToBuilder(
        builder,
        scene_graph,
        meshcat,
        MeshcatVisualizerParams(publish_period=1 / 30, role=Role.kIllustration),
    )


class RecordingError(ApprenticeError):
    """A recording was asked of a station that has no Meshcat."""


class Recording:
    """Start and save the Meshcat animation of a station (``visualizer`` may be None: the
    station was built without a Meshcat)."""

    def __init__(self, visualizer, meshcat, wiper):
        self._visualizer, self._meshcat, self._wiper = visualizer, meshcat, wiper

    def start(self) -> None:
        """Record what Meshcat shows from now on (robot, objects and dirt)."""
        if self._visualizer is not None:
            self._visualizer.StartRecording()
            self._wiper.redraw_on_next_publish()

    def save(self, path) -> None:
        """Write the Meshcat animation so far as a self-contained HTML page."""
        if self._visualizer is None:
            raise RecordingError(
                "the station was built without a Meshcat (meshcat=None): "
                "there is no recording to save; drop --no-viewer"
            )
        self._visualizer.StopRecording()
        self._visualizer.PublishRecording()
        write_atomically(Path(path), self._meshcat.StaticHtml())
