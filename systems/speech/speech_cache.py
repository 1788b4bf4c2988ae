"""Recognitions of pre-rendered utterances, on disk, so 100 x 100 experiments need no decoding.

A pool is every sentence x voice x noise draw for one microphone and placement. The cache file
maps each entry's render key (a hash of everything that shapes its audio) to its audio's content
hash, and that hash with the recogniser's settings to the raw n-best list: a stale recognition is
never replayed, replaying needs no synthesis, and the post-processing can change without
decoding again. The package ships one cache (``SHIPPED_CACHE``, read-only to users); a user's
decodes go to their own (``user_cache_path``), which ``open_cache`` lays over it. The keys,
``verify`` and where caches live: docs/speech.md ("The speech cache").
"""

from __future__ import annotations

import dataclasses
import fcntl
import gzip
import hashlib
import io
import json
import os
import sys
from collections.abc import Callable, Iterable, Sequence
from pathlib import Path

import numpy as np

from apprentice.models import MODELS_DIR
from apprentice.systems.atomic_file import write_atomically
from apprentice.systems.errors import ApprenticeError
from apprentice.systems.speech.audio import (
    FAILURE_NAMES,
    FAILURE_NONE,
    FAILURE_REJECTED,
    audio_hash,
)
from apprentice.systems.speech.instructions import Instructions
from apprentice.systems.speech.microphone_model import MicrophoneModel, noise_generator
from apprentice.systems.speech.phonetic_matcher import PhoneticMatcher
from apprentice.systems.speech.speech_decoder import Recognition, SpeechDecoder
from apprentice.systems.speech.voices import (
    Synthesizer,
    renders_bit_exact,
    shared_synthesizer,
    voice_identity,
)

CACHE_NAME = "speech_cache.json.gz"
SHIPPED_CACHE = MODELS_DIR / CACHE_NAME
FORMAT = 1
CACHE_LIMIT = 512 * 1024 * 1024
"""The most a cache file may unpack to (bytes); the shipped one unpacks to 1.5 MB. A larger file
is refused before it is parsed."""


class SpeechCacheError(ApprenticeError, RuntimeError):
    """The cache lacks recognitions the experiment needs, or its file is unreadable."""


def render_key(sentence: str, voice: str, identity: str, microphone_key: str, draw: int) -> str:
    """The hash of everything that determines one pool entry's audio."""
    text = json.dumps([sentence, voice, identity, microphone_key, int(draw)])
    return hashlib.sha256(text.encode()).hexdigest()[:24]


def render_entry(
    synthesizer: Synthesizer, microphone: MicrophoneModel, sentence: str, voice: str, draw: int
) -> np.ndarray:
    """The audio of one pool entry: the voice's rendering through the microphone, with the
    noise realisation of the draw."""
    clean = synthesizer.render(sentence, voice)
    return microphone.capture(
        clean, noise_generator("pool", sentence, voice, microphone.key, int(draw))
    )


