"""The channels through which a person advises the ``HumanTeacher``.

The teaching page (``teaching_page.TeachingPage``), ``KeyboardChannel`` (typed lines),
``WavFolderChannel`` (WAV files in a folder), ``MicrophoneChannel`` (a live microphone through
``sounddevice``, optional), and the programs ``ScriptedPerson`` and ``DelayedPerson`` (tests,
benchmarks). What a channel accepts is bounded (``MAX_LINE_BYTES``, ``MAX_UTTERANCE_SECONDS``,
``MAX_WAV_BYTES``, ``RATE`` through ``RateLimit``), so that no input can stall the robot or
fill the disk; what is beyond is refused and listening goes on.

The understanding is passed in (``understand_text``, ``understand_audio``), so this module
does not depend on the speech path; channels that block on input read in a daemon thread and
hand what they understood to ``poll`` through a bounded queue. Each channel, the bounds and the
understanding's interface are in docs/teaching.md (*The channels*).
"""

from __future__ import annotations

import io
import os
import queue
import stat
import threading
import time
import typing
from pathlib import Path

import numpy as np

from apprentice.systems.errors import UsageError
from apprentice.systems.learning.human_teacher import (
    GO_ON,
    PAUSE,
    RESUME,
    START_SESSION,
    STOP,
    DeskView,
    HumanAdvice,
)
from apprentice.systems.task.messages import NO_ACTION
from apprentice.systems.task.task_model import ACTIONS, OPTIMAL_ACTIONS

ACTION_KEYS = {
    "get sponge": "KeyS",
    "get cup": "KeyC",
    "drop sponge": "KeyD",
    "drop cup": "KeyF",
    "go home": "ArrowDown",
    "go left": "ArrowLeft",
    "go right": "ArrowRight",
    "clean": "KeyW",
}
"""Keyboard shortcuts of the action buttons in the teaching page (JavaScript key codes)."""
CONTROL_KEYS = {PAUSE: "KeyP", RESUME: "KeyR", STOP: "KeyQ", GO_ON: "KeyN"}
TYPED_CONTROLS = {PAUSE, RESUME, STOP, GO_ON, START_SESSION}
MAX_LINE_BYTES = 1000
"""The longest typed line read (an instruction is a few words)."""
MAX_UTTERANCE_SECONDS = 30.0
"""The longest WAV file heard, by its header."""
MAX_WAV_BYTES = 16 * 2**20
"""The largest WAV file read (30 s of 48 kHz stereo 32-bit is 11 MiB)."""
RATE = 5.0
"""Pieces of advice a channel passes on per second, at most (a person says one in a second or
two); a burst of ``BURST`` is allowed."""
BURST = 10
QUEUE_LIMIT = 64
"""Pieces of advice a threaded channel holds for the desk, at most."""


class ChannelError(UsageError):
    """A channel cannot listen (no such folder, no sound device...); the message says why."""


def _key_label(code: str) -> str:
    return code.removeprefix("Key").replace("Arrow", "arrow ").lower()


def button_label(name: str) -> str:
    """The label of the page's button for an action class or control, shortcut included."""
    code = ACTION_KEYS.get(name) or CONTROL_KEYS[name]
    return f"{name} [{_key_label(code)}]"


class RateLimit:
    """A token bucket: ``take()`` is True for at most ``burst`` calls at once and ``rate`` a
    second after that; the calls refused are counted until ``report()`` hands the count on
    (at most once a second, so a flood costs one line a second)."""

    def __init__(self, rate: float = RATE, burst: int = BURST, clock=time.monotonic):
        self._rate, self._burst, self._clock = rate, burst, clock
        self._tokens = float(burst)
        self._last = clock()
        self.dropped = 0
        self._reported = -1e9

    def available(self) -> bool:
        """Whether ``take()`` would be True now (nothing is taken)."""
        now = self._clock()
        self._tokens = min(self._burst, self._tokens + (now - self._last) * self._rate)
        self._last = now
        return self._tokens >= 1.0

    def take(self) -> bool:
        if self.available():
            self._tokens -= 1.0
            return True
        self.dropped += 1
        return False

    def report(self, final: bool = False) -> int:
        """The count refused since the last report, when a second has passed (or ``final``)."""
        now = self._clock()
        if self.dropped and (final or now - self._reported >= 1.0):
            dropped, self.dropped, self._reported = self.dropped, 0, now
            return dropped
        return 0


