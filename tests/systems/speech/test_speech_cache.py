import numpy as np
import pytest

from apprentice.systems.speech.instructions import load_instructions
from apprentice.systems.speech.microphone_model import MicrophoneModel
from apprentice.systems.speech.phonetic_matcher import PhoneticMatcher
from apprentice.systems.speech.speech_cache import (
    CACHE_NAME,
    PoolEntry,
    SpeechCache,
    SpeechCacheError,
    build_pool,
    render_key,
    replay_table,
    verify_pool,
)
from apprentice.systems.speech.speech_decoder import Recognition
from apprentice.systems.speech.voices import Synthesizer


class CountingDecoder:
    """Stands in for pocketsphinx: hears the sentence it is told, counts the calls."""

    settings_key = "counting"

    def __init__(self, sentences):
        self.sentences = iter(sentences)
        self.calls = 0

    def decode(self, samples):
        self.calls += 1
        return Recognition(hypotheses=(next(self.sentences),))


@pytest.fixture(scope="module")
def setting():
    instructions = load_instructions()
    return instructions, Synthesizer(instructions), MicrophoneModel("headset", "normal")


def test_build_decodes_only_what_is_missing_and_survives_a_reload(tmp_path, setting):
    instructions, synthesizer, microphone = setting
    cache = SpeechCache(path=tmp_path / "cache.json.gz")
    entries = [PoolEntry(0, 0, 0), PoolEntry(0, 0, 1)]
    decoder = CountingDecoder(["get the sponge", "get a sponge"])
    assert (
        build_pool(
            cache, instructions, ["piper:joe"], microphone, 2, decoder, synthesizer, entries=entries
        )
        == 2
    )
    cache.save()
    reloaded = SpeechCache.load(cache.path)
    assert (
        build_pool(
            reloaded,
            instructions,
            ["piper:joe"],
            microphone,
            2,
            decoder,
            synthesizer,
            entries=entries,
        )
        == 0
    )
    assert decoder.calls == 2
    key = render_key(
        instructions.sentences[0], "piper:joe", reloaded.identities["piper:joe"], microphone.key, 1
    )
    assert reloaded.lookup(key, "counting").hypotheses == ("get a sponge",)
    assert reloaded.lookup(key, "another recogniser") is None


def test_verify_rerenders_and_finds_nothing_stale(tmp_path, setting):
    instructions, synthesizer, microphone = setting
    cache = SpeechCache(path=tmp_path / "cache.json.gz")
    entries = [PoolEntry(3, 0, 0)]
    build_pool(
        cache,
        instructions,
        ["piper:joe"],
        microphone,
        1,
        CountingDecoder(["grasp the sponge"]),
        synthesizer,
        entries=entries,
    )
    assert verify_pool(cache, instructions, ["piper:joe"], microphone, entries, synthesizer) == []


def test_replay_names_what_is_missing(tmp_path, setting):
    instructions, _, microphone = setting
    cache = SpeechCache(path=tmp_path / "cache.json.gz", identities={"piper:joe": "x"})
    with pytest.raises(SpeechCacheError, match="lacks 33 of 33 recognitions"):
        replay_table(
            cache,
            instructions,
            ["piper:joe"],
            microphone.key,
            1,
            "counting",
            PhoneticMatcher(instructions),
        )


def test_replay_matches_every_entry(tmp_path, setting):
    instructions, synthesizer, microphone = setting
    cache = SpeechCache(path=tmp_path / "cache.json.gz")
    heard = list(instructions.sentences)
    heard[0] = "go home"  # one utterance misheard
    build_pool(
        cache, instructions, ["piper:joe"], microphone, 1, CountingDecoder(heard), synthesizer
    )
    table = replay_table(
        cache,
        instructions,
        ["piper:joe"],
        microphone.key,
        1,
        "counting",
        PhoneticMatcher(instructions),
    )
    assert table.sentence_accuracy == pytest.approx(32 / 33)
    assert np.array_equal(table.sentence[1:, 0, 0], np.arange(1, 33))


def test_shipped_cache_replays_flite_voices_without_flite(monkeypatch):
    from apprentice.diagrams.config import load_config
    from apprentice.diagrams.speech_settings import load_replay_table, speech_settings
    from apprentice.systems.speech import voices

    monkeypatch.setattr(voices, "flite_available", lambda: False)
    assert voices.voice_identity("flite:slt") is None
    settings = speech_settings(load_config(overrides=["hearing.mode=speech"]).hearing)
    table = load_replay_table(settings, "snowflake", "1m")
    assert table.action.shape == (33, len(settings.voices), settings.noise_draws)
    assert (table.action >= 0).all()


def test_a_changed_microphone_profile_misses_the_cache():
    from apprentice.diagrams.config import load_config
    from apprentice.diagrams.speech_settings import speech_settings

    settings = speech_settings(load_config(overrides=["hearing.mode=speech"]).hearing)
    cache = SpeechCache.load()
    other_profiles = "0123456789abcdef/snowflake/1m"
    with pytest.raises(SpeechCacheError, match="lacks"):
        replay_table(
            cache,
            settings.instructions,
            settings.voices,
            other_profiles,
            1,
            settings.decoder.settings_key,
            settings.matcher,
        )