@dataclasses.dataclass
class SpeechCache:
    """The two maps of the cache file, plus the voice identities recorded when building."""

    renders: dict = dataclasses.field(default_factory=dict)
    recognitions: dict = dataclasses.field(default_factory=dict)
    identities: dict = dataclasses.field(default_factory=dict)
    path: Path = SHIPPED_CACHE
    dropped: set = dataclasses.field(default_factory=set)
    """Render keys ``drop`` removed since the last save: the merge in ``save`` must not bring
    them back from the file."""
    under: SpeechCache | None = None
    """The shipped cache this one is laid over (``open_cache``), to tell which replayed
    entries are the user's own."""

    def replaces_shipped(self, key: str, decoder_key: str) -> bool:
        """Whether the entry of render key ``key`` replayed from this cache differs from the
        one the shipped cache under it would replay (or that one has none)."""
        if self.under is None:
            return False
        return self.lookup(key, decoder_key) != self.under.lookup(key, decoder_key)

    @staticmethod
    def load(path: str | Path = SHIPPED_CACHE) -> SpeechCache:
        """The cache file at ``path`` (empty if there is none); SpeechCacheError naming the
        file if it is truncated, not gzip'd JSON, or holds anything but the three maps of the
        expected types."""
        path = Path(path)
        if not path.exists():
            return SpeechCache(path=path)
        what_to_do = "delete it and run `apprentice build-speech-cache`"
        if path.resolve() == SHIPPED_CACHE.resolve():
            what_to_do = "reinstall the package (or `git checkout models/speech_cache.json.gz`)"
        if not path.is_file():
            raise SpeechCacheError(f"speech cache {path} is not a regular file; {what_to_do}")
        try:
            with gzip.open(path, "rb") as stream:
                raw = stream.read(CACHE_LIMIT + 1)  # at most this much, however it unpacks
            if len(raw) > CACHE_LIMIT:
                raise SpeechCacheError(
                    f"speech cache {path} unpacks to more than {CACHE_LIMIT // 2**20} MB, more "
                    f"than any pool needs; {what_to_do}"
                )
            data = json.loads(raw.decode("utf-8"))
        except (OSError, EOFError, ValueError) as error:  # gzip EOF, bad gzip, bad JSON
            raise SpeechCacheError(
                f"speech cache {path} is unreadable ({error}); {what_to_do}"
            ) from None
        if not isinstance(data, dict) or data.get("format") != FORMAT:
            found = data.get("format") if isinstance(data, dict) else None
            raise SpeechCacheError(
                f"speech cache {path} has format {found!r}, not {FORMAT}; {what_to_do}"
            )
        sections = ("renders", "recognitions", "identities")
        lacking = [name for name in sections if not isinstance(data.get(name), dict)]
        if lacking:
            raise SpeechCacheError(f"speech cache {path} has no {lacking[0]!r} map; {what_to_do}")
        wrong = _first_mistyped(data)
        if wrong:
            raise SpeechCacheError(f"speech cache {path}: {wrong}; {what_to_do}")
        return SpeechCache(
            renders=data["renders"],
            recognitions=data["recognitions"],
            identities=data["identities"],
            path=path,
        )

    def save(self) -> None:
        """Merge with what is on disk now (another process may have added entries; render
        keys this cache dropped stay dropped) and write the whole file atomically (a temporary
        file renamed over the old one), under a lock."""
        self.path.parent.mkdir(parents=True, exist_ok=True)
        folder = os.open(self.path.parent, os.O_RDONLY)  # the lock: no lock file left behind
        try:
            fcntl.flock(folder, fcntl.LOCK_EX)
            on_disk = SpeechCache.load(self.path)
            forgotten = {key for key in self.dropped if key not in self.renders}
            self._fill_from(on_disk)
            for key in forgotten:
                self.renders.pop(key, None)
            self._write()
            self.dropped.clear()
        finally:
            os.close(folder)

    def _fill_from(self, other: SpeechCache) -> None:
        """Add ``other``'s renders, recognitions and identities that this cache lacks (its
        own entries win)."""
        for mine, theirs in (
            (self.renders, other.renders),
            (self.recognitions, other.recognitions),
            (self.identities, other.identities),
        ):
            for key, value in theirs.items():
                mine.setdefault(key, value)

    def drop(self, key: str) -> None:
        """Forget the audio hash recorded for a render key (kept out of the file at the next
        save), so the next build renders and decodes that entry again."""
        self.renders.pop(key, None)
        self.dropped.add(key)

    def _write(self) -> None:
        data = {
            "format": FORMAT,
            "identities": dict(sorted(self.identities.items())),
            "renders": dict(sorted(self.renders.items())),
            "recognitions": dict(sorted(self.recognitions.items())),
        }
        raw = io.BytesIO()
        with gzip.GzipFile(filename="", fileobj=raw, mode="wb", mtime=0) as stream:
            stream.write(json.dumps(data, separators=(",", ":")).encode())
        write_atomically(self.path, raw.getvalue())

    def identity(self, voice: str, synthesizer: Synthesizer) -> str:
        """The voice's identity now (for recordings: their content, read again), or, where it
        cannot be told here (flite missing), the one recorded when the cache was built."""
        if voice.startswith("recordings:"):
            return synthesizer.identity(voice)
        current = voice_identity(voice) or self.identities.get(voice)
        if current is None:
            raise SpeechCacheError(
                f"voice {voice}: its engine is not installed here and the "
                f"speech cache {self.path} has never seen it"
            )
        return current

    def lookup(self, key: str, decoder_key: str) -> Recognition | None:
        audio = self.renders.get(key)
        if audio is None:
            return None
        entry = self.recognitions.get(f"{decoder_key}/{audio}")
        if entry is None:
            return None
        return Recognition(hypotheses=tuple(entry["h"]), failure=int(entry["f"]))

    def store(self, key: str, audio: str, decoder_key: str, recognition: Recognition) -> None:
        self.renders[key] = audio
        self.recognitions[f"{decoder_key}/{audio}"] = {
            "h": list(recognition.hypotheses),
            "f": recognition.failure,
        }


