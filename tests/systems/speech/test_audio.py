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


@pytest.mark.parametrize(
    "samples, failure",
    [
        (None, audio.FAILURE_UNREADABLE),
        (np.zeros(0), audio.FAILURE_UNREADABLE),
        (np.zeros(16_000), audio.FAILURE_SILENT),
        (np.full(16_000, np.nan), audio.FAILURE_INVALID_SAMPLES),
        (np.ones(1000) * 0.1, audio.FAILURE_TOO_SHORT),
        (np.clip(_speechlike() * 20, -1, 1), audio.FAILURE_CLIPPED),
        (np.random.default_rng(0).standard_normal(32_000) * 0.1, audio.FAILURE_NOISE),
    ],
)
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


@pytest.mark.parametrize(
    "name, samples, reason",
    [
        ("silent.wav", np.zeros(16_000), "silence"),
        ("clipped.wav", np.clip(_speechlike() * 20, -1, 1), "clipped"),
        ("short.wav", _speechlike(0.1), "shorter"),
    ],
)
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


def _crafted(path, rate, seconds=0.026):
    """A 16-bit mono WAV of ``seconds`` of speech-like sound whose header claims ``rate``."""
    soundfile.write(path, _speechlike(seconds), 16_000, subtype="PCM_16")
    data = bytearray(path.read_bytes())
    data[24:28] = rate.to_bytes(4, "little")  # the fmt chunk's sample rate
    data[28:32] = (2 * rate % 2**32).to_bytes(4, "little")  # its byte rate
    path.write_bytes(bytes(data))
    return path


@pytest.mark.parametrize("rate", [2_147_483_647, 1_000_003])
def test_a_crafted_header_rate_is_refused_before_reading(tmp_path, rate):
    """Issue 11.3: a header rate over the limit is refused, naming the file and the limit,
    before any sample is read or resampled."""
    path = _crafted(tmp_path / f"rate{rate}.wav", rate)
    with pytest.raises(audio.AudioLimitError, match=f"rate{rate}.wav.*{rate} Hz.*192000 Hz"):
        read_wav(path)


def test_a_recording_over_the_length_or_channel_limit_is_refused(tmp_path):
    long = tmp_path / "long.wav"
    soundfile.write(long, np.zeros(int(8_000 * 30.5), np.int16), 8_000)
    with pytest.raises(audio.AudioLimitError, match="long.wav.*30.5 s.*30 s"):
        read_wav(long)
    wide = tmp_path / "wide.wav"
    soundfile.write(wide, np.zeros((8_000, 9), np.int16), 8_000)
    with pytest.raises(audio.AudioLimitError, match="wide.wav.*9 channels"):
        read_wav(wide)


def test_in_memory_audio_over_the_limits_is_diagnosed_not_decoded():
    assert diagnose(_speechlike(), rate=1_000_003) == audio.FAILURE_OVER_LIMITS
    assert diagnose(np.zeros(16_000 * 31, np.float32) + 0.1) == audio.FAILURE_OVER_LIMITS


def test_an_awkward_rate_is_resampled_through_the_fft():
    """44101 Hz reduces to 16000/44101: no polyphase filter of ~900k taps; a 1 kHz tone stays
    a 1 kHz tone of the right length."""
    rate = 44_101
    tone = np.sin(2 * np.pi * 1000 * np.arange(rate) / rate)
    out = audio.to_recognizer_format(tone, rate)
    assert len(out) == 16_000
    spectrum = np.abs(np.fft.rfft(out))
    assert np.argmax(spectrum) == 1000  # 1 Hz bins over one second
