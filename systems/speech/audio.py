"""Audio in the recogniser's format (16 kHz mono float32 in [-1, 1]), and what is wrong with it.

Everything that reaches the recogniser is converted first: any sample rate and channel count is
resampled to 16 kHz mono. ``diagnose`` names why a waveform cannot carry an instruction (no
samples, NaN, silence, clipping, too short, white noise); a recogniser reports such audio as
nothing understood with that reason instead of decoding it. ``read_wav`` raises AudioError
naming the file, for commands that must refuse a bad recording.
"""

from __future__ import annotations

import hashlib
from pathlib import Path

import numpy as np

from apprentice.systems.errors import ApprenticeError

SAMPLE_RATE = 16_000
"""What the recogniser's acoustic model was trained on."""

MIN_INPUT_RATE = 8_000
"""Below this a recording cannot hold the speech band the recogniser needs."""

MIN_DURATION_S = 0.25
MAX_INPUT_RATE = 192_000
"""The highest rate of common audio interfaces; a header above it is refused before anything is
read or resampled (a crafted rate of 2**31 - 1 Hz would ask the resampler for hundreds of GiB)."""
MAX_DURATION_S = 30.0
"""An instruction lasts a few seconds; longer recordings are refused before they are read."""
MAX_CHANNELS = 8
MAX_POLYPHASE_FACTOR = 1000
"""Rates whose ratio to 16 kHz reduces to a fraction with a term above this (e.g. 44101 Hz:
16000/44101) are resampled through the FFT, whose cost is bounded by the length, instead of a
polyphase filter of ~20 x that many taps."""
SILENCE_PEAK = 10 ** (-60 / 20)
"""A waveform whose peak stays under -60 dBFS is silent."""
CLIPPED_FRACTION = 0.01
"""More than 1 % of samples at full scale: the recording is clipped."""
NOISE_FLATNESS = 0.35
"""Spectral flatness (geometric over arithmetic mean power) above this: steady broadband noise,
not speech (white noise is about 0.56, clean or noisy speech well under 0.3)."""

# Why nothing was understood (HeardInstruction.failure); 0 = understood or nothing said.
FAILURE_NONE = 0
FAILURE_UNREADABLE = 1
FAILURE_WRONG_RATE = 2
FAILURE_INVALID_SAMPLES = 3
FAILURE_SILENT = 4
FAILURE_CLIPPED = 5
FAILURE_TOO_SHORT = 6
FAILURE_NOISE = 7
FAILURE_NOTHING_RECOGNISED = 8
FAILURE_REJECTED = 9
FAILURE_OVER_LIMITS = 10
FAILURE_NAMES = {
    FAILURE_NONE: "none",
    FAILURE_UNREADABLE: "unreadable or truncated audio",
    FAILURE_WRONG_RATE: f"sample rate under {MIN_INPUT_RATE} Hz",
    FAILURE_INVALID_SAMPLES: "NaN or infinite samples",
    FAILURE_SILENT: "silence (peak under -60 dBFS)",
    FAILURE_CLIPPED: "clipped (over 1 % of samples at full scale)",
    FAILURE_TOO_SHORT: f"shorter than {MIN_DURATION_S} s",
    FAILURE_NOISE: "broadband noise, no speech",
    FAILURE_NOTHING_RECOGNISED: "the recogniser heard no words",
    FAILURE_REJECTED: "confidence under the rejection threshold",
    FAILURE_OVER_LIMITS: (
        f"over the limits (at most {MAX_INPUT_RATE} Hz, {MAX_DURATION_S:g} s, "
        f"{MAX_CHANNELS} channels)"
    ),
}


class AudioError(ApprenticeError, ValueError):
    """A recording cannot be used; the message names the file and the reason."""


class AudioLimitError(AudioError):
    """A recording's header announces a rate, length or channel count over the limits."""


def to_recognizer_format(samples: np.ndarray, rate: int) -> np.ndarray:
    """Mono float32 at 16 kHz: channels averaged, integer PCM scaled to [-1, 1], resampled.

    ``samples`` is (n,) or (n, channels); the rate must be at least ``MIN_INPUT_RATE``.
    """
    from scipy.signal import resample_poly

    data = np.asarray(samples)
    if np.issubdtype(data.dtype, np.integer):
        data = data.astype(np.float64) / float(np.iinfo(data.dtype).max + 1)
    data = data.astype(np.float64)
    if data.ndim == 2:
        data = data.mean(axis=1)
    if rate < MIN_INPUT_RATE:
        raise ValueError(f"sample rate {rate} Hz is under {MIN_INPUT_RATE} Hz")
    if rate > MAX_INPUT_RATE:
        raise ValueError(f"sample rate {rate} Hz is over {MAX_INPUT_RATE} Hz")
    if rate != SAMPLE_RATE and data.size:
        divisor = int(np.gcd(int(rate), SAMPLE_RATE))
        up, down = SAMPLE_RATE // divisor, int(rate) // divisor
        if max(up, down) <= MAX_POLYPHASE_FACTOR:
            data = resample_poly(data, up, down)
        else:
            from scipy.signal import resample

            data = resample(data, max(round(len(data) * SAMPLE_RATE / rate), 1))
    return data.astype(np.float32)


