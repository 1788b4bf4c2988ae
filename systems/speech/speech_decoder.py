"""The offline recogniser: pocketsphinx, 10 distinct best hypotheses per utterance.

``generic`` (the default) is what replaces the paper's cloud recogniser: pocketsphinx's US
English acoustic model, its CMU dictionary and its generic trigram language model, which knows
nothing of the task. ``grammar`` (a JSGF grammar of exactly the instruction sentences) and
``domain`` (a bigram model of the sentences, written as ARPA text) are options for comparison.
pocketsphinx's n-best generator repeats hypotheses, so duplicates are skipped until ``nbest``
distinct ones are found. Bad audio (see ``audio.diagnose``) is never decoded: it is reported
with its failure code. ``settings`` lists everything that changes a recognition; the speech
cache keys recognitions by it and the audio's content.

A recognition is a pure function of the audio and the settings. pocketsphinx's front end adapts
as it decodes (the live cepstral mean and the noise-removal estimates carry over from one
utterance to the next), so the same audio would be heard differently after other audio; its
feature extraction is therefore re-initialised from the configuration before every utterance
(``Decoder.reinit_feat``: 0.04 ms of CPU, against 374 ms for a fresh Decoder; 2-core Xeon
under load, ``python benchmarks/speech_speed.py --reset-only``), which gives exactly what a
fresh Decoder gives.
"""

from __future__ import annotations

import dataclasses
import hashlib
import importlib.metadata
import json
import math
import tempfile
from collections import Counter
from pathlib import Path

import numpy as np

from apprentice.systems.speech.audio import (
    FAILURE_NONE,
    FAILURE_NOTHING_RECOGNISED,
    SAMPLE_RATE,
    diagnose,
    pcm16,
    to_recognizer_format,
)
from apprentice.systems.speech.instructions import Instructions

LANGUAGE_MODELS = ("generic", "grammar", "domain")
NBEST = 10
SEARCH_OPTIONS = {"fwdflat": False, "maxhmmpf": 3000, "maxwpf": 5}
"""Search limits for speed (pocketsphinx's flat-lexicon rescoring pass off, at most 3000 HMMs
and 5 word exits per frame): they roughly halve decoding time at no measured loss after the
phonetic post-processing, and bring the real-time factor under 0.2 on one core."""
STATE = "reset per utterance"
"""How the decoder's adaptive state is handled (part of the settings, so recognitions made by a
decoder that carried state between utterances are never replayed)."""


@dataclasses.dataclass(frozen=True)
class Recognition:
    """The recogniser's output for one utterance: distinct hypotheses, best first, or a
    failure code (``audio.FAILURE_*``) and no hypotheses."""

    hypotheses: tuple[str, ...]
    failure: int = FAILURE_NONE


DISCOUNT = 0.5
"""The absolute discount of every seen bigram count in the ``domain`` model."""


def _arpa_bigram(sentences: tuple[str, ...]) -> str:
    """A bigram model of the sentences, as ARPA text: absolute discounting (``DISCOUNT``) of
    the seen bigrams, back-off to the unigrams. For each history h the back-off weight spreads
    the reserved mass over the words not seen after h, in proportion to their unigram
    probability: bow(h) = (1 - sum of P(w|h) over the seen w) / (1 - sum of P(w) over the
    same w), so that P(.|h) sums to 1 over the vocabulary. A history seen before every word
    (nothing left to back off to) keeps its undiscounted counts."""
    unigrams: Counter = Counter()
    bigrams: Counter = Counter()
    for sentence in sentences:
        words = ["<s>", *sentence.split(), "</s>"]
        unigrams.update(words)
        bigrams.update(zip(words, words[1:]))
    total = sum(c for w, c in unigrams.items() if w != "<s>")
    unigram = {w: 0.0 if w == "<s>" else c / total for w, c in unigrams.items()}
    histories: Counter = Counter()
    followers: dict[str, list[str]] = {}
    for (a, b), count in bigrams.items():
        histories[a] += count
        followers.setdefault(a, []).append(b)
    discount, backoff = {}, {}
    for history, seen in followers.items():
        unseen_mass = 1.0 - sum(unigram[w] for w in seen)
        if unseen_mass <= 1e-12:
            discount[history], backoff[history] = 0.0, 0.0
            continue
        discount[history] = DISCOUNT
        reserved = DISCOUNT * len(seen) / histories[history]
        backoff[history] = math.log10(reserved / unseen_mass)
    lines = ["\\data\\", f"ngram 1={len(unigrams)}", f"ngram 2={len(bigrams)}", "", "\\1-grams:"]
    for word in sorted(unigrams):
        probability = math.log10(unigram[word]) if unigram[word] > 0 else -99.0
        if word in backoff:
            lines.append(f"{probability:.6f} {word} {backoff[word]:.6f}")
        else:
            lines.append(f"{probability:.6f} {word}")
    lines += ["", "\\2-grams:"]
    for (a, b), count in sorted(bigrams.items()):
        probability = (count - discount[a]) / histories[a]
        lines.append(f"{math.log10(probability):.6f} {a} {b}")
    lines += ["", "\\end\\", ""]
    return "\n".join(lines)


