"""Make docs/teach_meshcat.png: the teaching page of ``apprentice teach`` in headless Chromium.

Starts ``apprentice teach`` (symbolic robot, the buttons channel), opens its teaching page in
headless Chromium (Debian's chromium and chromium-driver), clicks the optimal action's button at
the first decisions as a person would, photographs the page while the robot waits for the next
advice, and clicks stop.

    python docs/make_teach_screenshot.py [--clicks 6] [--png docs/teach_meshcat.png]
"""

import argparse
import os
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

from apprentice.browser import HeadlessChromium
from apprentice.systems.learning.teaching_page import element_id
from apprentice.systems.task.task_model import ACTIONS, OPTIMAL_ACTIONS, STATES

HERE = Path(__file__).resolve().parent
DESCRIBED = {state.describe(): code for code, state in enumerate(STATES)}


def next_waiting_state(lines) -> int:
    for line in lines:
        print(line, end="")
        if "| waiting" in line:
            return DESCRIBED[line.split(": ", 1)[1].split(" | waiting")[0]]
    raise RuntimeError("apprentice teach ended before waiting for advice")


def button(name: str) -> str:
    return f"//*[@id='{element_id(name)}']"


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument(
        "--clicks",
        type=int,
        default=6,
        help="decisions advised before the "
        "picture (default 6: the right zone is clean, the cup comes next)",
    )
    parser.add_argument("--png", default=str(HERE / "teach_meshcat.png"))
    args = parser.parse_args()
    with tempfile.TemporaryDirectory() as tmp:
        teach = subprocess.Popen(
            [
                sys.executable,
                "-m",
                "apprentice.cli",
                "teach",
                "--channels",
                "buttons",
                "--pace",
                "300",
                "--episodes",
                "1",
                "--seed",
                "1",
                "--out",
                f"{tmp}/out",
            ],
            stdout=subprocess.PIPE,
            text=True,
            bufsize=1,
            env=dict(os.environ, PYTHONUNBUFFERED="1"),
        )
        try:
            lines = iter(teach.stdout)
            url = next(line for line in lines if "Teaching page" in line).split(": ", 1)[1]
            with HeadlessChromium(width=1280, height=800) as browser:
                browser.open(url.strip())
                for _ in range(args.clicks):
                    state = next_waiting_state(lines)
                    action = ACTIONS[int(np.flatnonzero(OPTIMAL_ACTIONS[state])[0])]
                    time.sleep(1.0)  # as a person would: read the state, then click
                    browser.click(button(action))
                next_waiting_state(lines)
                time.sleep(1.0)  # let the page draw the last update
                browser.screenshot(args.png)
                browser.click(button("stop"))
            teach.wait(timeout=60)
        finally:
            if teach.poll() is None:
                teach.kill()
    print(f"screenshot: {args.png}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
