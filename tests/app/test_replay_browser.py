"""``apprentice replay DIR`` live: it waits for its page, plays the session in it, and leaves
the page on the session's end (headless Chromium, Debian's chromium and chromium-driver)."""

import os
import subprocess
import sys
import time

import pytest

from apprentice.browser import HeadlessChromium, browser_available

pytestmark = [
    pytest.mark.browser,
    pytest.mark.skipif(not browser_available(), reason="chromium and chromedriver are needed"),
]

sys.path.insert(0, os.path.dirname(__file__))
from test_replay import write_session  # noqa: E402


def test_a_live_replay_waits_for_its_page_and_plays_the_session(tmp_path):
    folder = write_session(tmp_path / "session")
    replay = subprocess.Popen(
        [sys.executable, "-m", "apprentice.cli", "replay", str(folder), "--speed", "20"],
        stdout=subprocess.PIPE,
        stderr=subprocess.STDOUT,
        text=True,
        bufsize=1,
        env=dict(os.environ, PYTHONUNBUFFERED="1"),
    )
    try:
        lines = iter(replay.stdout)
        url = next(line for line in lines if line.startswith("replay page:")).split(": ", 1)[1]
        time.sleep(1.0)
        assert replay.poll() is None  # nobody has opened the page: it waits
        with HeadlessChromium() as browser:
            browser.open(url.strip())
            started = time.monotonic()
            played = next(line for line in lines if line.startswith("replayed"))
            elapsed = time.monotonic() - started
            assert "replayed 26 decisions and 10 advice" in played
            # The session's 84 s at 20 times its pace: about 4 s, not at once. The page may
            # connect (and the playing start) up to a second or two before `open` returns on a
            # loaded machine, so the bound leaves room for that.
            assert elapsed > 1.5
            assert "Ctrl-C ends" in next(lines)
            assert replay.poll() is None  # it keeps the page served
    finally:
        replay.terminate()
        replay.wait(timeout=30)