def _jsgf(sentences: tuple[str, ...]) -> str:
    body = " | ".join(f"( {s} )" for s in sentences)
    return f"#JSGF V1.0;\ngrammar instructions;\npublic <instruction> = {body};\n"


class SpeechDecoder:
    """pocketsphinx with a chosen language model (plain Python, no Drake); decodes 16 kHz mono
    float waveforms into ``Recognition``s. The decoder is built on first use."""

    def __init__(
        self, instructions: Instructions, language_model: str = "generic", nbest: int = NBEST
    ):
        if language_model not in LANGUAGE_MODELS:
            raise ValueError(
                f"language model {language_model!r} is unknown; choose one of "
                f"{', '.join(LANGUAGE_MODELS)}"
            )
        if nbest < 1:
            raise ValueError(f"nbest = {nbest} must be at least 1")
        self.instructions = instructions
        self.language_model = language_model
        self.nbest = nbest
        self._decoder = None

    @property
    def settings(self) -> dict:
        """Everything that changes what this decoder returns for given audio."""
        settings = {
            "recogniser": f"pocketsphinx {importlib.metadata.version('pocketsphinx')}",
            "language_model": self.language_model,
            "nbest": self.nbest,
            "sample_rate": SAMPLE_RATE,
            "search": SEARCH_OPTIONS,
            "state": STATE,
        }
        if self.language_model != "generic":
            # The generated grammar or model itself, so that a change to its generator
            # misses the cache; the generic model's settings (and keys) stay as they were.
            settings["sentences"] = list(self.instructions.sentences)
            settings["model"] = hashlib.sha256(self.model_text().encode()).hexdigest()[:16]
        return settings

    @property
    def settings_key(self) -> str:
        return hashlib.sha256(json.dumps(self.settings, sort_keys=True).encode()).hexdigest()[:16]

    def model_text(self) -> str | None:
        """The generated language model: the JSGF grammar (``grammar``) or the ARPA bigram
        model (``domain``) of the sentences; None for the generic model, which is
        pocketsphinx's own."""
        if self.language_model == "grammar":
            return _jsgf(self.instructions.sentences)
        if self.language_model == "domain":
            return _arpa_bigram(self.instructions.sentences)
        return None

    def _build(self):
        from pocketsphinx import Decoder

        if self.language_model == "generic":
            return Decoder(logfn="/dev/null", **SEARCH_OPTIONS)
        with tempfile.TemporaryDirectory() as folder:
            if self.language_model == "grammar":
                path = Path(folder) / "instructions.gram"
                path.write_text(self.model_text())
                return Decoder(logfn="/dev/null", lm=None, jsgf=str(path), **SEARCH_OPTIONS)
            path = Path(folder) / "domain.arpa"
            path.write_text(self.model_text())
            return Decoder(logfn="/dev/null", lm=str(path), **SEARCH_OPTIONS)

    def decode(self, samples: np.ndarray | None, rate: int = SAMPLE_RATE) -> Recognition:
        """The distinct n-best hypotheses of one utterance (mono float samples at ``rate``,
        resampled to 16 kHz if need be), or the reason there are none."""
        failure = diagnose(samples, rate)
        if failure != FAILURE_NONE:
            return Recognition(hypotheses=(), failure=failure)
        if rate != SAMPLE_RATE:
            samples = to_recognizer_format(samples, rate)
        if self._decoder is None:
            self._decoder = self._build()
        decoder = self._decoder
        decoder.reinit_feat()  # forget the cepstral mean and noise estimates of earlier audio
        decoder.start_utt()
        decoder.process_raw(pcm16(samples).tobytes(), full_utt=True)
        decoder.end_utt()
        if decoder.hyp() is None:
            return Recognition(hypotheses=(), failure=FAILURE_NOTHING_RECOGNISED)
        distinct: list[str] = []
        best = " ".join(decoder.hyp().hypstr.split())
        if best:
            distinct.append(best)
        for hypothesis in decoder.nbest():
            if hypothesis is None:
                continue
            text = " ".join(hypothesis.hypstr.split())
            if text and text not in distinct:
                distinct.append(text)
            if len(distinct) >= self.nbest:
                break
        if not distinct:
            return Recognition(hypotheses=(), failure=FAILURE_NOTHING_RECOGNISED)
        return Recognition(hypotheses=tuple(distinct))
