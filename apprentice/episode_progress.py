"""A line of progress every few seconds of wall time while one run is simulated (``apprentice
simulate``; a Baxter episode takes minutes with a learner): the episode, the actions commanded
in it so far, the simulated time and the real-time factor (simulated seconds per wall-clock
second). Called after every Simulator step (``AdvanceUntilDone``'s ``on_step``), it reads the
clock only, and the run's state only when a line is due."""

from __future__ import annotations

import sys
import time
import typing

EVERY = 2.0
"""Wall-clock seconds between two lines."""


class EpisodeProgress:
    """``on_step`` for ``AdvanceUntilDone``: ``read(context)`` gives (episode from 1, actions
    commanded in it) of the context it is called with; a line every ``every`` seconds (default
    ``EVERY``) on ``stream`` (default stderr)."""

    def __init__(
        self,
        read: typing.Callable[[typing.Any], tuple[int, int]],
        episodes: int,
        every: float | None = None,
        stream: typing.TextIO | None = None,
        clock: typing.Callable[[], float] = time.monotonic,
    ):
        self._read, self._episodes = read, episodes
        self._every = EVERY if every is None else every
        self._stream, self._clock = stream, clock
        self._started = clock()
        self._due = self._started + self._every
        self.lines = 0

    def __call__(self, context) -> None:
        now = self._clock()
        if now < self._due:
            return
        self._due = now + self._every
        episode, actions = self._read(context)
        simulated, wall = context.get_time(), now - self._started
        rate = f"{simulated / wall:.2f}" if wall > 0 else "-"
        print(
            f"  episode {min(episode, self._episodes)} of {self._episodes}: {actions} actions, "
            f"{simulated:.1f} s simulated in {wall:.1f} s (real-time factor {rate})",
            file=self._stream or sys.stderr,
            flush=True,
        )
        self.lines += 1