def _first_mistyped(data: dict) -> str | None:
    """What is wrong with the first entry of a wrong type in a cache file's maps, or None.
    renders and identities map text to text; a recognition is {"h": [text, ...], "f": a
    failure code of ``audio.FAILURE_NAMES``}."""
    for section in ("renders", "identities"):
        for key, value in data[section].items():
            if not isinstance(value, str):
                return f"{section}[{key!r}] = {value!r} is not text"
    for key, entry in data["recognitions"].items():
        if not (
            isinstance(entry, dict)
            and set(entry) == {"h", "f"}
            and isinstance(entry["h"], list)
            and all(isinstance(h, str) for h in entry["h"])
            and isinstance(entry["f"], int)
            and not isinstance(entry["f"], bool)
            and entry["f"] in FAILURE_NAMES
        ):
            return (
                f'recognitions[{key!r}] = {entry!r} is not {{"h": [hypotheses], "f": failure '
                f"code}} (the codes are {min(FAILURE_NAMES)} to {max(FAILURE_NAMES)})"
            )
    return None


def user_cache_path() -> Path:
    """The user's own speech cache: ``$XDG_CACHE_HOME/apprentice/speech_cache.json.gz``, or
    ``~/.cache/apprentice/...`` where XDG_CACHE_HOME is unset or not absolute (as the XDG base
    directory specification says)."""
    folder = os.environ.get("XDG_CACHE_HOME", "")
    base = Path(folder) if folder and Path(folder).is_absolute() else Path.home() / ".cache"
    return base / "apprentice" / CACHE_NAME


def open_cache(path: str | Path | None = None) -> SpeechCache:
    """The speech cache to read and extend: the file at ``path`` alone; or, for None, the
    shipped cache's entries with the user's cache (``user_cache_path``) over them, saved to
    the user's cache, never to the package."""
    if path is not None:
        return SpeechCache.load(path)
    shipped, user = SpeechCache.load(SHIPPED_CACHE), SpeechCache.load(user_cache_path())
    replacing = sum(
        1
        for section in ("renders", "recognitions")
        for key, value in getattr(user, section).items()
        if getattr(shipped, section).get(key, value) != value
    )
    if replacing and user.path not in _SAID_REPLACING:
        _SAID_REPLACING.add(user.path)
        print(
            f"speech cache: {replacing} entries of {user.path} replace shipped ones; runs that "
            f"replay them record it (summary.json: speech_cache)",
            file=sys.stderr,
        )
    user._fill_from(shipped)
    user.under = shipped
    return user


_SAID_REPLACING: set[Path] = set()
"""User caches whose replacing entries this process has already said (once is enough)."""


@dataclasses.dataclass(frozen=True)
class PoolEntry:
    sentence: int
    voice: int
    draw: int


def pool_entries(instructions: Instructions, voices: Sequence[str], draws: int) -> list[PoolEntry]:
    return [
        PoolEntry(s, v, d)
        for s in range(len(instructions.sentences))
        for v in range(len(voices))
        for d in range(draws)
    ]


def build_pool(
    cache: SpeechCache,
    instructions: Instructions,
    voices: Sequence[str],
    microphone: MicrophoneModel,
    draws: int,
    decoder: SpeechDecoder,
    synthesizer: Synthesizer,
    progress: Callable[[Iterable], Iterable] = iter,
    entries: Sequence[PoolEntry] | None = None,
) -> int:
    """Render and decode every pool entry the cache lacks; return how many were decoded."""
    decoded = 0
    for voice in voices:
        try:
            cache.identities[voice] = cache.identity(voice, synthesizer)
        except SpeechCacheError:
            synthesizer.engine(voice)  # raises the VoiceError that says how to install it
            raise
    for entry in progress(
        entries if entries is not None else pool_entries(instructions, voices, draws)
    ):
        sentence, voice = instructions.sentences[entry.sentence], voices[entry.voice]
        key = render_key(sentence, voice, cache.identities[voice], microphone.key, entry.draw)
        if cache.lookup(key, decoder.settings_key) is not None:
            continue
        audio = render_entry(synthesizer, microphone, sentence, voice, entry.draw)
        digest = audio_hash(audio)
        known = cache.recognitions.get(f"{decoder.settings_key}/{digest}")
        if known is not None:
            cache.renders[key] = digest
            continue
        cache.store(key, digest, decoder.settings_key, decoder.decode(audio))
        decoded += 1
    return decoded


