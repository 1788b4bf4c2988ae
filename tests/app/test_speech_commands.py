"""``apprentice recognize``, ``asr-eval``, ``build-speech-cache`` and ``reproduce`` through
speech: outputs, bad audio, bad input."""

import csv
import json
import shutil

import numpy as np
import pytest
import soundfile

from apprentice.cli import main
from apprentice.systems.speech.instructions import load_instructions
from apprentice.systems.speech.speech_cache import SHIPPED_CACHE, SpeechCache
from apprentice.systems.speech.speech_decoder import Recognition, SpeechDecoder
from apprentice.systems.speech.voices import Synthesizer


@pytest.fixture(scope="module")
def wavs(tmp_path_factory):
    folder = tmp_path_factory.mktemp("wavs")
    spoken = Synthesizer(load_instructions()).render("go to the right", "piper:joe")
    soundfile.write(folder / "good.wav", np.stack([spoken, spoken], 1), 16_000)
    soundfile.write(folder / "silence.wav", np.zeros(16_000), 16_000)
    soundfile.write(
        folder / "noise.wav", 0.1 * np.random.default_rng(0).standard_normal(32_000), 16_000
    )
    soundfile.write(folder / "clipped.wav", np.clip(spoken * 30, -1, 1), 16_000)
    soundfile.write(
        folder / "nan.wav",
        np.where(np.arange(len(spoken)) % 50, spoken, np.nan),
        16_000,
        subtype="FLOAT",
    )
    soundfile.write(folder / "slow.wav", spoken[::4], 4_000)
    whole = (folder / "good.wav").read_bytes()
    (folder / "truncated.wav").write_bytes(whole[: len(whole) // 2])
    return folder


def test_recognize_prints_one_json_line_per_file(wavs, capsys):
    names = ["good", "silence", "noise", "clipped", "nan", "slow", "truncated", "missing"]
    assert main(["recognize", *[str(wavs / f"{n}.wav") for n in names]]) == 2  # one missing
    records = [json.loads(line) for line in capsys.readouterr().out.splitlines()]
    assert [r["file"].rsplit("/", 1)[1] for r in records] == [f"{n}.wav" for n in names]
    good = records[0]
    assert set(good) == {"file", "sentence", "class", "confidence", "hypotheses", "failure"}
    assert good["class"] == "go right" and good["failure"] is None
    assert len(good["hypotheses"]) == 10
    reasons = {n: r["failure"] for n, r in zip(names, records)}
    assert "silence" in reasons["silence"] and "noise" in reasons["noise"]
    assert "clipped" in reasons["clipped"] and "NaN" in reasons["nan"]
    assert "rate" in reasons["slow"]
    assert "truncated" in reasons["truncated"] and reasons["missing"] == "no such file"
    assert all(r["class"] is None for r in records[1:])


def test_recognize_the_same_file_three_times_gives_three_identical_lines(tmp_path, capsys):
    """Issue 11.2: ``apprentice recognize a.wav a.wav a.wav``: the recogniser keeps no state
    from one file to the next."""
    from apprentice.systems.speech.microphone_model import MicrophoneModel, noise_generator

    spoken = Synthesizer(load_instructions()).render("go to the right", "flite:slt")
    heard = MicrophoneModel("pro1", "1m").capture(spoken, noise_generator("a"))
    soundfile.write(tmp_path / "a.wav", heard, 16_000)
    assert main(["recognize", *[str(tmp_path / "a.wav")] * 3]) == 0
    lines = capsys.readouterr().out.splitlines()
    assert len(lines) == 3 and json.loads(lines[0])["hypotheses"]
    assert lines[0] == lines[1] == lines[2]


def test_asr_eval_writes_table_ii(tmp_path, capsys, monkeypatch):
    from apprentice.systems.speech import voices

    monkeypatch.setattr(voices, "flite_available", lambda: False)  # as on a pip-only machine
    cache = tmp_path / "cache.json.gz"  # a copy: a test never writes the shipped cache
    shutil.copy(SHIPPED_CACHE, cache)
    assert (
        main(
            [
                "asr-eval",
                "--out",
                str(tmp_path / "out"),
                "--microphones",
                "headset",
                "--quiet",
                "--set",
                f"hearing.speech_cache={cache}",
            ]
        )
        == 0
    )
    with open(tmp_path / "out" / "table2.csv") as stream:
        rows = list(csv.DictReader(stream))
    assert list(rows[0]) == [
        "microphone",
        "placement",
        "utterances",
        "wer_raw",
        "ser_raw",
        "wer",
        "ser",
        "class_error",
    ]
    assert [(r["microphone"], r["placement"]) for r in rows] == [
        ("headset", "normal"),
        ("headset", "1m"),
    ]
    for row in rows:
        assert float(row["ser"]) < float(row["ser_raw"])
    assert (tmp_path / "out" / "table2.png").stat().st_size > 10_000
    assert "paper SER" in capsys.readouterr().out


@pytest.mark.parametrize(
    "command, message",
    [
        (["asr-eval", "--out", "x", "--microphones", "yeti"], "unknown microphone 'yeti'"),
        (["asr-eval", "--out", "x", "--set", "hearing.noise_draws=0"], "hearing.noise_draws"),
        (
            [
                "build-speech-cache",
                "--set",
                "hearing.voices=[espeak:klingon]",
                "--set",
                "hearing.speech_cache=unused.json.gz",
            ],
            "klingon",
        ),
        (["recognize", "a.wav", "--rejection-threshold", "2"], "--rejection-threshold"),
        (
            ["asr-eval", "--out", "x", "--set", "hearing.speech_cache=README.md"],
            "speech cache README.md is unreadable",
        ),
        (
            ["build-speech-cache", "--set", "hearing.speech_cache=README.md"],
            "speech cache README.md is unreadable",
        ),
        (
            [
                "reproduce",
                "--set",
                "hearing.mode=speech",
                "--set",
                "hearing.noise_draws=5",
                "--out",
                "never-written",
            ],
            "apprentice build-speech-cache",
        ),
    ],
)
def test_bad_input_is_one_line_and_status_2(command, message, capsys):
    assert main(command) == 2
    error = capsys.readouterr().err
    assert message in error and len(error.strip().splitlines()) == 1


def test_reproduce_through_cached_speech(tmp_path, capsys):
    out = tmp_path / "speech"
    assert (
        main(
            [
                "reproduce",
                "--runs",
                "3",
                "--episodes",
                "4",
                "--quiet",
                "--workers",
                "1",
                "--set",
                "hearing.mode=speech",
                "--out",
                str(out),
            ]
        )
        == 0
    )
    summary = json.loads((out / "summary.json").read_text())
    assert set(summary["setups"]) == {"rl", "irl_pro1_1m", "irl_snowflake_1m"}
    assert "12.55" in capsys.readouterr().out


def test_recognize_refuses_crafted_headers_and_goes_on(wavs, tmp_path, capsys):
    """Issue 11.3: header rates of 2**31 - 1 and 1000003 Hz on a 26 ms clip are refused at
    once, naming the file and the limit, and the file after them is still recognised."""
    names = []
    for rate in (2_147_483_647, 1_000_003):
        soundfile.write(tmp_path / f"rate{rate}.wav", np.zeros(416, np.int16), 16_000)
        data = bytearray((tmp_path / f"rate{rate}.wav").read_bytes())
        data[24:28] = rate.to_bytes(4, "little")
        (tmp_path / f"rate{rate}.wav").write_bytes(bytes(data))
        names.append(str(tmp_path / f"rate{rate}.wav"))
    assert main(["recognize", *names, str(wavs / "good.wav")]) == 0
    captured = capsys.readouterr()
    records = [json.loads(line) for line in captured.out.splitlines()]
    assert [r["failure"] for r in records[:2]] == [
        "over the limits (at most 192000 Hz, 30 s, 8 channels)"
    ] * 2
    assert records[2]["class"] == "go right"
    for name in names:
        assert f"{name}: refused: sample rate" in captured.err and "192000 Hz" in captured.err


def _truncated_cache(folder):
    path = folder / "truncated.json.gz"
    path.write_bytes(SHIPPED_CACHE.read_bytes()[:2000])
    return path


@pytest.mark.parametrize(
    "command",
    [
        ["asr-eval", "--out", "{tmp}/t2", "--microphones", "headset"],
        ["build-speech-cache"],
        [
            "reproduce",
            "--runs",
            "1",
            "--episodes",
            "1",
            "--set",
            "hearing.mode=speech",
            "--out",
            "{tmp}/r",
        ],
        [
            "sweep",
            "--runs",
            "1",
            "--episodes",
            "1",
            "--grid",
            "L=0.5",
            "--set",
            "hearing.mode=speech",
            "--out",
            "{tmp}/s",
        ],
    ],
)
def test_a_truncated_speech_cache_is_one_line_and_status_2_from_every_reader(
    tmp_path, capsys, command
):
    """Issue 11.4: every command that reads the speech cache names the damaged file and what
    to do, in one line, with exit status 2."""
    cache = _truncated_cache(tmp_path)
    argv = [part.format(tmp=tmp_path) for part in command]
    assert main([*argv, "--set", f"hearing.speech_cache={cache}"]) == 2
    error = capsys.readouterr().err.strip()
    assert len(error.splitlines()) == 1
    assert f"speech cache {cache} is unreadable" in error and "build-speech-cache" in error


def _hear_go_right(self, samples, rate=16_000):
    """Stands in for pocketsphinx (what is tested is where the result is written)."""
    return Recognition(hypotheses=("go to the right",))


def test_asr_eval_and_build_write_the_users_cache_never_the_package(tmp_path, monkeypatch, capsys):
    """Issue 11.9: by default what asr-eval and build-speech-cache decode goes to the user's
    cache under XDG_CACHE_HOME; ``--out FILE`` names another; only ``--package-cache`` writes
    the package's own file (here a stand-in copy of it)."""
    from apprentice.systems.speech import speech_cache

    package = tmp_path / "package" / "speech_cache.json.gz"
    package.parent.mkdir()
    shutil.copy(SHIPPED_CACHE, package)
    shipped = package.read_bytes()
    monkeypatch.setattr(speech_cache, "SHIPPED_CACHE", package)
    monkeypatch.setenv("XDG_CACHE_HOME", str(tmp_path / "xdg"))
    monkeypatch.setattr(SpeechDecoder, "decode", _hear_go_right)
    voice = ["--set", "hearing.voices=[espeak:en-us+m3]"]  # not in the shipped cache
    assert (
        main(
            [
                "asr-eval",
                "--out",
                str(tmp_path / "t2"),
                "--microphones",
                "headset",
                "--quiet",
                *voice,
            ]
        )
        == 0
    )
    user = tmp_path / "xdg" / "apprentice" / "speech_cache.json.gz"
    assert package.read_bytes() == shipped
    assert len(SpeechCache.load(user).renders) >= len(SpeechCache.load(package).renders) + 66
    build = [
        "build-speech-cache",
        "--corpus",
        "reproduce",
        "--quiet",
        *voice,
        "--set",
        "hearing.noise_draws=1",
    ]
    assert main([*build, "--out", str(tmp_path / "mine.json.gz")]) == 0
    assert package.read_bytes() == shipped
    assert len(SpeechCache.load(tmp_path / "mine.json.gz").renders) == 66
    assert main([*build, "--package-cache"]) == 0
    assert package.read_bytes() != shipped
    capsys.readouterr()
    assert main([*build, "--out", "a.json.gz", "--set", "hearing.speech_cache=b.json.gz"]) == 2
    assert "--out and hearing.speech_cache both name the speech cache" in capsys.readouterr().err


def test_the_corpora_of_build_speech_cache():
    from apprentice.commands.build_speech_cache import pools
    from apprentice.diagrams.config import load_config

    config = load_config()
    assert pools(config, "reproduce") == [("pro1", "1m", 3), ("snowflake", "1m", 3)]
    table2 = pools(config, "table2")
    assert len(table2) == 10 and {draws for _, _, draws in table2} == {1}
    every = pools(config, "every-pool")
    assert len(every) == 10 and {draws for _, _, draws in every} == {3}
    assert dict(((m, p), d) for m, p, d in pools(config, "all"))[("pro1", "1m")] == 3


def test_asr_eval_tables_and_plot_are_written_atomically(tmp_path, monkeypatch):
    """Issue 11.9: table2.csv and table2.png go through the project's one atomic writer (a
    killed asr-eval never leaves half a table), and say what was measured."""
    from apprentice import asr_evaluation

    written = {}
    monkeypatch.setattr(
        asr_evaluation, "write_atomically", lambda path, data: written.__setitem__(path.name, data)
    )
    rows = [
        {
            "microphone": m,
            "placement": p,
            "utterances": 165,
            "wer_raw": 0.5,
            "ser_raw": 0.9,
            "wer": 0.2,
            "ser": 0.4,
            "class_error": 0.3,
        }
        for m in ("headset", "pro1")
        for p in ("normal", "1m")
    ]
    asr_evaluation.write_table(rows, tmp_path / "table2.csv")
    asr_evaluation.plot(rows, tmp_path / "table2.png", "title")
    assert written["table2.csv"].splitlines()[0] == ",".join(rows[0])
    assert written["table2.png"][:8] == b"\x89PNG\r\n\x1a\n"
    assert not any(tmp_path.iterdir())  # nothing written in place