def _advice_from(channel: str, said: str, understanding, audio: bytes = b"") -> HumanAdvice:
    action = understanding.action
    return HumanAdvice(
        channel=channel,
        said=said,
        action=NO_ACTION if action is None else int(action),
        confidence=float(understanding.confidence),
        reason=str(understanding.reason),
        nbest=tuple(getattr(understanding, "nbest", ()) or ()),
        audio=audio,
    )


def printable(name: str) -> str:
    """``name`` (a file name may hold undecodable bytes) as text any terminal or CSV takes."""
    return name.encode("utf-8", "surrogateescape").decode("utf-8", "replace")


def _refusal(channel: str, said: str, reason: str) -> HumanAdvice:
    return HumanAdvice(
        channel=channel, said=printable(said), reason=printable(reason), refused=True
    )


class _ThreadedChannel:
    """A channel whose reader runs in a daemon thread and queues what it understood (at most
    ``QUEUE_LIMIT`` pieces; more are counted as dropped, and said once)."""

    name = ""
    kind = ""
    """How its advice came, for the records (typed, voice, microphone)."""

    def __init__(self):
        self._queue: queue.Queue[HumanAdvice] = queue.Queue(maxsize=QUEUE_LIMIT)
        self._closing = threading.Event()
        self._limit = RateLimit()
        self._thread = threading.Thread(
            target=self._read_guarded, daemon=True, name=f"advice-{self.name}"
        )

    def _read_guarded(self) -> None:
        try:
            self._read()
        except Exception as error:  # a reader must never die silently
            self._notice(f"the {self.name} channel stopped: {type(error).__name__}: {error}")

    def _read(self) -> None:
        raise NotImplementedError

    def _put(self, advice: HumanAdvice) -> None:
        """Queue ``advice`` if the rate and the queue allow, else count it as dropped."""
        if not self._limit.take():
            self._report_dropped()
            return
        try:
            self._queue.put_nowait(advice)
        except queue.Full:
            self._limit.dropped += 1
        self._report_dropped()

    def _report_dropped(self, final: bool = False) -> None:
        dropped = self._limit.report(final)
        if dropped:
            self._force(
                _refusal(
                    self.kind,
                    f"{dropped} more",
                    f"{dropped} inputs dropped: more than {RATE:g} a second "
                    f"(or {QUEUE_LIMIT} waiting) on the {self.name} channel",
                )
            )

    def _force(self, advice: HumanAdvice) -> None:
        """Queue ``advice`` past the rate limit (a notice; dropped only if the queue is full)."""
        try:
            self._queue.put_nowait(advice)
        except queue.Full:
            pass

    def _notice(self, reason: str, event: str = "channel_error") -> None:
        self._force(HumanAdvice(channel=self.kind, said="", event=event, reason=printable(reason)))

    def poll(self, view: DeskView | None = None) -> list[HumanAdvice]:
        said = []
        while True:
            try:
                said.append(self._queue.get_nowait())
            except queue.Empty:
                return said

    def close(self) -> None:
        self._closing.set()


