"""The Baxter station in Meshcat: the view, the visualizer, and the recording of a whole run.

One MeshcatVisualizer in the station Diagram draws the robot and the objects, the
``DirtWiper`` draws the dirt; both on the one clock of the one Simulator, so a recording
started before the run covers all of it (every action, every RESET).
"""

from pathlib import Path

from pydrake.geometry import MeshcatVisualizer, MeshcatVisualizerParams, Role

from apprentice.systems.atomic_file import write_atomically
from apprentice.systems.errors import ApprenticeError

CAMERA_POSITION, CAMERA_TARGET, CAMERA_ZOOM = [1.75, -1.55, 0.55], [0.5, -0.45, -0.12], 1.3


def AddBaxterVisualizer(builder, scene_graph, meshcat):
    """Frame the view on the robot and the table, add the visualizer; return it."""
    meshcat.SetCameraPose(CAMERA_POSITION, CAMERA_TARGET)
    meshcat.SetProperty("/Cameras/default/rotated/<object>", "zoom", CAMERA_ZOOM)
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
