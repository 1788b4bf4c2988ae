"""The person's channels: keyboard through a pipe, WAV files in a folder, the scripted person,
utterance cutting for the microphone, and clear errors where a channel cannot listen."""

import os
import time

import numpy as np
import pytest

from apprentice.systems.learning.advice_channels import (
    ACTION_KEYS,
    ChannelError,
    KeyboardChannel,
    MicrophoneChannel,
    ScriptedPerson,
    WavFolderChannel,
    button_label,
    split_utterances,
)
from apprentice.systems.task.task_model import ACTIONS, GET_SPONGE, OPTIMAL_ACTIONS, START


@pytest.fixture(scope="module")
def understanding():
    from apprentice.diagrams.human_teaching import instruction_understanding

    return instruction_understanding()


def poll_until(channel, count, timeout=60.0):
    said = []
    deadline = time.monotonic() + timeout
    while len(said) < count and time.monotonic() < deadline:
        said += channel.poll(None)
        time.sleep(0.02)
    return said


def test_keyboard_lines_through_a_pipe_are_understood_in_free_words(understanding):
    read_end, write_end = os.pipe()
    with os.fdopen(read_end, "r") as reader, os.fdopen(write_end, "w") as writer:
        channel = KeyboardChannel(reader, understanding)
        writer.write("could you grab the sponge\n\nwhat time is it\npause\nRESUME\n")
        writer.flush()
        said = poll_until(channel, 4)
        channel.close()
    grab, question, pause, resume = said
    assert (grab.channel, grab.said, grab.action) == (
        "keyboard",
        "could you grab the sponge",
        GET_SPONGE,
    )
    assert grab.confidence > 0.5
    assert question.action == -1 and "question" in question.reason
    assert (pause.control, resume.control) == ("pause", "resume")


@pytest.mark.speech
def test_wav_files_appearing_in_the_folder_are_heard(tmp_path, understanding):
    import soundfile

    from apprentice.systems.speech.instructions import load_instructions
    from apprentice.systems.speech.voices import shared_synthesizer

    (tmp_path / "old.wav").write_bytes(b"there before the session: not advice")
    channel = WavFolderChannel(tmp_path, understanding, poll_seconds=0.05)
    audio = shared_synthesizer(load_instructions()).render("could you grab the sponge", "piper:joe")
    staging = tmp_path / "staging"
    staging.mkdir()
    soundfile.write(staging / "1.wav", audio, 16000)
    os.replace(staging / "1.wav", tmp_path / "1.wav")
    (tmp_path / "2.wav").write_bytes(b"not a wav file")
    said = sorted(poll_until(channel, 2), key=lambda advice: advice.said)
    channel.close()
    heard, broken = said
    assert heard.channel == "voice" and heard.said.startswith("1.wav: ")
    assert heard.action == GET_SPONGE
    assert broken.action == -1 and "not a readable WAV file" in broken.reason


def test_the_voice_channel_needs_an_existing_folder(tmp_path, understanding):
    with pytest.raises(ChannelError, match="not a folder"):
        WavFolderChannel(tmp_path / "missing", understanding)


def test_the_microphone_channel_says_clearly_when_it_cannot_listen(understanding):
    try:
        import sounddevice

        sounddevice.query_devices(kind="input")
    except Exception:
        with pytest.raises(ChannelError, match="microphone"):
            MicrophoneChannel(understanding)
    else:
        pytest.skip("a sound input device exists here")


def test_utterances_are_cut_at_half_a_second_of_silence():
    rate = 16000
    rng = np.random.default_rng(0)
    loud = lambda seconds: 0.3 * rng.standard_normal(int(seconds * rate))  # noqa: E731
    quiet = lambda seconds: np.zeros(int(seconds * rate))  # noqa: E731
    samples = np.concatenate(
        [
            quiet(0.4),
            loud(0.8),
            quiet(0.2),
            loud(0.4),
            quiet(0.7),
            loud(0.1),
            quiet(0.7),
            loud(0.6),
            quiet(0.3),
        ]
    )
    spans = split_utterances(samples, rate)
    assert [(round(a / rate, 2), round(b / rate, 2)) for a, b in spans] == [(0.4, 1.8)]


def test_the_scripted_person_advises_a_shortest_path_action_only_when_asked():
    person = ScriptedPerson()
    assert person.poll(None) == []
    (advice,) = person.poll(START)
    assert OPTIMAL_ACTIONS[START, advice.action] and advice.confidence == 1.0


def test_every_button_has_its_own_shortcut():
    assert set(ACTION_KEYS) == set(ACTIONS)
    assert len(set(ACTION_KEYS.values())) == len(ACTIONS)
    assert "KeyH" not in ACTION_KEYS.values()  # the Meshcat page hides its controls on H
    assert button_label("go left") == "go left [arrow left]"
    assert button_label("pause") == "pause [p]"
