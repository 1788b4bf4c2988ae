"""What a microphone at a placement hears of a spoken sentence: room, noise, polar pattern, device.

For a profile of ``models/microphones.yaml`` (physically motivated emulations of the paper's five
microphones, not measurements) and a placement, ``MicrophoneModel`` simulates once the room
impulse responses from the talker and from a background noise source to the microphone aimed at
the talker (pyroomacoustics image sources, the microphone's first-order polar pattern);
``capture`` then turns a clean 16 kHz waveform into the 16-bit signal the device would deliver,
with noise drawn from a generator the caller seeds. A boundary microphone (the UB1, lying on the
table) gets the pressure-zone gain in its impulse responses: the direct part times 2, the rest
times sqrt(2). The signal chain and the physics of that gain: docs/speech.md ("Microphones").
"""

from __future__ import annotations

import dataclasses
import functools
import hashlib
import json
import typing
from pathlib import Path

import numpy as np

from apprentice.models import MODELS_DIR
from apprentice.models.paper_numbers import MICROPHONES, PLACEMENTS
from apprentice.systems.errors import ApprenticeError
from apprentice.systems.speech.audio import SAMPLE_RATE, pcm16
from apprentice.systems.yaml_file import read_yaml_file

DEFAULT_PROFILES = MODELS_DIR / "microphones.yaml"

PATTERNS = {
    "omni": 1.0,
    "subcardioid": 0.7,
    "cardioid": 0.5,
    "supercardioid": 0.37,
    "hypercardioid": 0.25,
}
"""First-order polar patterns as p in g(theta) = p + (1 - p) cos(theta)."""
NOISE_COLOURS = ("pink", "white")
MOUNTINGS = ("free_field", "boundary")
BOUNDARY_DIRECT_GAIN = 2.0
"""Pressure doubling of the direct sound at a rigid boundary (+6.02 dB)."""
BOUNDARY_DIFFUSE_GAIN = np.sqrt(2.0)
"""Amplitude gain of the reverberant sound at a rigid boundary: its mean-square pressure doubles
(+3.01 dB)."""
REFERENCE_PRESSURE_PA = 20e-6
LEAD_IN_S = 0.3
TAIL_S = 0.4
RENDERER_VERSION = 2
"""Bumped whenever the signal chain below changes what it produces (part of cache keys)."""


class MicrophoneError(ApprenticeError, ValueError):
    """A profile file is malformed or names an unknown microphone or placement."""


@dataclasses.dataclass(frozen=True)
class RoomProfile:
    dimensions_m: tuple[float, float, float]
    rt60_s: float
    max_image_order: int
    talker_m: tuple[float, float, float]
    speech_level_db_spl_at_1m: float
    noise_source_m: tuple[float, float, float]
    noise_level_db_spl_at_1m: float
    noise_colour: str
    recording_level_dbfs: float


@dataclasses.dataclass(frozen=True)
class MicrophoneProfile:
    name: str
    description: str
    pattern: str
    mounting: str
    low_cut_hz: float
    high_cut_hz: float
    self_noise_dba: float
    converter_noise_dbfs: float
    normal_distance_m: float

    def distance(self, placement: str) -> float:
        return self.normal_distance_m if placement == "normal" else 1.0


@dataclasses.dataclass(frozen=True)
class Profiles:
    room: RoomProfile
    microphones: dict
    source: str
    content_key: str
    """A hash of the file's data: changes whenever any value that shapes the audio does."""


def _fields(cls, data: dict, where: str) -> dict:
    if not isinstance(data, dict):
        raise MicrophoneError(f"{where} must be a mapping of field: value")
    names = [f.name for f in dataclasses.fields(cls) if f.name != "name"]
    unknown = sorted(set(data) - set(names))
    missing = sorted(set(names) - set(data))
    if unknown or missing:
        raise MicrophoneError(f"{where}: unknown keys {unknown} / missing keys {missing}")
    values = {}
    for field in dataclasses.fields(cls):
        if field.name == "name":
            continue
        value = data[field.name]
        if field.type in ("float", float):
            if not _is_number(value):
                raise MicrophoneError(f"{where}.{field.name} = {value!r} must be a number")
            value = float(value)
        elif field.type in ("int", int):
            if not isinstance(value, int) or isinstance(value, bool):
                raise MicrophoneError(f"{where}.{field.name} = {value!r} must be a whole number")
        elif field.type in ("str", str):
            if not isinstance(value, str):
                raise MicrophoneError(f"{where}.{field.name} = {value!r} must be text")
        elif "tuple" in str(field.type):
            if not (
                isinstance(value, list) and len(value) == 3 and all(_is_number(v) for v in value)
            ):
                raise MicrophoneError(f"{where}.{field.name} = {value!r} must be [x, y, z]")
            value = tuple(float(v) for v in value)
        values[field.name] = value
    return values


def _is_number(value) -> bool:
    return isinstance(value, (int, float)) and not isinstance(value, bool)


def load_profiles(path: str | Path = DEFAULT_PROFILES) -> Profiles:
    """Read and check the microphone profiles; MicrophoneError naming the bad entry."""
    return _load_profiles(str(Path(path).resolve()))


