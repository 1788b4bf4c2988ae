import numpy as np
import pytest
import yaml

from apprentice.models.paper_numbers import MICROPHONES
from apprentice.systems.speech.microphone_model import (
    MicrophoneError,
    MicrophoneModel,
    load_profiles,
    microphone_key,
    noise_generator,
)


def _tone_burst():
    t = np.arange(16_000) / 16_000
    return (0.5 * np.sin(2 * np.pi * 300 * t) * (t < 0.8)).astype(np.float32)


def test_the_five_microphones_have_profiles_with_their_patterns():
    profiles = load_profiles()
    assert set(profiles.microphones) == set(MICROPHONES)
    patterns = {name: p.pattern for name, p in profiles.microphones.items()}
    assert patterns["snowflake"] == "cardioid" and patterns["digital"] == "supercardioid"
    assert patterns["ub1"] == patterns["pro1"] == "omni"


def test_capture_is_reproducible_per_noise_draw():
    model = MicrophoneModel("ub1", "1m")
    first = model.capture(_tone_burst(), noise_generator("t", 1))
    assert np.array_equal(first, model.capture(_tone_burst(), noise_generator("t", 1)))
    assert not np.array_equal(first, model.capture(_tone_burst(), noise_generator("t", 2)))
    assert first.dtype == np.float32 and np.max(np.abs(first)) < 1.0


def _snr_db(microphone, placement):
    model = MicrophoneModel(microphone, placement)
    noisy = model.capture(_tone_burst(), noise_generator("snr"))
    quiet = model.capture(np.zeros(16_000, np.float32), noise_generator("snr"))
    lead = int(0.3 * 16_000)
    signal = noisy[lead : lead + 12_000] - quiet[lead : lead + 12_000]
    noise = quiet[lead : lead + 12_000]
    return 10 * np.log10(np.mean(signal**2) / np.mean(noise**2))


def test_distance_lowers_the_signal_to_noise_ratio():
    assert _snr_db("headset", "normal") > _snr_db("headset", "1m") + 10


def _direct_to_rest_db(microphone):
    # The talker is on axis; reverberation and the noise source come from elsewhere.
    model = MicrophoneModel(microphone, "1m")
    rir = model._speech_rir
    peak = int(np.argmax(np.abs(rir)))
    direct = np.sum(rir[peak - 40 : peak + 40] ** 2)
    return 10 * np.log10(direct / (np.sum(rir**2) - direct + np.sum(model._noise_rir**2)))


def test_directional_patterns_reject_the_room_better_than_omni():
    assert _direct_to_rest_db("digital") > _direct_to_rest_db("snowflake")
    assert _direct_to_rest_db("snowflake") > _direct_to_rest_db("pro1") + 3


def _direct_and_reflected_energy(model):
    rir = model._speech_rir
    peak = int(np.argmax(np.abs(rir)))
    direct = np.sum(rir[peak - 40 : peak + 40] ** 2)
    return direct, np.sum(rir**2) - direct


def test_a_boundary_microphone_gets_the_pressure_zone_gain():
    """Issue 9.4: the UB1 on the table: +6 dB direct sound and +3 dB reverberant sound against
    the same omni capsule in free field at the same place (the Pro1's position and pattern),
    so 3 dB more direct-to-reverberant ratio; its gain is set on the doubled speech."""
    boundary, free = MicrophoneModel("ub1", "1m"), MicrophoneModel("pro1", "1m")
    assert boundary.profile.mounting == "boundary" and free.profile.mounting == "free_field"
    (direct_b, rest_b), (direct_f, rest_f) = (
        _direct_and_reflected_energy(boundary),
        _direct_and_reflected_energy(free),
    )
    assert 10 * np.log10(direct_b / direct_f) == pytest.approx(6.02, abs=0.1)
    assert 10 * np.log10(rest_b / rest_f) == pytest.approx(3.01, abs=0.1)
    assert _direct_to_rest_db("ub1") > _direct_to_rest_db("pro1") + 2.5
    free_gain = free._gain / free.profile.normal_distance_m
    assert boundary._gain / boundary.profile.normal_distance_m == pytest.approx(free_gain / 2)


def test_a_bad_profile_names_the_field(tmp_path):
    data = yaml.safe_load(open(load_profiles().source))
    data["microphones"]["ub1"]["pattern"] = "shotgun"
    path = tmp_path / "microphones.yaml"
    path.write_text(yaml.safe_dump(data))
    with pytest.raises(MicrophoneError, match="ub1.pattern = 'shotgun'"):
        load_profiles(path)
    with pytest.raises(MicrophoneError, match="unknown placement"):
        MicrophoneModel("ub1", "2m")


@pytest.mark.parametrize(
    "edit, message",
    [
        (lambda d: d["room"].update(max_image_order="20"), "room.max_image_order = '20'"),
        (
            lambda d: d["microphones"]["pro1"].update(pattern=["omni"]),
            "pro1.pattern = \\['omni'\\]",
        ),
        (lambda d: d["room"].update(talker_m=[2.0, "a", 1.6]), "room.talker_m"),
        (lambda d: d.update(microphones=["snowflake"]), "microphones must map"),
    ],
)
def test_a_mistyped_profile_value_names_the_field(tmp_path, edit, message):
    data = yaml.safe_load(open(load_profiles().source))
    edit(data)
    path = tmp_path / "microphones.yaml"
    path.write_text(yaml.safe_dump(data))
    with pytest.raises(MicrophoneError, match=message):
        load_profiles(path)


def test_a_profile_file_that_is_not_yaml_names_the_file(tmp_path):
    path = tmp_path / "microphones.yaml"
    path.write_text("room: [unclosed\n")
    with pytest.raises(MicrophoneError, match="microphones.yaml: not valid YAML"):
        load_profiles(path)


def test_the_cache_key_of_a_microphone_needs_no_room_simulation():
    assert microphone_key("ub1", "1m") == MicrophoneModel("ub1", "1m").key
    assert microphone_key("ub1", "1m").startswith(load_profiles().content_key)


def test_silence_captures_the_room_noise_alone():
    model = MicrophoneModel("pro1", "1m")
    heard = model.capture(np.zeros(16_000, np.float32), noise_generator("silence"))
    level_dbfs = 10 * np.log10(np.mean(heard.astype(np.float64) ** 2))
    assert np.all(np.isfinite(heard)) and -90 < level_dbfs < -40
