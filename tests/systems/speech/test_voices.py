import csv

import numpy as np
import pytest
import soundfile

from apprentice.systems.speech.instructions import load_instructions
from apprentice.systems.speech.voices import (
    Synthesizer,
    VoiceError,
    flite_available,
    parse_voice,
    voice_identity,
)


@pytest.fixture(scope="module")
def synthesizer():
    return Synthesizer(load_instructions())


@pytest.mark.parametrize("voice", ["piper:joe", "espeak:en-us+m3", "espeak:en-us+f3"])
def test_pip_voices_render_16k_speech(synthesizer, voice):
    first = synthesizer.render("go home", voice)
    assert first.dtype == np.float32 and 0.3 < len(first) / 16_000 < 3.0
    assert np.max(np.abs(first)) == pytest.approx(10 ** (-3 / 20), rel=1e-3)
    again = Synthesizer(synthesizer.instructions).render("go home", voice)
    if voice.startswith("piper"):
        assert np.array_equal(first, again)  # sampling noise off: bit-exact
    else:
        # espeak-ng's samples vary slightly from call to call (measured; not seedable)
        assert abs(len(first) - len(again)) < 0.01 * len(first)


@pytest.mark.skipif(not flite_available(), reason="Debian's flite is not installed")
def test_flite_voice_renders(synthesizer):
    assert len(synthesizer.render("go home", "flite:slt")) > 4000


def test_voice_names_are_checked():
    assert parse_voice("espeak:en-us+m3") == ("espeak", "en-us+m3")
    with pytest.raises(VoiceError, match="engine:name"):
        parse_voice("joe")
    with pytest.raises(VoiceError, match="piper:joe"):
        Synthesizer(load_instructions()).render("go home", "piper:amy")


def test_identity_names_engine_version_and_voice():
    assert "piper-tts" in voice_identity("piper:joe")
    assert voice_identity("espeak:en-us+m3") != voice_identity("espeak:en-us+f3")


def test_recordings_voice_reads_a_manifest(tmp_path, synthesizer):
    instructions = synthesizer.instructions
    with open(tmp_path / "manifest.csv", "w", newline="") as stream:
        writer = csv.writer(stream)
        writer.writerow(["file", "sentence", "speaker"])
        for i, sentence in enumerate(instructions.sentences):
            name = f"{i}.wav"
            soundfile.write(
                tmp_path / name,
                synthesizer.render(sentence, "espeak:en-us+m3"),
                22_050 if i % 2 else 16_000,
            )
            writer.writerow([name, sentence.upper(), "ann"])
    voice = f"recordings:{tmp_path}:ann"
    fresh = Synthesizer(instructions)
    assert len(fresh.render("go home", voice)) > 4000
    assert fresh.identity(voice).startswith("recordings of ann")
    with pytest.raises(VoiceError, match="no speaker 'bob'"):
        Synthesizer(instructions).render("go home", f"recordings:{tmp_path}:bob")


def test_incomplete_recordings_name_a_missing_sentence(tmp_path, synthesizer):
    soundfile.write(tmp_path / "a.wav", synthesizer.render("go home", "espeak:en-us+m3"), 16_000)
    (tmp_path / "manifest.csv").write_text("file,sentence,speaker\na.wav,go home,ann\n")
    with pytest.raises(VoiceError, match="has not recorded 32 sentence"):
        Synthesizer(synthesizer.instructions).render("go home", f"recordings:{tmp_path}:ann")


@pytest.mark.parametrize(
    "rows, message",
    [
        (
            "a.wav,go home,ann\n\na.wav,Go home!,ann\n",
            "line 4: speaker 'ann' already recorded 'go home' on line 2",
        ),
        ("a.wav,go home,\n", "line 2: no speaker"),
        ("a.wav,go homeward,ann\n", "line 2: 'go homeward' is not one of the instructions"),
    ],
)
def test_a_bad_manifest_row_names_its_line(tmp_path, synthesizer, rows, message):
    from apprentice.systems.speech.voices import load_recordings

    soundfile.write(tmp_path / "a.wav", synthesizer.render("go home", "espeak:en-us+m3"), 16_000)
    (tmp_path / "manifest.csv").write_text("file,sentence,speaker\n" + rows)
    with pytest.raises(VoiceError, match=message):
        load_recordings(tmp_path, synthesizer.instructions)
