"""The teaching page: the robot's Meshcat view beside a panel that answers, served by this
process.

Drake's Meshcat page puts its buttons in a collapsed "Open Controls" panel and has no text
but what a scene can draw (a panel drawn as a texture lags the drawing while the browser
decodes it). So the teaching page is our own small HTML page (standard library HTTP server):
the Meshcat view in a frame on the left; on the right, always visible, the decision on show
(its id, episode, action and state), what the robot does, the countdown of its wait, one
button per action class with its shortcut key, pause / resume / go on / stop, and the fate of
the newest pieces of advice. The page follows the desk by long polling (``GET /status``
answers as soon as something changed), so a change reaches it in milliseconds; a click or a
key press is a ``POST /advice``, stamped with the time it reached this process.

``TeachingPage`` is a channel (``poll``: the clicks and key presses, and a ``page_connected``
notice the first time a page loads) and a display (``show``: the desk's status).
"""

from __future__ import annotations

import html
import http.server
import json
import threading
import time
import uuid

from apprentice.systems.learning.advice_channels import (
    ACTION_KEYS,
    CONTROL_KEYS,
    QUEUE_LIMIT,
    RateLimit,
    button_label,
)
from apprentice.systems.learning.human_teacher import (
    CONTROLS,
    GO_ON,
    PAUSE,
    RESUME,
    START_SESSION,
    STOP,
    DeskView,
    HumanAdvice,
)
from apprentice.systems.task.task_model import ACTIONS

LONG_POLL_SECONDS = 10.0
MAX_BODY_BYTES = 1000


def element_id(name: str) -> str:
    """The HTML id of the button for an action class or control (e.g. ``advise-get-sponge``)."""
    return "advise-" + name.replace(" ", "-")


def _button(name: str) -> str:
    return (
        f'<button id="{element_id(name)}" data-name="{html.escape(name)}">'
        f"{html.escape(button_label(name) if name != START_SESSION else name)}</button>"
    )


def page_html(meshcat_url: str) -> str:
    """The page: Meshcat in a frame, the panel beside it, and the script that follows the
    desk and sends what the person clicks or presses."""
    keys = {code: name for name, code in {**ACTION_KEYS, **CONTROL_KEYS}.items()}
    actions = "\n".join(_button(name) for name in ACTIONS)
    controls = "\n".join(_button(name) for name in (PAUSE, RESUME, GO_ON, STOP))
    return f"""<!DOCTYPE html>
<html><head><meta charset="utf-8"><title>apprentice: teaching</title>
<style>
body {{ margin: 0; display: flex; height: 100vh; font-family: sans-serif; }}
#view {{ flex: 1; border: 0; height: 100%; }}
#panel {{ width: 380px; padding: 10px; overflow-y: auto; background: #fffff5; }}
#panel h2 {{ margin: 0 0 6px 0; font-size: 18px; }}
#decision, #state, #phase, #countdown, #last-action {{ margin: 3px 0; font-size: 15px; }}
#state {{ font-family: monospace; font-weight: bold; }}
#countdown {{ font-size: 22px; font-weight: bold; color: #a33; min-height: 28px; }}
.buttons button {{ margin: 2px; padding: 6px 8px; font-size: 14px; }}
#advice {{ font-size: 13px; padding-left: 18px; }}
#advice li {{ margin-bottom: 3px; }}
</style></head>
<body>
<iframe id="view" src="{html.escape(meshcat_url)}" tabindex="-1"></iframe>
<div id="panel">
<h2>Teaching the robot</h2>
<div id="decision">connecting...</div>
<div id="state"></div>
<div id="phase"></div>
<div id="countdown"></div>
<div id="last-action"></div>
<div class="buttons" id="actions">{actions}</div>
<div class="buttons" id="controls">{_button(START_SESSION)}{controls}</div>
<p>Advice (newest first):</p>
<ol id="advice"></ol>
</div>
<script>
const KEYS = {json.dumps(keys)};
const page = "{uuid.uuid4().hex}" + Math.random().toString(16).slice(2);
let version = 0, current = null, received = 0;
function text(id, value) {{ document.getElementById(id).textContent = value; }}
function render() {{
  const s = current;
  text("decision", s.decision
    ? `decision ${{s.decision}} (episode ${{s.episode}}, action ${{s.step}})` : "no decision yet");
  text("state", s.state);
  text("phase", s.phase);
  text("last-action", s.last_action ? `last action: ${{s.last_action}}` : "");
  document.getElementById("{element_id(START_SESSION)}").style.display = s.started ? "none" : "";
  const list = document.getElementById("advice");
  list.replaceChildren(...s.advice.map(line => {{
    const item = document.createElement("li"); item.textContent = line; return item; }}));
  tick();
}}
function tick() {{
  const s = current;
  if (!s || !s.waiting) {{ text("countdown", ""); return; }}
  if (s.remaining === null) {{ text("countdown", "waiting until advised (go on: n)"); return; }}
  const left = Math.max(s.remaining - (performance.now() - received) / 1000, 0);
  text("countdown", `${{left.toFixed(1)}} s to advise`);
}}
async function follow() {{
  while (true) {{
    try {{
      const reply = await fetch(`/status?v=${{version}}&page=${{page}}`);
      const s = await reply.json();
      version = s.version; current = s; received = performance.now(); render();
    }} catch (error) {{
      text("phase", "the session has ended (or this page lost it)");
      await new Promise(done => setTimeout(done, 1000));
    }}
  }}
}}
function send(name, how) {{
  fetch("/advice", {{method: "POST", headers: {{"Content-Type": "application/json"}},
                     body: JSON.stringify({{name: name, how: how}})}});
}}
for (const button of document.querySelectorAll("button[data-name]")) {{
  button.addEventListener("click", () => send(button.dataset.name, "button"));
}}
document.addEventListener("keydown", event => {{
  const name = KEYS[event.code];
  if (name && !event.repeat) {{ event.preventDefault(); send(name, "key"); }}
}});
setInterval(tick, 100);
follow();
</script>
</body></html>
"""


