"""Make docs/baxter_meshcat.png: the Baxter station in Meshcat, cleaning the right zone.

Runs the first actions of the optimal plan (get sponge, go right) and most of a ``clean`` on the
station, so that the picture shows the sponge pressed on the half-wiped zone, the face on the
display watching it and the status line saying "clean"; saves the Meshcat scene as a
self-contained page and photographs it with headless Chromium (``apt-get install -y
chromium``), from the robot's front right so that the face and the table are both in view.

    python docs/make_baxter_screenshot.py [--html docs/baxter_meshcat.html]
"""

import argparse
import shutil
import subprocess
import sys
import tempfile
from pathlib import Path

import numpy as np
from pydrake.geometry import Meshcat

from apprentice.diagrams.baxter_driver import BaxterDriver
from apprentice.diagrams.baxter_recording import SPOTS_PATH
from apprentice.diagrams.baxter_station import MakeBaxterStation
from apprentice.diagrams.config import ExperimentConfig
from apprentice.systems.task.messages import ActionCommand
from apprentice.systems.task.task_model import ACTIONS, CLEAN, GET_SPONGE, GO_RIGHT

HERE = Path(__file__).resolve().parent
CAMERA_POSITION, CAMERA_TARGET, CAMERA_ZOOM = [1.9, -1.75, 0.75], [0.32, -0.3, 0.12], 2.1
"""In front of the robot and to its right (base frame, m), looking at the robot and the table."""
CLEAN_SHARE = 0.6
"""How much of the ``clean`` (by simulated time) has run when the picture is taken."""
CHROMIUM_FLAGS = [
    "--headless",
    "--no-sandbox",
    "--disable-gpu",
    "--disable-quic",
    "--no-first-run",
    "--disable-background-networking",
    "--disable-component-update",
    "--disable-sync",
    "--hide-scrollbars",
    "--window-size=1280,800",
    "--virtual-time-budget=8000",
]


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--html", default=None, help="also keep the page here")
    parser.add_argument("--png", default=str(HERE / "baxter_meshcat.png"))
    args = parser.parse_args()
    browser = shutil.which("chromium") or shutil.which("chromium-browser")
    if browser is None:
        print("chromium not found: apt-get install -y chromium", file=sys.stderr)
        return 1
    meshcat = Meshcat()
    driver = BaxterDriver(MakeBaxterStation(ExperimentConfig().baxter, meshcat))
    for action in (GET_SPONGE, GO_RIGHT, CLEAN):
        snapshot = driver.snapshot()
        began = driver.time
        if not driver.execute(action):
            print(
                f"{ACTIONS[action]} failed ({driver.last_failure}): the scene would not be "
                "the one the picture shows",
                file=sys.stderr,
            )
            return 1
    # Back to the clean's start, and on through most of it: the arm at work.
    duration = driver.time - began
    driver.restore(snapshot)
    driver.station.GetInputPort("command").FixValue(
        driver.context, ActionCommand(action=np.array([CLEAN]), sequence=np.array([1000]))
    )
    driver.advance_to(began + CLEAN_SHARE * duration)
    driver.station.ForcedPublish(driver.context)
    # The zones' and home's labels stand facing the station's own camera behind the robot;
    # from the front they read mirrored: hidden here (the zones' patches stay).
    meshcat.SetProperty(f"{SPOTS_PATH}/labels", "visible", False)
    meshcat.SetCameraPose(CAMERA_POSITION, CAMERA_TARGET)
    meshcat.SetProperty("/Cameras/default/rotated/<object>", "zoom", CAMERA_ZOOM)
    meshcat.SetProperty("/Grid", "visible", False)
    meshcat.SetProperty("/Axes", "visible", False)
    with tempfile.TemporaryDirectory() as tmp:
        page = Path(args.html) if args.html else Path(tmp) / "baxter.html"
        page.write_text(meshcat.StaticHtml())
        subprocess.run(
            [
                browser,
                *CHROMIUM_FLAGS,
                f"--user-data-dir={tmp}/profile",
                f"--screenshot={Path(args.png).resolve()}",
                page.resolve().as_uri(),
            ],
            check=True,
            capture_output=True,
            timeout=120,
        )
    print(f"screenshot: {args.png}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