class KeyboardChannel(_ThreadedChannel):
    """Lines typed in a terminal (``stream``: ``sys.stdin``, a pipe, any binary or text
    stream). A line over ``MAX_LINE_BYTES`` or not UTF-8 is refused by itself; reading goes
    on. A stream with a file descriptor is read with ``os.read`` (no Python buffer lock is held
    while the reader waits, so the process can always end)."""

    name = "keyboard"
    kind = "typed"

    def __init__(self, stream: typing.IO, understanding):
        super().__init__()
        try:
            descriptor = stream.fileno()
        except (AttributeError, OSError, ValueError):
            self._chunk = lambda: _as_bytes(stream.read(65536))
        else:
            self._chunk = lambda: os.read(descriptor, 65536)
        self._understanding = understanding
        self._thread.start()

    def _lines(self) -> typing.Iterator[bytes | None]:
        """Each line as bytes without its end, or None for a line over ``MAX_LINE_BYTES``
        (whose rest is skipped without being kept)."""
        pending, oversized = b"", False
        while not self._closing.is_set():
            chunk = self._chunk()
            if not chunk:
                break
            pending += chunk
            if not oversized and not self._limit.available():
                # A flood: drop its whole lines at once, without looking at each.
                last = pending.rfind(b"\n")
                if last >= 0:
                    self._limit.dropped += pending.count(b"\n")
                    pending = pending[last + 1 :]
                    self._report_dropped()
            while True:
                end = pending.find(b"\n")
                if end < 0:
                    break
                line, pending = pending[:end], pending[end + 1 :]
                yield None if oversized or len(line) > MAX_LINE_BYTES else line.rstrip(b"\r")
                oversized = False
            if len(pending) > MAX_LINE_BYTES:
                pending, oversized = b"", True
        if pending or oversized:
            yield None if oversized or len(pending) > MAX_LINE_BYTES else pending

    def _read(self) -> None:
        for data in self._lines():
            if data is None:
                self._put(
                    _refusal(self.kind, "(a long line)", f"longer than {MAX_LINE_BYTES} bytes")
                )
                continue
            try:
                text = data.decode("utf-8").strip()
            except UnicodeDecodeError as error:
                shown = data[:40].decode("utf-8", "replace")
                self._put(_refusal(self.kind, shown, f"not UTF-8 text (byte {error.start + 1})"))
                continue
            if not text:
                continue
            if text.lower() in TYPED_CONTROLS:
                self._force(HumanAdvice(channel=self.kind, said=text, control=text.lower()))
                continue
            if not self._limit.take():  # before understanding: a flood costs no CPU
                self._report_dropped()
                continue
            understood = self._understanding.understand_text(text)
            try:
                self._queue.put_nowait(_advice_from(self.kind, text, understood))
            except queue.Full:
                self._limit.dropped += 1
            self._report_dropped()
        self._report_dropped(final=True)
        if not self._closing.is_set():
            self._notice("the keyboard input ended: nothing more can be typed", "channel_closed")


def _as_bytes(data) -> bytes:
    return data.encode("utf-8", "surrogateescape") if isinstance(data, str) else data