class TeachingPage:
    """The page's server (on ``host``, a free port unless ``port``), as channel and display."""

    name = "buttons"

    def __init__(self, meshcat_url: str, host: str = "localhost", port: int = 0):
        self._html = page_html(meshcat_url).encode()
        self._lock = threading.Condition()
        self._status = json.dumps({"version": 0, "started": False}).encode()
        self._version = 0
        self._queue: list[HumanAdvice] = []
        self._pages: set[str] = set()
        self._limit = RateLimit()
        page = self

        class Handler(http.server.BaseHTTPRequestHandler):
            def log_message(self, *args) -> None:  # quiet: the terminal is the person's
                pass

            def _reply(self, code: int, body: bytes, kind: str) -> None:
                self.send_response(code)
                self.send_header("Content-Type", kind)
                self.send_header("Content-Length", str(len(body)))
                self.send_header("Cache-Control", "no-store")
                self.end_headers()
                self.wfile.write(body)

            def do_GET(self) -> None:
                path, _, query = self.path.partition("?")
                if path == "/":
                    self._reply(200, page._html, "text/html; charset=utf-8")
                elif path == "/status":
                    fields = dict(p.partition("=")[::2] for p in query.split("&") if p)
                    self._reply(200, page._follow(fields), "application/json")
                else:
                    self._reply(404, b"not found", "text/plain")

            def do_POST(self) -> None:
                length = int(self.headers.get("Content-Length") or 0)
                if self.path != "/advice" or not 0 < length <= MAX_BODY_BYTES:
                    self._reply(400, b"bad request", "text/plain")
                    return
                try:
                    sent = json.loads(self.rfile.read(length))
                    page._pressed(str(sent["name"]), str(sent.get("how", "button")))
                except (ValueError, KeyError, TypeError):
                    self._reply(400, b"bad request", "text/plain")
                    return
                self._reply(204, b"", "text/plain")

        self._server = http.server.ThreadingHTTPServer((host, port), Handler)
        self._server.daemon_threads = True
        self.url = f"http://{host}:{self._server.server_address[1]}/"
        self._thread = threading.Thread(
            target=self._server.serve_forever, daemon=True, name="teaching-page"
        )
        self._thread.start()

    def _follow(self, fields: dict) -> bytes:
        """The status once it is newer than the page's ``v`` (or after a long-poll timeout);
        a page seen for the first time is reported as connected."""
        page_id = fields.get("page", "")[:64]
        with self._lock:
            if page_id and page_id not in self._pages and len(self._pages) < 1000:
                self._pages.add(page_id)
                self._enqueue(
                    HumanAdvice(
                        channel="button",
                        said="",
                        event="page_connected",
                        reason=f"a teaching page connected ({len(self._pages)} so far)",
                    )
                )
            try:
                seen = int(fields.get("v", "0"))
            except ValueError:
                seen = 0
            self._lock.wait_for(lambda: self._version != seen, timeout=LONG_POLL_SECONDS)
            return self._status

    def _enqueue(self, advice: HumanAdvice) -> None:
        if len(self._queue) < QUEUE_LIMIT:
            self._queue.append(advice)

    def _pressed(self, name: str, how: str) -> None:
        how = "key" if how == "key" else "button"
        now = time.monotonic()
        if name in CONTROLS:
            advice = HumanAdvice(channel=how, said=f"{how} {name}", control=name, time=now)
        elif name in ACTIONS and self._limit.take():
            verb = "pressed" if how == "key" else "clicked"
            advice = HumanAdvice(
                channel=how,
                said=f"{verb} {name}",
                action=ACTIONS.index(name),
                confidence=1.0,
                time=now,
            )
        else:
            return
        with self._lock:
            self._enqueue(advice)
            dropped = self._limit.report()
            if dropped:
                self._enqueue(
                    HumanAdvice(
                        channel=how,
                        said=f"{dropped} more",
                        reason=f"{dropped} clicks dropped: more than the page passes on "
                        "in a second",
                        refused=True,
                        time=now,
                    )
                )

    def poll(self, view: DeskView | None = None) -> list[HumanAdvice]:
        with self._lock:
            said, self._queue = self._queue, []
        return said

    def show(self, status: dict) -> None:
        """Send ``status`` to every page now (their long polls answer at once)."""
        with self._lock:
            self._version += 1
            self._status = json.dumps({**status, "version": self._version}).encode()
            self._lock.notify_all()

    def close(self) -> None:
        self._server.shutdown()
        self._server.server_close()
