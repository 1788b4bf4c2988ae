"""A scripted person clicks the teaching page's buttons in a real headless Chromium."""

import csv
import os
import subprocess
import sys

import numpy as np
import pytest

from apprentice.browser import HeadlessChromium, browser_available
from apprentice.systems.learning.advice_channels import ACTION_KEYS, button_label
from apprentice.systems.task.task_model import ACTIONS, OPTIMAL_ACTIONS, STATES

DESCRIBED = {state.describe(): code for code, state in enumerate(STATES)}
KEYS = {
    "KeyS": "s",
    "KeyC": "c",
    "KeyD": "d",
    "KeyF": "f",
    "KeyW": "w",
    "ArrowDown": "\ue015",
    "ArrowLeft": "\ue012",
    "ArrowRight": "\ue014",
}
"""WebDriver key values of the shortcuts (arrow keys are WebDriver's private-use code points)."""

pytestmark = [
    pytest.mark.slow,
    pytest.mark.skipif(
        not browser_available(), reason="needs Debian's chromium and chromium-driver"
    ),
]


def button(label: str) -> str:
    return f"//li[contains(@class,'function')][.//span[normalize-space()='{label}']]"


def next_waiting_state(lines) -> int:
    for line in lines:
        if "| waiting" in line:
            return DESCRIBED[line.split(": ", 1)[1].split(" | waiting")[0]]
    raise AssertionError("apprentice teach ended before waiting for advice")


def test_clicks_and_shortcuts_in_the_page_reach_the_learner(tmp_path):
    out = tmp_path / "out"
    teach = subprocess.Popen(
        [
            sys.executable,
            "-m",
            "apprentice.cli",
            "teach",
            "--channels",
            "buttons",
            "--pace",
            "120",
            "--episodes",
            "1",
            "--out",
            str(out),
        ],
        stdout=subprocess.PIPE,
        stderr=open(tmp_path / "stderr.txt", "w"),
        text=True,
        bufsize=1,
        env=dict(os.environ, PYTHONUNBUFFERED="1"),
    )
    try:
        lines = iter(teach.stdout)
        url = next(line for line in lines if "teaching page" in line).split(": ", 1)[1].strip()
        advised = []
        with HeadlessChromium() as browser:
            browser.open(url)
            browser.click(
                "//div[contains(@class,'close-button')][normalize-space()='Open Controls']"
            )
            state = next_waiting_state(lines)
            action = ACTIONS[int(np.flatnonzero(OPTIMAL_ACTIONS[state])[0])]
            browser.click(button(button_label(action)))
            advised.append(action)
            state = next_waiting_state(lines)
            action = ACTIONS[int(np.flatnonzero(OPTIMAL_ACTIONS[state])[0])]
            browser.press_key(KEYS[ACTION_KEYS[action]])
            advised.append(action)
            next_waiting_state(lines)
            browser.screenshot(tmp_path / "page.png")
            browser.click(button(button_label("stop")))
            rest = "".join(lines)
        assert teach.wait(timeout=60) == 0, (tmp_path / "stderr.txt").read_text()
    finally:
        if teach.poll() is None:
            teach.kill()
    assert "(stopped)" in rest
    with open(out / "advice.csv", newline="") as handle:
        advice = list(csv.DictReader(handle))
    assert [row["understood"] for row in advice] == advised
    assert all(row["channel"] == "buttons" and row["followed"] == "yes" for row in advice)
    assert [row["said"] for row in advice] == [f"clicked {action}" for action in advised]
    assert (tmp_path / "page.png").stat().st_size > 20_000