class WavFolderChannel(_ThreadedChannel):
    """WAV files that appear in ``folder`` (one utterance each; files already there when the
    session starts are not advice). A file is read once its size has stopped changing; write
    files elsewhere and move them in to be safe. An entry that is not a regular file (a
    dangling link, a FIFO, a folder) is skipped with a notice; a file too long by its header or
    too large on disk is refused without being read."""

    name = "voice"
    kind = "voice"

    def __init__(self, folder: str | Path, understanding, poll_seconds: float = 0.1):
        super().__init__()
        self._folder = Path(folder)
        if not self._folder.is_dir():
            raise ChannelError(
                f"--listen {str(folder)!r} is not a folder: create it, then "
                "put one WAV file per utterance in it"
            )
        self._understanding = understanding
        self._poll_seconds = poll_seconds
        self._seen = set(self._names())
        self._thread.start()

    def _names(self) -> list[str]:
        try:
            with os.scandir(self._folder) as entries:
                return sorted(e.name for e in entries if e.name.lower().endswith(".wav"))
        except OSError as error:
            self._notice(f"cannot list {self._folder}: {error.strerror}")
            return []

    def _read(self) -> None:
        sizes: dict[str, int] = {}
        while not self._closing.is_set():
            for name in self._names():
                if name in self._seen:
                    continue
                path, shown = self._folder / name, printable(name)
                try:
                    info = os.stat(path)  # follows a link; a dangling one raises
                except OSError as error:
                    self._seen.add(name)
                    self._notice(f"skipped {shown}: {error.strerror or error}")
                    continue
                if not stat.S_ISREG(info.st_mode):
                    self._seen.add(name)
                    self._notice(f"skipped {shown}: not a regular file (a FIFO, device or folder)")
                    continue
                if sizes.get(name) != info.st_size:
                    sizes[name] = info.st_size  # still being written, or just appeared
                    continue
                self._seen.add(name)
                sizes.pop(name, None)
                try:
                    self._hear(path, info.st_size)
                except Exception as error:  # one bad file never deafens the channel
                    self._put(_refusal(self.kind, shown, f"could not be heard: {error}"))
            time.sleep(self._poll_seconds)

    def _hear(self, path: Path, size: int) -> None:
        import soundfile

        name = printable(path.name)
        with open(path, "rb") as handle:
            try:
                header = soundfile.info(handle)
            except (RuntimeError, soundfile.LibsndfileError) as error:
                self._put(_refusal(self.kind, name, f"not a readable WAV file: {error}"))
                return
            if header.duration > MAX_UTTERANCE_SECONDS:
                self._put(
                    _refusal(
                        self.kind,
                        name,
                        f"{header.duration:.0f} s long by its header; an utterance is at most "
                        f"{MAX_UTTERANCE_SECONDS:g} s (not read)",
                    )
                )
                return
            if size > MAX_WAV_BYTES:
                self._put(
                    _refusal(
                        self.kind,
                        name,
                        f"{size} bytes; a WAV file is at most {MAX_WAV_BYTES} bytes (not read)",
                    )
                )
                return
            handle.seek(0)
            data = handle.read(MAX_WAV_BYTES + 1)
        if len(data) > MAX_WAV_BYTES:
            self._put(_refusal(self.kind, name, "grew past the size limit while read"))
            return
        samples, rate = soundfile.read(io.BytesIO(data), dtype="float32", always_2d=True)
        understood = self._understanding.understand_audio(samples.mean(axis=1), rate)
        heard = getattr(understood, "text", "")
        self._put(_advice_from(self.kind, f"{name}: {heard}", understood, audio=data))


def split_utterances(
    samples: np.ndarray,
    sample_rate: int,
    threshold: float = 0.02,
    silence: float = 0.5,
    shortest: float = 0.3,
) -> list[tuple[int, int]]:
    """(start, end) sample indices of the utterances in ``samples``: runs of 20 ms frames whose
    RMS exceeds ``threshold``, ended by ``silence`` seconds below it, at least ``shortest`` s."""
    frame = max(int(0.02 * sample_rate), 1)
    count = len(samples) // frame
    if count == 0:
        return []
    rms = np.sqrt(np.mean(samples[: count * frame].reshape(count, frame) ** 2, axis=1))
    loud = rms > threshold
    gap = int(round(silence / 0.02))
    spans, start, quiet = [], None, 0
    for index, is_loud in enumerate(loud):
        if is_loud:
            start = index if start is None else start
            quiet = 0
        elif start is not None:
            quiet += 1
            if quiet >= gap:
                spans.append((start, index - quiet + 1))
                start, quiet = None, 0
    if start is not None and quiet >= gap:
        spans.append((start, count - quiet))
    return [(a * frame, b * frame) for a, b in spans if (b - a) * 0.02 >= shortest]