def test_verify_drops_a_stale_entry_and_the_next_build_decodes_it(tmp_path, setting):
    instructions, synthesizer, microphone = setting
    cache = SpeechCache(path=tmp_path / "cache.json.gz")
    entries = [PoolEntry(3, 0, 0)]
    build_pool(
        cache,
        instructions,
        ["piper:joe"],
        microphone,
        1,
        CountingDecoder(["grasp the sponge"]),
        synthesizer,
        entries=entries,
    )
    ((key, digest),) = cache.renders.items()
    # As if built on a machine whose synthesis differs: another audio hash, decoded there.
    cache.renders[key] = "0" * 32
    cache.recognitions = {"counting/" + "0" * 32: cache.recognitions.pop("counting/" + digest)}
    cache.save()
    reloaded = SpeechCache.load(cache.path)
    assert (
        verify_pool(reloaded, instructions, ["piper:joe"], microphone, entries, synthesizer)
        == entries
    )
    reloaded.save()  # the merge with the file must not bring the dropped entry back
    rebuilt = SpeechCache.load(cache.path)
    assert key not in rebuilt.renders
    decoder = CountingDecoder(["grasp the sponge"])
    assert (
        build_pool(
            rebuilt,
            instructions,
            ["piper:joe"],
            microphone,
            1,
            decoder,
            synthesizer,
            entries=entries,
        )
        == 1
    )
    assert rebuilt.renders[key] == digest


def test_verify_skips_voices_that_are_not_bit_exact(tmp_path, setting):
    instructions, synthesizer, microphone = setting
    cache = SpeechCache(path=tmp_path / "cache.json.gz")
    voice = "espeak:en-us+m3"
    key = render_key(
        instructions.sentences[0], voice, cache.identity(voice, synthesizer), microphone.key, 0
    )
    cache.renders[key] = "recorded"
    assert (
        verify_pool(cache, instructions, [voice], microphone, [PoolEntry(0, 0, 0)], synthesizer)
        == []
    )
    assert cache.renders[key] == "recorded"


@pytest.mark.parametrize(
    "content, message",
    [
        (b"not gzip", "unreadable"),
        (b"[1, 2]", "format None"),
        (b'{"format": 1, "renders": {}}', "no 'recognitions' map"),
    ],
)
def test_a_damaged_cache_file_says_what_to_do(tmp_path, content, message):
    import gzip

    path = tmp_path / "cache.json.gz"
    path.write_bytes(content if content == b"not gzip" else gzip.compress(content))
    with pytest.raises(SpeechCacheError, match=f"{message}.*build-speech-cache"):
        SpeechCache.load(path)


def _valid_cache_bytes():
    import gzip
    import json

    return gzip.compress(
        json.dumps(
            {
                "format": 1,
                "identities": {"flite:slt": "x"},
                "renders": {"k": "a"},
                "recognitions": {"s/a": {"h": ["go"], "f": 0}},
            }
        ).encode()
    )


def _gz(text: bytes):
    import gzip

    return lambda data: gzip.compress(text)


@pytest.mark.parametrize(
    "edit, message",
    [
        (lambda data: data[: len(data) // 2], "unreadable.*end-of-stream"),  # gzip EOF
        (
            _gz(b'{"format": 1, "identities": {}, "renders": {"k": 5}, "recognitions": {}}'),
            "renders\\['k'\\] = 5 is not text",
        ),
        (
            _gz(
                b'{"format": 1, "identities": {}, "renders": {}, '
                b'"recognitions": {"s/a": {"h": "go", "f": 0}}}'
            ),
            "recognitions\\['s/a'\\]",
        ),
        (
            _gz(
                b'{"format": 1, "identities": {}, "renders": {}, '
                b'"recognitions": {"s/a": {"h": ["go"], "f": "none"}}}'
            ),
            "recognitions\\['s/a'\\]",
        ),
        (_gz(b"\xff\xfe not utf-8"), "unreadable"),
    ],
)
def test_a_truncated_or_mistyped_cache_file_is_one_error_naming_it(tmp_path, edit, message):
    """Issue 11.4: a truncated (gzip EOF) or wrongly typed cache is a SpeechCacheError (an
    ApprenticeError: one line, exit 2) naming the file and what to do, not a traceback."""
    from apprentice.systems.errors import ApprenticeError

    path = tmp_path / "cache.json.gz"
    path.write_bytes(edit(_valid_cache_bytes()))
    with pytest.raises(SpeechCacheError, match=f"cache.json.gz.*{message}.*build-speech-cache"):
        SpeechCache.load(path)
    assert issubclass(SpeechCacheError, ApprenticeError)


def test_a_valid_cache_file_still_loads(tmp_path):
    path = tmp_path / "cache.json.gz"
    path.write_bytes(_valid_cache_bytes())
    assert SpeechCache.load(path).lookup("k", "s") is not None


def test_the_users_cache_is_under_xdg_cache_home_over_the_shipped_entries(tmp_path, monkeypatch):
    """Issue 11.9: by default what a user decodes goes to $XDG_CACHE_HOME/apprentice (or
    ~/.cache/apprentice), never into the package; the shipped entries are still read."""
    from apprentice.systems.speech.speech_cache import SHIPPED_CACHE, open_cache, user_cache_path

    monkeypatch.setenv("XDG_CACHE_HOME", str(tmp_path / "xdg"))
    assert user_cache_path() == tmp_path / "xdg" / "apprentice" / "speech_cache.json.gz"
    monkeypatch.setenv("XDG_CACHE_HOME", "relative/ignored")
    monkeypatch.setenv("HOME", str(tmp_path / "home"))
    assert user_cache_path() == tmp_path / "home" / ".cache" / "apprentice" / CACHE_NAME
    cache = open_cache()
    assert cache.path == user_cache_path()
    assert set(SpeechCache.load(SHIPPED_CACHE).renders) <= set(cache.renders)