@functools.lru_cache(maxsize=4)
def _load_profiles(path: str) -> Profiles:
    data = read_yaml_file(path, MicrophoneError, "microphone profile file")
    if not isinstance(data, dict) or set(data) != {"room", "microphones"}:
        raise MicrophoneError(f"{path}: expected the two sections room and microphones")
    if not isinstance(data["microphones"], dict):
        raise MicrophoneError(f"{path}: microphones must map each microphone's name to its profile")
    room = RoomProfile(**_fields(RoomProfile, data["room"], f"{path}: room"))
    if room.noise_colour not in NOISE_COLOURS:
        raise MicrophoneError(
            f"{path}: room.noise_colour = {room.noise_colour!r} must be one "
            f"of {', '.join(NOISE_COLOURS)}"
        )
    microphones = {}
    for name in MICROPHONES:
        if name not in data["microphones"]:
            raise MicrophoneError(f"{path}: microphone {name!r} is missing")
        profile = MicrophoneProfile(
            name=name,
            **_fields(MicrophoneProfile, data["microphones"][name], f"{path}: microphones.{name}"),
        )
        if profile.pattern not in PATTERNS:
            raise MicrophoneError(
                f"{path}: microphones.{name}.pattern = {profile.pattern!r} "
                f"must be one of {', '.join(PATTERNS)}"
            )
        if profile.mounting not in MOUNTINGS:
            raise MicrophoneError(
                f"{path}: microphones.{name}.mounting = "
                f"{profile.mounting!r} must be one of {', '.join(MOUNTINGS)}"
            )
        if not 0 < profile.low_cut_hz < profile.high_cut_hz:
            raise MicrophoneError(f"{path}: microphones.{name}: need 0 < low_cut_hz < high_cut_hz")
        if not 0.01 <= profile.normal_distance_m <= 1.0:
            raise MicrophoneError(
                f"{path}: microphones.{name}.normal_distance_m must be between 0.01 and 1 m"
            )
        microphones[name] = profile
    key = hashlib.sha256(json.dumps([data, RENDERER_VERSION], sort_keys=True).encode())
    return Profiles(
        room=room, microphones=microphones, source=path, content_key=key.hexdigest()[:16]
    )


def microphone_key(microphone: str, placement: str, profiles: Profiles | None = None) -> str:
    """What identifies a microphone at a placement in cache keys: the profile file's content
    key, the microphone and the placement (``MicrophoneModel.key``, without simulating a
    room)."""
    return f"{(profiles or load_profiles()).content_key}/{microphone}/{placement}"


def _boundary(full: np.ndarray, direct: np.ndarray) -> np.ndarray:
    """An impulse response with the pressure-zone gain: the direct part doubled, the rest
    (the reflections, the reverberant field) times sqrt(2)."""
    direct = np.pad(direct, (0, max(len(full) - len(direct), 0)))[: len(full)]
    return BOUNDARY_DIRECT_GAIN * direct + BOUNDARY_DIFFUSE_GAIN * (full - direct)


def _spl_to_pa(level_db: float) -> float:
    return REFERENCE_PRESSURE_PA * 10 ** (level_db / 20)


def _coloured_noise(rng: np.random.Generator, n: int, colour: str) -> np.ndarray:
    """Unit-RMS noise: white, or pink (power falling as 1/f above 20 Hz)."""
    white = rng.standard_normal(n)
    if colour == "pink":
        spectrum = np.fft.rfft(white)
        frequencies = np.fft.rfftfreq(n, 1.0 / SAMPLE_RATE)
        spectrum /= np.sqrt(np.maximum(frequencies, 20.0))
        white = np.fft.irfft(spectrum, n)
    return white / (np.sqrt(np.mean(white**2)) + 1e-20)