class MicrophoneChannel(_ThreadedChannel):
    """A live microphone through ``sounddevice`` (``pip install sounddevice``; PortAudio)."""

    name = "microphone"
    kind = "microphone"

    def __init__(self, understanding, device: str | int | None = None, sample_rate: int = 16000):
        super().__init__()
        try:
            import sounddevice
        except (ImportError, OSError) as error:
            raise ChannelError(
                f"the microphone channel needs the optional sounddevice package "
                f"and PortAudio (pip install sounddevice; apt install "
                f"libportaudio2): {error}"
            ) from None
        try:
            sounddevice.check_input_settings(device=device, channels=1, samplerate=sample_rate)
        except Exception as error:
            raise ChannelError(
                f"no usable microphone {device if device is not None else ''}"
                f"(sounddevice: {error}); list the devices with "
                "`python -m sounddevice`, or use the buttons, keyboard or "
                "--listen DIR instead"
            ) from None
        self._sounddevice = sounddevice
        self._understanding = understanding
        self._device = device
        self._rate = sample_rate
        self._thread.start()

    def _read(self) -> None:
        blocks: queue.Queue[np.ndarray] = queue.Queue()
        buffer = np.zeros(0, dtype=np.float32)
        with self._sounddevice.InputStream(
            device=self._device,
            channels=1,
            samplerate=self._rate,
            dtype="float32",
            callback=lambda data, *_: blocks.put(data[:, 0].copy()),
        ):
            while not self._closing.is_set():
                try:
                    buffer = np.concatenate([buffer, blocks.get(timeout=0.2)])
                except queue.Empty:
                    continue
                spans = split_utterances(buffer, self._rate)
                for start, end in spans:
                    understood = self._understanding.understand_audio(buffer[start:end], self._rate)
                    heard = getattr(understood, "text", "")
                    self._put(_advice_from(self.kind, heard, understood))
                if spans:
                    buffer = buffer[spans[-1][1] :]
                buffer = buffer[-30 * self._rate :]


class ScriptedPerson:
    """A program that knows the task: once per decision open for advice, advises at once a
    shortest-path action of its state (the first in action order), as a click would."""

    name = "scripted"
    reaction_floor = 0.0

    def __init__(self):
        self._advised = 0

    def poll(self, view: DeskView | None) -> list[HumanAdvice]:
        if view is None or not view.waiting or view.decision == self._advised:
            return []
        self._advised = view.decision
        if not OPTIMAL_ACTIONS[view.state].any():
            return []
        action = int(np.flatnonzero(OPTIMAL_ACTIONS[view.state])[0])
        return [
            HumanAdvice(
                channel=self.name,
                said=ACTIONS[action],
                action=action,
                confidence=1.0,
                time=view.now,
            )
        ]

    def close(self) -> None:
        pass


class DelayedPerson:
    """A person who knows the task and reacts: for each decision shown open for advice, gives
    a shortest-path action of its state (the first in action order) ``delays(rng)`` seconds
    after it was shown, whatever the robot has done meanwhile. ``wrong``: the probability of
    advising another action instead (a slip). Its advice is stamped with the time it was given
    on the desk's clock (so a ``SimulatedClock`` session runs it at full speed)."""

    name = "scripted"

    def __init__(
        self,
        delays: typing.Callable[[np.random.Generator], float],
        seed: int = 0,
        wrong: float = 0.0,
    ):
        self._delays = delays
        self._rng = np.random.default_rng(seed)
        self._wrong = wrong
        self._seen = 0
        self._due: list[tuple[float, int]] = []
        self.given: list[tuple[int, float, int]] = []
        """(decision seen, delay, action) of every piece of advice given."""

    def poll(self, view: DeskView | None) -> list[HumanAdvice]:
        if view is None:
            return []
        if view.waiting and view.decision != self._seen:
            self._seen = view.decision
            best = np.flatnonzero(OPTIMAL_ACTIONS[view.state])
            if best.size:
                action = int(best[0])
                if self._rng.random() < self._wrong:
                    action = int(self._rng.choice(np.setdiff1d(np.arange(len(ACTIONS)), best)))
                delay = float(self._delays(self._rng))
                self._due.append((view.shown_at + delay, action))
                self.given.append((view.decision, delay, action))
        due = [item for item in self._due if item[0] <= view.now]
        self._due = [item for item in self._due if item[0] > view.now]
        return [
            HumanAdvice(channel=self.name, said=ACTIONS[a], action=a, confidence=1.0, time=t)
            for t, a in due
        ]

    def close(self) -> None:
        pass
