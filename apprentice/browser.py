"""A headless Chromium driven over WebDriver, with the standard library only.

The teaching page shows the Meshcat view beside its panel; the tests read it and click its
buttons in a real browser, and the README's screenshot is taken the same way. This module starts
Debian's ``chromedriver`` (package chromium-driver), opens one headless Chromium session with a
fresh profile, and speaks the W3C WebDriver protocol (JSON over HTTP) to it: open a page, find
an element by XPath, read its text, click, press a key, take a screenshot. No selenium: the
protocol is a few HTTP calls.
"""

from __future__ import annotations

import base64
import json
import shutil
import socket
import subprocess
import tempfile
import time
import urllib.error
import urllib.request
from pathlib import Path

from apprentice.systems.errors import UsageError

CHROMIUM = "/usr/bin/chromium"
CHROMEDRIVER = "/usr/bin/chromedriver"
CHROMIUM_FLAGS = (
    "--headless",
    "--no-sandbox",
    "--disable-gpu",
    "--disable-background-networking",
    "--disable-component-update",
    "--disable-sync",
    "--no-first-run",
)
"""Headless, no sandbox (containers), nothing fetched from the network by the browser itself."""


class BrowserError(UsageError):
    """Chromium or chromedriver is missing, failed to start, or refused a command."""


def browser_available() -> bool:
    """True where Debian's chromium and chromium-driver are installed."""
    return Path(CHROMIUM).is_file() and Path(CHROMEDRIVER).is_file()


def _free_port() -> int:
    with socket.socket() as sock:
        sock.bind(("127.0.0.1", 0))
        return sock.getsockname()[1]


class HeadlessChromium:
    """One headless Chromium session; use as a context manager (it quits on exit)."""

    def __init__(self, width: int = 1280, height: int = 800, timeout: float = 30.0):
        if not browser_available():
            raise BrowserError(
                f"no headless browser: install Debian's chromium and "
                f"chromium-driver ({CHROMIUM}, {CHROMEDRIVER})"
            )
        self._timeout = timeout
        self._profile = tempfile.mkdtemp(prefix="apprentice-chromium-")
        port = _free_port()
        self._base = f"http://127.0.0.1:{port}"
        self._driver = subprocess.Popen(
            [CHROMEDRIVER, f"--port={port}"], stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL
        )
        self._session = None
        try:
            self._wait_for_driver()
            args = list(CHROMIUM_FLAGS) + [
                f"--user-data-dir={self._profile}",
                f"--window-size={width},{height}",
            ]
            reply = self._call(
                "POST",
                "/session",
                {
                    "capabilities": {
                        "alwaysMatch": {
                            "browserName": "chrome",
                            "goog:chromeOptions": {"binary": CHROMIUM, "args": args},
                        }
                    }
                },
            )
            self._session = reply["sessionId"]
        except BaseException:
            self.quit()
            raise

    def __enter__(self) -> HeadlessChromium:
        return self

    def __exit__(self, *exc) -> None:
        self.quit()

    def _wait_for_driver(self) -> None:
        deadline = time.monotonic() + self._timeout
        while time.monotonic() < deadline:
            try:
                with urllib.request.urlopen(self._base + "/status", timeout=2) as reply:
                    if json.load(reply)["value"].get("ready"):
                        return
            except (OSError, ValueError, KeyError):
                pass
            if self._driver.poll() is not None:
                break
            time.sleep(0.1)
        raise BrowserError(f"{CHROMEDRIVER} did not start within {self._timeout:g} s")

    def _call(self, method: str, path: str, body: dict | None = None):
        data = None if body is None else json.dumps(body).encode()
        request = urllib.request.Request(
            self._base + path,
            data=data,
            method=method,
            headers={"Content-Type": "application/json"},
        )
        try:
            with urllib.request.urlopen(request, timeout=self._timeout) as reply:
                return json.load(reply)["value"]
        except urllib.error.HTTPError as error:
            detail = json.loads(error.read() or b"{}").get("value", {})
            raise BrowserError(
                f"WebDriver {method} {path} failed: "
                f"{detail.get('error', error.code)}: "
                f"{str(detail.get('message', '')).splitlines()[:1]}"
            ) from None

    def _session_call(self, method: str, path: str, body: dict | None = None):
        return self._call(method, f"/session/{self._session}{path}", body)

    def open(self, url: str) -> None:
        """Navigate to ``url`` and wait for the page to load."""
        self._session_call("POST", "/url", {"url": url})

    def find(self, xpath: str, timeout: float | None = None) -> str:
        """The WebDriver id of the first element matching ``xpath``, waiting for it to appear."""
        deadline = time.monotonic() + (self._timeout if timeout is None else timeout)
        while True:
            found = self._session_call("POST", "/elements", {"using": "xpath", "value": xpath})
            if found:
                return next(iter(found[0].values()))
            if time.monotonic() > deadline:
                raise BrowserError(f"no element matches {xpath!r} on the page")
            time.sleep(0.1)

    def click(self, xpath: str, timeout: float | None = None) -> None:
        """Click the first element matching ``xpath`` (waiting for it to appear)."""
        self._session_call("POST", f"/element/{self.find(xpath, timeout)}/click", {})

    def text(self, xpath: str, timeout: float | None = None) -> str:
        """The visible text of the first element matching ``xpath`` (waiting for it)."""
        return self._session_call("GET", f"/element/{self.find(xpath, timeout)}/text")

    def displayed(self, xpath: str, timeout: float | None = None) -> bool:
        """Whether the first element matching ``xpath`` is displayed (a person can see it)."""
        return bool(self._session_call("GET", f"/element/{self.find(xpath, timeout)}/displayed"))

    def press_key(self, key: str) -> None:
        """Press and release one key on the page (e.g. "g"), as a person at the keyboard."""
        self._session_call(
            "POST",
            "/actions",
            {
                "actions": [
                    {
                        "type": "key",
                        "id": "keyboard",
                        "actions": [
                            {"type": "keyDown", "value": key},
                            {"type": "keyUp", "value": key},
                        ],
                    }
                ]
            },
        )
        self._session_call("DELETE", "/actions")

    def screenshot(self, path: str | Path) -> Path:
        """Save a PNG screenshot of the window to ``path``."""
        path = Path(path)
        path.write_bytes(base64.b64decode(self._session_call("GET", "/screenshot")))
        return path

    def quit(self) -> None:
        """End the session, stop chromedriver and remove the throw-away profile."""
        if self._session is not None:
            try:
                self._session_call("DELETE", "")
            except (BrowserError, OSError):
                pass
            self._session = None
        if self._driver.poll() is None:
            self._driver.terminate()
            try:
                self._driver.wait(timeout=10)
            except subprocess.TimeoutExpired:
                self._driver.kill()
        shutil.rmtree(self._profile, ignore_errors=True)