def _active_rms(samples: np.ndarray) -> float:
    """RMS over the frames within 40 dB of the loudest (speech level, pauses left out); 1 for
    all-zero samples (nothing to scale: the microphone then hears the room alone)."""
    frame = 320
    if not np.any(samples):
        return 1.0
    usable = samples[: max(len(samples) // frame, 1) * frame]
    if len(usable) < frame:
        return float(np.sqrt(np.mean(samples**2)) + 1e-20)
    energy = np.mean(usable.reshape(-1, frame) ** 2, axis=1)
    active = energy[energy > energy.max() * 1e-4]
    return float(np.sqrt(np.mean(active)) + 1e-20)


class MicrophoneModel:
    """One microphone at one placement in the room (plain Python, no Drake)."""

    def __init__(self, microphone: str, placement: str, profiles: Profiles | None = None):
        profiles = profiles or load_profiles()
        if microphone not in profiles.microphones:
            raise MicrophoneError(
                f"unknown microphone {microphone!r}; choose one of {', '.join(MICROPHONES)}"
            )
        if placement not in PLACEMENTS:
            raise MicrophoneError(
                f"unknown placement {placement!r}; choose one of {', '.join(PLACEMENTS)}"
            )
        self.profile: MicrophoneProfile = profiles.microphones[microphone]
        self.placement = placement
        self.room = profiles.room
        self.key = microphone_key(microphone, placement, profiles)
        self._speech_rir, self._noise_rir = self._impulse_responses()
        self._filter = self._response_filter()
        self._gain = self._input_gain()

    def _impulse_responses(self) -> tuple[np.ndarray, np.ndarray]:
        """The impulse responses from the talker and from the noise source to the microphone
        (pascal at the capsule per pascal at 1 m from the source), with the pressure-zone gain
        of a boundary microphone (docs/speech.md)."""
        speech, noise = self._simulate(self.room.max_image_order)
        if self.profile.mounting == "boundary":
            # Order 0 is the direct path alone, through the same fractional-delay filter, so
            # full - direct is exactly the reflected (reverberant) part.
            direct_speech, direct_noise = self._simulate(0)
            speech, noise = (_boundary(speech, direct_speech), _boundary(noise, direct_noise))
        return speech, noise

    def _simulate(self, max_order: int) -> tuple[np.ndarray, np.ndarray]:
        import pyroomacoustics as pra
        from pyroomacoustics.directivities import CardioidFamily, DirectionVector

        room = self.room
        absorption, order = pra.inverse_sabine(room.rt60_s, list(room.dimensions_m))
        shoebox = pra.ShoeBox(
            list(room.dimensions_m),
            fs=SAMPLE_RATE,
            materials=pra.Material(absorption),
            max_order=min(order, max_order),
            air_absorption=False,
        )
        shoebox.add_source(list(room.talker_m))
        shoebox.add_source(list(room.noise_source_m))
        position = np.asarray(room.talker_m) + np.array(
            [self.profile.distance(self.placement), 0.0, 0.0]
        )
        aimed_at_talker = DirectionVector(azimuth=180.0, colatitude=90.0, degrees=True)
        shoebox.add_microphone(
            list(position),
            directivity=CardioidFamily(
                orientation=aimed_at_talker, p=PATTERNS[self.profile.pattern]
            ),
        )
        shoebox.compute_rir()
        return (
            np.asarray(shoebox.rir[0][0], dtype=np.float64),
            np.asarray(shoebox.rir[0][1], dtype=np.float64),
        )

    def _response_filter(self):
        from scipy.signal import butter

        nyquist = SAMPLE_RATE / 2
        high = min(self.profile.high_cut_hz, 0.95 * nyquist)
        return butter(
            2, [self.profile.low_cut_hz, high], btype="bandpass", fs=SAMPLE_RATE, output="sos"
        )

    def _input_gain(self) -> float:
        """Digital full scale per pascal, set so that speech at the normal placement records
        at the room's recording level (what a user does once with the input gain knob), on the
        direct sound as this microphone receives it (doubled on a boundary)."""
        distance = self.profile.normal_distance_m
        speech_at_normal = _spl_to_pa(self.room.speech_level_db_spl_at_1m) / distance
        if self.profile.mounting == "boundary":
            speech_at_normal *= BOUNDARY_DIRECT_GAIN
        return 10 ** (self.room.recording_level_dbfs / 20) / speech_at_normal

    def capture(self, clean: np.ndarray, rng: np.random.Generator) -> np.ndarray:
        """The 16-bit signal (as float32 in [-1, 1]) the microphone delivers for ``clean``
        (16 kHz mono), with the noise realisation drawn from ``rng``."""
        from scipy.signal import fftconvolve, sosfilt

        room = self.room
        lead, tail = int(LEAD_IN_S * SAMPLE_RATE), int(TAIL_S * SAMPLE_RATE)
        voice = np.concatenate([np.zeros(lead), np.asarray(clean, np.float64), np.zeros(tail)])
        # Pressure at 1 m from the mouth; the impulse responses carry the 1/r spreading.
        voice *= _spl_to_pa(room.speech_level_db_spl_at_1m) / _active_rms(clean)
        n = len(voice)
        pressure = fftconvolve(voice, self._speech_rir)[:n]
        noise = _coloured_noise(rng, n + len(self._noise_rir), room.noise_colour)
        noise *= _spl_to_pa(room.noise_level_db_spl_at_1m)
        pressure += fftconvolve(noise, self._noise_rir)[len(self._noise_rir) :][:n]
        pressure += _spl_to_pa(self.profile.self_noise_dba) * rng.standard_normal(n)
        pressure = sosfilt(self._filter, pressure)
        digital = pressure * self._gain
        digital += 10 ** (self.profile.converter_noise_dbfs / 20) * rng.standard_normal(n)
        return pcm16(digital).astype(np.float32) / 32768.0


@functools.lru_cache(maxsize=16)
def shared_model(microphone: str, placement: str) -> MicrophoneModel:
    """One model per microphone and placement and process (the room is simulated once)."""
    return MicrophoneModel(microphone, placement)


def noise_generator(*key_parts: typing.Any) -> np.random.Generator:
    """A generator seeded by a stable hash of ``key_parts`` (a noise draw's identity)."""
    digest = hashlib.sha256(json.dumps(key_parts, sort_keys=True, default=str).encode()).digest()
    return np.random.default_rng(int.from_bytes(digest[:8], "little"))