def spectral_flatness(samples: np.ndarray) -> float:
    """Geometric over arithmetic mean of the power spectrum, the median over the loudest third
    of 32 ms frames (pauses between words hold only background noise and are left out)."""
    frame = 512
    usable = samples[: len(samples) // frame * frame].reshape(-1, frame).astype(np.float64)
    if usable.size == 0:
        return 0.0
    energy = np.mean(usable**2, axis=1)
    loudest = usable[energy >= np.quantile(energy, 2 / 3)]
    power = np.abs(np.fft.rfft(loudest * np.hanning(frame), axis=1)[:, 1:]) ** 2 + 1e-20
    flatness = np.exp(np.mean(np.log(power), axis=1)) / np.mean(power, axis=1)
    return float(np.median(flatness))


def diagnose(samples: np.ndarray | None, rate: int = SAMPLE_RATE) -> int:
    """The failure code of a waveform that cannot carry an instruction, or FAILURE_NONE."""
    if samples is None or len(samples) == 0:
        return FAILURE_UNREADABLE
    if rate < MIN_INPUT_RATE:
        return FAILURE_WRONG_RATE
    if rate > MAX_INPUT_RATE or len(samples) > MAX_DURATION_S * rate:
        return FAILURE_OVER_LIMITS
    samples = np.asarray(samples, dtype=np.float64)
    if not np.all(np.isfinite(samples)):
        return FAILURE_INVALID_SAMPLES
    if len(samples) < MIN_DURATION_S * rate:
        return FAILURE_TOO_SHORT
    peak = float(np.max(np.abs(samples)))
    if peak < SILENCE_PEAK:
        return FAILURE_SILENT
    if np.mean(np.abs(samples) >= 0.999) > CLIPPED_FRACTION:
        return FAILURE_CLIPPED
    if spectral_flatness(samples) > NOISE_FLATNESS:
        return FAILURE_NOISE
    return FAILURE_NONE


def _check_wav_length(path: Path) -> None:
    """AudioError if a RIFF/WAV file holds fewer sample bytes than its header announces (a
    truncated download or an interrupted recording, which soundfile would read silently)."""
    with open(path, "rb") as stream:
        header = stream.read(12)
        if len(header) < 12 or header[:4] != b"RIFF" or header[8:12] != b"WAVE":
            return
        while True:
            chunk = stream.read(8)
            if len(chunk) < 8:
                return
            size = int.from_bytes(chunk[4:8], "little")
            if chunk[:4] == b"data":
                held = Path(path).stat().st_size - stream.tell()
                if size != 0xFFFFFFFF and held < size:
                    raise AudioError(
                        f"{path}: truncated: the header announces {size} bytes of "
                        f"samples, the file holds {held}; record or copy it again"
                    )
                return
            stream.seek(size + (size & 1), 1)


def _check_limits(path: str | Path, rate: int, frames: int, channels: int) -> None:
    """AudioLimitError naming the file and the limit if the header announces a rate, length or
    channel count over ``MAX_INPUT_RATE``, ``MAX_DURATION_S``, ``MAX_CHANNELS``."""
    if rate > MAX_INPUT_RATE:
        raise AudioLimitError(
            f"{path}: refused: sample rate {rate} Hz is over the limit of "
            f"{MAX_INPUT_RATE} Hz; resample it (16 kHz is what the "
            "recogniser uses)"
        )
    if rate > 0 and frames / rate > MAX_DURATION_S:
        raise AudioLimitError(
            f"{path}: refused: {frames / rate:.1f} s long, over the limit of "
            f"{MAX_DURATION_S:g} s; cut it to the instruction"
        )
    if channels > MAX_CHANNELS:
        raise AudioLimitError(
            f"{path}: refused: {channels} channels, over the limit of "
            f"{MAX_CHANNELS}; mix it down to mono"
        )


def read_wav(path: str | Path) -> tuple[np.ndarray, int]:
    """A sound file's samples (float64, (n,) or (n, channels)) and rate; AudioError naming the
    file if it cannot be read or is truncated, AudioLimitError if its header announces more
    than the limits (checked before any sample is read)."""
    import soundfile

    if Path(path).is_file():
        _check_wav_length(Path(path))
    try:
        info = soundfile.info(str(path))
    except (RuntimeError, OSError, ValueError) as error:
        raise AudioError(f"{path}: cannot read audio ({error}); give a WAV or FLAC file") from None
    _check_limits(path, int(info.samplerate), int(info.frames), int(info.channels))
    try:
        data, rate = soundfile.read(str(path), dtype="float64", always_2d=False)
    except (RuntimeError, OSError, ValueError) as error:
        raise AudioError(f"{path}: cannot read audio ({error}); give a WAV or FLAC file") from None
    return data, int(rate)


def load_recording(path: str | Path) -> np.ndarray:
    """A recording converted to 16 kHz mono, refused (AudioError naming the file) if it is
    unreadable, at a rate under 8 kHz, silent, clipped, too short or not finite."""
    data, rate = read_wav(path)
    if rate < MIN_INPUT_RATE:
        raise AudioError(f"{path}: {FAILURE_NAMES[FAILURE_WRONG_RATE]} (it is {rate} Hz)")
    if data.size == 0:
        raise AudioError(f"{path}: {FAILURE_NAMES[FAILURE_UNREADABLE]} (no samples)")
    samples = to_recognizer_format(data, rate)
    failure = diagnose(samples)
    if failure in (FAILURE_INVALID_SAMPLES, FAILURE_SILENT, FAILURE_CLIPPED, FAILURE_TOO_SHORT):
        raise AudioError(f"{path}: refused: {FAILURE_NAMES[failure]}; record it again")
    return samples


def pcm16(samples: np.ndarray) -> np.ndarray:
    """Float samples as 16-bit PCM (clipped at full scale), what a sound card delivers."""
    return np.clip(np.round(np.asarray(samples, dtype=np.float64) * 32768.0), -32768, 32767).astype(
        np.int16
    )


def audio_hash(samples: np.ndarray) -> str:
    """The content hash of a waveform, as the 16-bit PCM the recogniser decodes."""
    return hashlib.sha256(pcm16(samples).tobytes()).hexdigest()[:32]