def verify_pool(
    cache: SpeechCache,
    instructions: Instructions,
    voices: Sequence[str],
    microphone: MicrophoneModel,
    entries: Sequence[PoolEntry],
    synthesizer: Synthesizer,
) -> list[PoolEntry]:
    """Re-render ``entries`` and return those whose audio no longer hashes as recorded (their
    render key is then dropped, so the next build decodes them again). Entries of voices that
    do not render bit-exact (espeak-ng, see ``voices.renders_bit_exact``) are not checked:
    their audio differs at every rendering, and the cache replays them by render key."""
    stale = []
    for entry in entries:
        sentence, voice = instructions.sentences[entry.sentence], voices[entry.voice]
        if not renders_bit_exact(voice):
            continue
        key = render_key(
            sentence, voice, cache.identity(voice, synthesizer), microphone.key, entry.draw
        )
        recorded = cache.renders.get(key)
        audio = audio_hash(render_entry(synthesizer, microphone, sentence, voice, entry.draw))
        if recorded is not None and recorded != audio:
            cache.drop(key)
            stale.append(entry)
    return stale


@dataclasses.dataclass(frozen=True)
class ReplayTable:
    """What the robot hears for every pool entry, as arrays indexed [sentence, voice, draw]:
    the matched sentence and its class (-1 none), the confidence, the failure code and the raw
    n-best list; ``intended[s]`` is the class sentence s asks for."""

    sentence: np.ndarray
    action: np.ndarray
    confidence: np.ndarray
    failure: np.ndarray
    hypotheses: np.ndarray
    intended: np.ndarray
    replayed_sha256: str = ""
    """SHA-256 of every replayed entry in pool order (render key, audio hash, n-best list,
    failure code): equal for two runs exactly when they replayed the same recognitions."""
    user_entries: int = 0
    """How many replayed entries came from the user's cache where the shipped one differs."""

    @property
    def correct(self) -> np.ndarray:
        return self.action == self.intended[:, None, None]

    @property
    def sentence_accuracy(self) -> float:
        """The fraction of pool entries heard as the class they ask for (S_acc by class)."""
        return float(np.mean(self.correct))


def replay_table(
    cache: SpeechCache,
    instructions: Instructions,
    voices: Sequence[str],
    microphone_key: str,
    draws: int,
    decoder_key: str,
    matcher: PhoneticMatcher,
    synthesizer: Synthesizer | None = None,
) -> ReplayTable:
    """The recognitions of a whole pool, matched; SpeechCacheError naming what is missing."""
    shape = (len(instructions.sentences), len(voices), draws)
    action = np.full(shape, -1, dtype=np.int64)
    matched = np.full(shape, -1, dtype=np.int64)
    confidence = np.zeros(shape)
    failure = np.zeros(shape, dtype=np.int64)
    hypotheses = np.empty(shape, dtype=object)
    synthesizer = synthesizer or shared_synthesizer(instructions)
    identities = [cache.identity(v, synthesizer) for v in voices]
    missing, user_entries, replayed = 0, 0, hashlib.sha256()
    for entry in pool_entries(instructions, voices, draws):
        sentence = instructions.sentences[entry.sentence]
        key = render_key(
            sentence, voices[entry.voice], identities[entry.voice], microphone_key, entry.draw
        )
        recognition = cache.lookup(key, decoder_key)
        if recognition is None:
            missing += 1
            continue
        record = [key, cache.renders[key], list(recognition.hypotheses), recognition.failure]
        replayed.update(json.dumps(record).encode() + b"\n")
        user_entries += cache.replaces_shipped(key, decoder_key)
        index = (entry.sentence, entry.voice, entry.draw)
        hypotheses[index] = recognition.hypotheses
        if recognition.failure != FAILURE_NONE:
            failure[index] = recognition.failure
            continue
        match = matcher.match(recognition.hypotheses)
        action[index] = match.action
        matched[index] = match.sentence
        confidence[index] = match.confidence
        if match.rejected:
            failure[index] = FAILURE_REJECTED
    if missing:
        raise SpeechCacheError(
            f"the speech cache {cache.path} lacks {missing} of {action.size} recognitions for "
            f"microphone {microphone_key.split('/', 1)[1]} with voices {', '.join(voices)} and "
            f"{draws} noise draws; run `apprentice build-speech-cache` with the same settings"
        )
    return ReplayTable(
        sentence=matched,
        action=action,
        confidence=confidence,
        failure=failure,
        hypotheses=hypotheses,
        intended=np.asarray(instructions.classes),
        replayed_sha256=replayed.hexdigest(),
        user_entries=user_entries,
    )
