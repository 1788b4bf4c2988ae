"""``apprentice simulate``'s progress line and its Meshcat page that stays until the user ends
it (the Baxter runs themselves are in test_simulate.py)."""

import io
import types

from apprentice.commands.simulate import _keep_meshcat_open
from apprentice.episode_progress import EpisodeProgress


class Clock:
    def __init__(self):
        self.now = 100.0

    def __call__(self):
        return self.now


class Context:
    def __init__(self, time):
        self.time = time

    def get_time(self):
        return self.time


def test_a_line_every_few_seconds_and_the_state_read_only_then():
    clock, stream, reads = Clock(), io.StringIO(), []

    def read(context):
        reads.append(context.time)
        return 2, 7

    progress = EpisodeProgress(read, episodes=3, every=2.0, stream=stream, clock=clock)
    for step in range(40):  # 0.25 s of wall time per step, 1 s simulated
        clock.now += 0.25
        progress(Context(float(step + 1)))
    assert progress.lines == 5 and len(reads) == 5
    first = stream.getvalue().splitlines()[0]
    assert first == (
        "  episode 2 of 3: 7 actions, 8.0 s simulated in 2.0 s (real-time factor 4.00)"
    )


def test_the_episode_after_the_last_is_not_announced():
    stream = io.StringIO()
    clock = Clock()
    progress = EpisodeProgress(lambda c: (4, 0), episodes=3, every=0.0, stream=stream, clock=clock)
    clock.now += 1.0
    progress(Context(5.0))
    assert stream.getvalue().startswith("  episode 3 of 3:")


class Terminal(io.StringIO):
    """A stdin that is a terminal; ``readline`` does what ``on_read`` says."""

    def __init__(self, tty=True, on_read=None):
        super().__init__()
        self.tty, self.on_read, self.read_lines = tty, on_read, 0

    def isatty(self):
        return self.tty

    def readline(self, *args):
        self.read_lines += 1
        if self.on_read:
            self.on_read()
        return "\n"


MESHCAT = types.SimpleNamespace(web_url=lambda: "http://localhost:7000")


def _args(no_wait=False):
    return types.SimpleNamespace(no_wait=no_wait)


def test_at_a_terminal_the_page_stays_until_enter(capsys):
    stdin = Terminal()
    _keep_meshcat_open(MESHCAT, _args(), stdin)
    assert stdin.read_lines == 1
    assert (
        "Meshcat stays at http://localhost:7000: press Enter or Ctrl-C" in capsys.readouterr().out
    )


def test_ctrl_c_ends_the_wait_quietly():
    def interrupt():
        raise KeyboardInterrupt

    stdin = Terminal(on_read=interrupt)
    _keep_meshcat_open(MESHCAT, _args(), stdin)  # returns, no traceback
    assert stdin.read_lines == 1


def test_no_wait_a_script_or_no_viewer_ends_at_once(capsys):
    for meshcat, args, stdin in (
        (MESHCAT, _args(no_wait=True), Terminal()),
        (MESHCAT, _args(), Terminal(tty=False)),
        (None, _args(), Terminal()),
    ):
        _keep_meshcat_open(meshcat, args, stdin)
        assert stdin.read_lines == 0
    assert capsys.readouterr().out == ""
