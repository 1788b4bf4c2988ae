"""The person's channels: keyboard through a pipe, WAV files in a folder, the scripted
persons, utterance cutting for the microphone, clear errors where a channel cannot listen, and
hostile input held (oversized or undecodable lines, floods, huge or unreadable WAV entries)."""

import io
import os
import struct
import time

import numpy as np
import pytest

from apprentice.systems.learning.advice_channels import (
    ACTION_KEYS,
    MAX_LINE_BYTES,
    ChannelError,
    DelayedPerson,
    KeyboardChannel,
    MicrophoneChannel,
    ScriptedPerson,
    WavFolderChannel,
    button_label,
    split_utterances,
)
from apprentice.systems.learning.human_teacher import DeskView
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
        "typed",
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
    assert heard.said.removeprefix("1.wav: ") in heard.nbest  # the n-best list is kept
    assert heard.audio == (tmp_path / "1.wav").read_bytes()  # kept for the session folder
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


def view(decision, waiting=True, shown_at=10.0, now=10.0, state=START):
    return DeskView(decision=decision, state=state, shown_at=shown_at, waiting=waiting, now=now)


def test_the_scripted_person_advises_once_per_decision_open_for_advice():
    person = ScriptedPerson()
    assert person.poll(None) == [] and person.poll(view(1, waiting=False)) == []
    (advice,) = person.poll(view(2))
    assert OPTIMAL_ACTIONS[START, advice.action] and advice.confidence == 1.0
    assert person.poll(view(2)) == []


def test_the_delayed_person_advises_its_reaction_time_after_a_decision_is_shown():
    person = DelayedPerson(lambda rng: 2.0, seed=0)
    assert person.poll(view(1, shown_at=10.0, now=10.5)) == []
    assert person.poll(view(1, shown_at=10.0, now=11.9)) == []
    (advice,) = person.poll(view(1, shown_at=10.0, now=12.05))
    assert advice.time == 12.0 and OPTIMAL_ACTIONS[START, advice.action]
    # The robot moved on without waiting: the person still clicks for what they saw.
    assert person.poll(view(2, shown_at=13.0, now=13.0, state=3)) == []
    assert len(person.poll(view(3, shown_at=16.0, now=16.0, state=5))) == 1


def test_every_button_has_its_own_shortcut():
    assert set(ACTION_KEYS) == set(ACTIONS)
    assert len(set(ACTION_KEYS.values())) == len(ACTIONS)
    assert "KeyH" not in ACTION_KEYS.values()  # the Meshcat page hides its controls on H
    assert button_label("go left") == "go left [arrow left]"
    assert button_label("pause") == "pause [p]"
    assert button_label("go on") == "go on [n]"


def keyboard_from(data: bytes, understanding, timeout=30.0):
    """What the keyboard channel passes on from ``data``, read to its end."""
    channel = KeyboardChannel(io.BytesIO(data), understanding)
    said, deadline = [], time.monotonic() + timeout
    while not (said and said[-1].event == "channel_closed") and time.monotonic() < deadline:
        said += channel.poll(None)
        time.sleep(0.02)
    channel.close()
    assert said[-1].event == "channel_closed"  # the input ended, and the channel says so
    return said[:-1]


def test_an_undecodable_or_oversized_line_is_refused_by_itself(understanding):
    data = b"go left\n\xff\xfe go right\n" + b"x" * (10 * 2**20) + b"\nget the sponge\n"
    said = keyboard_from(data, understanding)
    assert [(a.refused, a.action) for a in said] == [
        (False, ACTIONS.index("go left")),
        (True, -1),
        (True, -1),
        (False, GET_SPONGE),
    ]
    assert "not UTF-8" in said[1].reason
    assert f"longer than {MAX_LINE_BYTES} bytes" in said[2].reason
    assert len(said[2].said) < 40


def test_a_flood_of_lines_is_bounded_without_understanding_each(understanding):
    started = time.monotonic()
    said = keyboard_from(b"go left\n" * 1_000_000, understanding, timeout=20.0)
    assert time.monotonic() - started < 20.0
    understood = [a for a in said if not a.refused]
    dropped = [a for a in said if a.refused]
    assert 1 <= len(understood) <= 12
    assert dropped and "dropped" in dropped[0].reason


def sparse_wav(path, data_bytes):
    """A 16 kHz mono 16-bit WAV whose header says ``data_bytes`` of samples, written sparse."""
    header = b"RIFF" + struct.pack("<I", 36 + data_bytes) + b"WAVEfmt "
    header += struct.pack("<IHHIIHH", 16, 1, 1, 16000, 32000, 2, 16)
    header += b"data" + struct.pack("<I", data_bytes)
    with open(path, "wb") as handle:
        handle.write(header)
        handle.truncate(len(header) + data_bytes)


def test_a_huge_wav_is_refused_by_its_header_without_being_read(tmp_path, monkeypatch):
    import soundfile

    def no_reading(*args, **kwargs):
        raise AssertionError("the samples were read")

    monkeypatch.setattr(soundfile, "read", no_reading)
    channel = WavFolderChannel(tmp_path, understanding=None, poll_seconds=0.02)
    sparse_wav(tmp_path / "huge.wav", 2**30)
    (advice,) = poll_until(channel, 1, timeout=10.0)
    channel.close()
    assert advice.refused and advice.said == "huge.wav"
    assert "by its header" in advice.reason and "not read" in advice.reason


def test_a_dangling_link_or_a_fifo_is_skipped_and_listening_goes_on(tmp_path):
    channel = WavFolderChannel(tmp_path, understanding=None, poll_seconds=0.02)
    (tmp_path / "gone.wav").symlink_to(tmp_path / "nowhere.wav")
    os.mkfifo(tmp_path / "pipe.wav")
    with open(os.path.join(os.fsencode(tmp_path), b"\xff.wav"), "wb") as handle:
        handle.write(b"a name that is not UTF-8")
    time.sleep(0.2)
    (tmp_path / "late.wav").write_bytes(b"not a wav file")
    said = poll_until(channel, 4, timeout=10.0)
    channel.close()
    notices = sorted(a.reason for a in said if a.event == "channel_error")
    assert notices[0].startswith("skipped gone.wav")
    assert notices[1] == "skipped pipe.wav: not a regular file (a FIFO, device or folder)"
    heard = sorted((a for a in said if not a.event), key=lambda a: a.said)
    assert [a.said for a in heard] == ["late.wav", "\ufffd.wav"]
    assert all(a.refused and "not a readable WAV file" in a.reason for a in heard)
    for advice in said:  # printable, whatever the file names hold
        (advice.said + advice.reason).encode("utf-8")
