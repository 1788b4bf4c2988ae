"""The channels through which a person advises the ``HumanTeacher``.

- ``ButtonChannel``: one Meshcat button per action class, each with a keyboard shortcut in the
  page, plus pause, resume and stop. A click is advice with confidence 1.
- ``KeyboardChannel``: lines typed in the terminal (any text stream), in free words, through an
  understanding of instructions; a line that is exactly "pause", "resume" or "stop" is that
  control.
- ``WavFolderChannel``: WAV files that appear in a folder, each one utterance, through the same
  understanding (its audio path).
- ``MicrophoneChannel``: a live microphone through ``sounddevice`` (optional): utterances cut
  from the stream by their energy, then understood like the WAV files.
- ``ScriptedPerson``: a person who knows the task and advises a shortest-path action at every
  decision (for tests and demonstrations).

The understanding is passed in (an object with ``understand_text(text)`` and
``understand_audio(samples, sample_rate)``, both returning something with ``action``,
``confidence``, ``reason`` and ``text``), so this module does not depend on the speech path.
Channels that block on input (a terminal line, a folder to decode, a sound device) read in a
daemon thread and hand what they understood to ``poll`` through a queue.
"""

from __future__ import annotations

import queue
import threading
import time
import typing
from pathlib import Path

import numpy as np

from apprentice.systems.errors import UsageError
from apprentice.systems.learning.human_teacher import CONTROLS, PAUSE, RESUME, STOP, HumanAdvice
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
"""Keyboard shortcuts of the action buttons in the Meshcat page (JavaScript key codes; "H"
is taken by the page itself, which hides its controls with it)."""
CONTROL_KEYS = {PAUSE: "KeyP", RESUME: "KeyR", STOP: "KeyQ"}


class ChannelError(UsageError):
    """A channel cannot listen (no such folder, no sound device...); the message says why."""


def _key_label(code: str) -> str:
    return code.removeprefix("Key").replace("Arrow", "arrow ").lower()


def button_label(name: str) -> str:
    """The label of the Meshcat button for an action class or control, shortcut included."""
    code = ACTION_KEYS.get(name) or CONTROL_KEYS[name]
    return f"{name} [{_key_label(code)}]"


class ButtonChannel:
    """Meshcat buttons: one per action class and pause, resume, stop (clicks or shortcuts)."""

    name = "buttons"

    def __init__(self, meshcat):
        self._meshcat = meshcat
        self._labels = {name: button_label(name) for name in (*ACTIONS, *CONTROLS)}
        for name, label in self._labels.items():
            meshcat.AddButton(label, ACTION_KEYS.get(name) or CONTROL_KEYS[name])
        self._clicks = dict.fromkeys(self._labels, 0)

    def poll(self, state: int | None) -> list[HumanAdvice]:
        said = []
        for name, label in self._labels.items():
            clicks = self._meshcat.GetButtonClicks(label)
            for _ in range(clicks - self._clicks[name]):
                if name in CONTROLS:
                    said.append(
                        HumanAdvice(channel=self.name, said=f"clicked {name}", control=name)
                    )
                else:
                    said.append(
                        HumanAdvice(
                            channel=self.name,
                            said=f"clicked {name}",
                            action=ACTIONS.index(name),
                            confidence=1.0,
                        )
                    )
            self._clicks[name] = clicks
        return said

    def close(self) -> None:
        for label in self._labels.values():
            self._meshcat.DeleteButton(label)


def _advice_from(channel: str, said: str, understanding) -> HumanAdvice:
    action = understanding.action
    return HumanAdvice(
        channel=channel,
        said=said,
        action=NO_ACTION if action is None else int(action),
        confidence=float(understanding.confidence),
        reason=str(understanding.reason),
    )


class _ThreadedChannel:
    """A channel whose reader runs in a daemon thread and queues what it understood."""

    name = ""

    def __init__(self):
        self._queue: queue.Queue[HumanAdvice] = queue.Queue()
        self._closing = threading.Event()
        self._thread = threading.Thread(
            target=self._read_guarded, daemon=True, name=f"advice-{self.name}"
        )

    def _read_guarded(self) -> None:
        try:
            self._read()
        except Exception as error:  # a reader must never die silently
            self._queue.put(
                HumanAdvice(
                    channel=self.name, said="", reason=f"the {self.name} channel failed: {error}"
                )
            )

    def _read(self) -> None:
        raise NotImplementedError

    def poll(self, state: int | None) -> list[HumanAdvice]:
        said = []
        while True:
            try:
                said.append(self._queue.get_nowait())
            except queue.Empty:
                return said

    def close(self) -> None:
        self._closing.set()


class KeyboardChannel(_ThreadedChannel):
    """Lines typed in a terminal (``stream``: ``sys.stdin``, or any text stream such as a pipe)."""

    name = "keyboard"

    def __init__(self, stream: typing.TextIO, understanding):
        super().__init__()
        self._stream = stream
        self._understanding = understanding
        self._thread.start()

    def _read(self) -> None:
        for line in self._stream:
            text = line.strip()
            if self._closing.is_set():
                return
            if not text:
                continue
            if text.lower() in CONTROLS:
                self._queue.put(HumanAdvice(channel=self.name, said=text, control=text.lower()))
                continue
            understood = self._understanding.understand_text(text)
            self._queue.put(_advice_from(self.name, text, understood))


class WavFolderChannel(_ThreadedChannel):
    """WAV files that appear in ``folder`` (one utterance each; files already there when the
    session starts are not advice). A file is read once its size has stopped changing; write
    files elsewhere and move them in to be safe."""

    name = "voice"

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
        self._seen = {path.name for path in self._folder.glob("*.wav")}
        self._thread.start()

    def _read(self) -> None:
        import soundfile

        sizes: dict[str, int] = {}
        while not self._closing.is_set():
            for path in sorted(self._folder.glob("*.wav")):
                if path.name in self._seen:
                    continue
                size = path.stat().st_size
                if sizes.get(path.name) != size:
                    sizes[path.name] = size  # still being written, or just appeared
                    continue
                self._seen.add(path.name)
                try:
                    samples, rate = soundfile.read(str(path), dtype="float32", always_2d=True)
                except (RuntimeError, soundfile.LibsndfileError) as error:
                    self._queue.put(
                        HumanAdvice(
                            channel=self.name,
                            said=path.name,
                            reason=f"not a readable WAV file: {error}",
                        )
                    )
                    continue
                understood = self._understanding.understand_audio(samples.mean(axis=1), rate)
                heard = getattr(understood, "text", "")
                self._queue.put(_advice_from(self.name, f"{path.name}: {heard}", understood))
            time.sleep(self._poll_seconds)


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
                    self._queue.put(_advice_from(self.name, heard, understood))
                if spans:
                    buffer = buffer[spans[-1][1] :]
                buffer = buffer[-30 * self._rate :]


class ScriptedPerson:
    """A person who knows the task: whenever the robot waits in a state, advises a
    shortest-path action of it (the first in action order), as a click would; nothing while
    the robot is busy."""

    name = "scripted"

    def poll(self, state: int | None) -> list[HumanAdvice]:
        if state is None or not OPTIMAL_ACTIONS[state].any():
            return []
        action = int(np.flatnonzero(OPTIMAL_ACTIONS[state])[0])
        return [HumanAdvice(channel=self.name, said=ACTIONS[action], action=action, confidence=1.0)]

    def close(self) -> None:
        pass
