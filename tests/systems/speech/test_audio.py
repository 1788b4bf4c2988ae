import numpy as np
import pytest
import soundfile

from apprentice.systems.speech import audio
from apprentice.systems.speech.audio import AudioError, diagnose, load_recording, read_wav


def _speechlike(seconds=1.0, rate=16_000):
    """A voiced, harmonic signal with a syllable envelope (not flat like noise)."""
    t = np.arange(int(seconds * rate)) / rate
    voiced = sum(np.sin(2 * np.pi * 120 * k * t) / k for k in range(1, 15))
    envelope = 0.5 + 0.5 * np.sin(2 * np.pi * 4 * t)
    return (0.3 * voiced / np.max(np.abs(voiced)) * envelope).astype(np.float32)


def test_speech_like_audio_passes():
    assert diagnose(_speechlike()) == audio.FAILURE_NONE


@pytest.mark.parametrize("samples, failure", [
    (None, audio.FAILURE_UNREADABLE),
    (np.zeros(0), audio.FAILURE_UNREADABLE),
    (np.zeros(16_000), audio.FAILURE_SILENT),
    (np.full(16_000, np.nan), audio.FAILURE_INVALID_SAMPLES),
    (np.ones(1000) * 0.1, audio.FAILURE_TOO_SHORT),
    (np.clip(_speechlike() * 20, -1, 1), audio.FAILURE_CLIPPED),
    (np.random.default_rng(0).standard_normal(32_000) * 0.1, audio.FAILURE_NOISE),
])
def test_bad_audio_is_diagnosed(samples, failure):
    assert diagnose(samples) == failure


def test_too_low_rate_is_diagnosed():
    assert diagnose(_speechlike(rate=4000), rate=4000) == audio.FAILURE_WRONG_RATE


def test_any_rate_and_channel_count_becomes_16k_mono(tmp_path):
    stereo = np.stack([_speechlike(rate=44_100)] * 2, axis=1)
    path = tmp_path / "stereo.wav"
    soundfile.write(path, stereo, 44_100, subtype="PCM_16")
    samples = load_recording(path)
    assert samples.ndim == 1 and samples.dtype == np.float32
    assert abs(len(samples) - 16_000) <= 1


@pytest.mark.parametrize("name, samples, reason", [
    ("silent.wav", np.zeros(16_000), "silence"),
    ("clipped.wav", np.clip(_speechlike() * 20, -1, 1), "clipped"),
    ("short.wav", _speechlike(0.1), "shorter"),
])
def test_bad_recordings_are_refused_naming_the_file(tmp_path, name, samples, reason):
    path = tmp_path / name
    soundfile.write(path, samples, 16_000)
    with pytest.raises(AudioError, match=f"{name}.*{reason}"):
        load_recording(path)


def test_truncated_and_unreadable_files_name_the_file(tmp_path):
    whole = tmp_path / "whole.wav"
    soundfile.write(whole, _speechlike(), 16_000, subtype="PCM_16")
    truncated = tmp_path / "truncated.wav"
    truncated.write_bytes(whole.read_bytes()[:-5000])
    with pytest.raises(AudioError, match="truncated.wav: truncated"):
        read_wav(truncated)
    text = tmp_path / "text.wav"
    text.write_text("not audio")
    with pytest.raises(AudioError, match="text.wav: cannot read"):
        read_wav(text)
