"""``apprentice replay --robot baxter``: the Baxter station re-runs a recorded session's
actions, and the station's state at each decision shown is the one the records hold."""

import csv
import sys
from pathlib import Path

from apprentice.cli import main
from apprentice.recorded_session import load_session
from apprentice.session_replay import BaxterReplayScene, final_frames, play, timeline

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "app"))
from test_replay import animation_of, write_session  # noqa: E402


def first_decisions(folder: Path, count: int) -> Path:
    """Keep only the first ``count`` decisions of a session written by ``write_session``."""
    path = folder / "decisions.csv"
    rows = list(csv.DictReader(path.open()))[:count]
    with path.open("w", newline="") as file:
        writer = csv.DictWriter(file, fieldnames=list(rows[0]), lineterminator="\n")
        writer.writeheader()
        writer.writerows(rows)
    return folder


def test_the_station_reaches_every_recorded_state(tmp_path):
    from pydrake.geometry import Meshcat

    from apprentice.diagrams.config import ExperimentConfig

    folder = first_decisions(write_session(tmp_path / "session", episodes=1), 4)
    records = load_session(folder)
    frames = final_frames(records, timeline(records))
    scene = BaxterReplayScene(Meshcat(), frames, records, ExperimentConfig())
    play(scene, frames)
    assert scene.drawn == [d.state for d in records.decisions]
    assert scene.station_states == scene.drawn


def test_replay_baxter_writes_the_stations_recording(tmp_path, capsys):
    folder = first_decisions(write_session(tmp_path / "session", episodes=1), 3)
    page = tmp_path / "baxter.html"
    assert main(["replay", str(folder), "--robot", "baxter", "--html", str(page)]) == 0
    assert "on the baxter robot" in capsys.readouterr().out
    animation = animation_of(page.read_text())
    assert any(path.startswith("/drake/") for path in animation)  # the robot moves
    assert any(path.startswith("/replay/panel/") for path in animation)
