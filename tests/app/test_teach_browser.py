"""A scripted person teaches through the teaching page in a real headless Chromium: reads the
state on show, clicks (or presses the shortcut of) the optimal action 1.5-4.5 s later."""

import csv
import os
import subprocess
import sys
import time

import numpy as np
import pytest

from apprentice.browser import HeadlessChromium, browser_available
from apprentice.systems.learning.advice_channels import ACTION_KEYS
from apprentice.systems.learning.teaching_page import element_id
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


def by_id(name: str) -> str:
    return f"//*[@id='{name}']"


def next_decision(browser, after: int, timeout: float = 60.0) -> tuple[int, int]:
    """(id, state) of the first decision the page shows waiting for advice after ``after``."""
    deadline = time.monotonic() + timeout
    while time.monotonic() < deadline:
        shown = browser.text(by_id("decision"))
        if shown.startswith("decision ") and browser.text(by_id("phase")) == "waiting for advice":
            decision = int(shown.split()[1])
            if decision > after:
                return decision, DESCRIBED[browser.text(by_id("state"))]
        time.sleep(0.05)
    raise AssertionError("the page showed no new decision waiting for advice")


def test_a_person_reading_the_page_teaches_with_human_reaction_times(tmp_path):
    out = tmp_path / "out"
    teach = subprocess.Popen(
        [sys.executable, "-m", "apprentice.cli", "teach", "--channels", "buttons"]
        + ["--episodes", "1", "--out", str(out)],
        stdout=subprocess.PIPE,
        stderr=open(tmp_path / "stderr.txt", "w"),
        text=True,
        bufsize=1,
        env=dict(os.environ, PYTHONUNBUFFERED="1"),
    )
    rng = np.random.default_rng(18)
    try:
        lines = iter(teach.stdout)
        url = next(line for line in lines if "Teaching page" in line).split(": ", 1)[1].strip()
        time.sleep(1.0)
        # The robot waits for its teacher: the session has not started before the page opens.
        assert (out / "events.csv").read_text() == "at,event,detail\n"
        advised = {}
        with HeadlessChromium() as browser:
            browser.open(url)
            assert all(browser.displayed(by_id(element_id(name))) for name in ACTIONS)
            decision = 0
            for press in (False, False, False, True):
                decision, state = next_decision(browser, decision)
                countdown = browser.text(by_id("countdown"))
                assert countdown.endswith("s to advise") and float(countdown.split()[0]) <= 5.0
                # The reaction time counts from when the state was shown: the countdown says
                # how long ago that was (this browser's own delays are not the person's).
                shown_ago = 5.0 - float(countdown.split()[0])
                time.sleep(max(rng.uniform(1.5, 4.5) - shown_ago, 0.0))
                action = ACTIONS[int(np.flatnonzero(OPTIMAL_ACTIONS[state])[0])]
                if press:
                    browser.press_key(KEYS[ACTION_KEYS[action]])
                else:
                    browser.click(by_id(element_id(action)))
                advised[decision] = action
            next_decision(browser, decision)
            shown_fates = browser.text(by_id("advice"))
            browser.screenshot(tmp_path / "page.png")
            browser.click(by_id(element_id("stop")))
            rest = "".join(lines)
        assert teach.wait(timeout=60) == 0, (tmp_path / "stderr.txt").read_text()
    finally:
        if teach.poll() is None:
            teach.kill()
    assert "(stopped)" in rest
    with open(out / "advice.csv", newline="") as handle:
        advice = list(csv.DictReader(handle))
    assert [int(row["for_decision"]) for row in advice] == list(advised)
    assert all(row["applied_to"] == row["for_decision"] for row in advice)
    assert [row["fate"] for row in advice] == ["followed"] * 4
    assert [row["channel"] for row in advice] == ["button"] * 3 + ["key"]
    assert [row["understood"] for row in advice] == list(advised.values())
    assert all(1.4 <= float(row["reaction_time"]) <= 5.0 for row in advice)
    for row in advice:  # every fate is on the page
        assert f"advice {row['advice']} [{row['channel']}]" in shown_fates
        assert f"followed at decision {row['applied_to']}" in shown_fates
    with open(out / "events.csv", newline="") as handle:
        events = [row["event"] for row in csv.DictReader(handle)]
    assert events[:2] == ["page_connected", "start"]
    assert (tmp_path / "page.png").stat().st_size > 20_000
