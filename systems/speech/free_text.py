"""Free understanding of one text: words -> roles -> slots -> one of the 8 action classes.

Normalise the text, look every word up in ``lexicon`` (an unknown word corrected by edit or
phoneme distance, at a cost in confidence), cut it into clauses (a correction starts over),
refuse negations, questions, statements and session words, fill each clause's verb and slots,
and let the first clause that names an action decide, with a confidence that falls for implied,
unknown and corrected words and under ``min_confidence`` refuses. The five steps and their
confidences: docs/speech.md ("Free understanding of one text").
"""

from __future__ import annotations

import dataclasses
import re
from collections.abc import Callable

from apprentice.systems.speech import lexicon as lx
from apprentice.systems.task.task_model import ACTIONS

EXPLICIT, IMPLIED = 0.95, 0.85
UNKNOWN_COST, CORRECTED_COST, SECOND_ACTION_COST = 0.15, 0.1, 0.2
MIN_CONFIDENCE = 0.5

_CONTRACTIONS = lx.compiled(lx.CONTRACTIONS)
_PHRASES = lx.compiled(lx.PHRASES)
_IRREGULAR = {
    "got": "get",
    "gotten": "get",
    "took": "take",
    "taken": "take",
    "brought": "bring",
    "held": "hold",
    "laid": "lay",
    "went": "go",
    "gone": "go",
    "came": "come",
    "swept": "sweep",
}
_CODE = {name: code for code, name in enumerate(ACTIONS)}


@dataclasses.dataclass(frozen=True)
class Reading:
    """What free understanding made of a text: ``action`` (None when refused),
    ``confidence`` and ``reason``."""

    action: int | None
    confidence: float
    reason: str


@dataclasses.dataclass
class _Word:
    text: str  # the word as looked up (corrected or lemmatised)
    said: str  # the word as given
    corrected: bool = False
    known: bool = True


@dataclasses.dataclass
class _Clause:
    words: list[_Word]
    start: int  # position of the first word in the whole text
    after_correction: bool


def words_of(text: str) -> list[str]:
    """Step 1: the normalised words of a text, commas standing for clause breaks."""
    s = text.lower().replace("\u2019", "'").replace("\u2018", "'")
    for pattern, replacement in _CONTRACTIONS:
        s = pattern.sub(replacement, s)
    s = re.sub(r"[,.;:!?()\"]+", " , ", s)
    s = re.sub(r"[^a-z0-9' ,-]+", " ", s).replace("'", " ")
    s = " ".join(s.split())
    for pattern, replacement in _PHRASES:
        s = pattern.sub(replacement, s)
    return s.split()


def lemma(word: str) -> str | None:
    """A known base form of ``word`` (-s, -es, -ed, -ing stripped, doubled consonants and a
    silent e restored), or None."""
    if word in _IRREGULAR:
        return _IRREGULAR[word]
    candidates = []
    for suffix in ("ing", "ed", "es", "s"):
        if word.endswith(suffix) and len(word) > len(suffix) + 2:
            stem = word[: -len(suffix)]
            candidates += [stem, stem + "e"]
            if len(stem) > 2 and stem[-1] == stem[-2]:
                candidates.append(stem[:-1])
    return next((c for c in candidates if c in lx.KNOWN), None)


class FreeText:
    """Free understanding of texts (plain Python). ``correct`` maps a word the lexicon lacks
    to a known content word, or None (no correction)."""

    def __init__(
        self,
        correct: Callable[[str], str | None] | None = None,
        min_confidence: float = MIN_CONFIDENCE,
    ):
        self.correct = correct or (lambda word: None)
        self.min_confidence = min_confidence

    def look_up(self, words: list[str]) -> list[_Word]:
        """Step 2: known, lemmatised or corrected words; fillers and repeats dropped."""
        looked: list[_Word] = []
        for word in words:
            if word == "," or word in lx.KNOWN:
                entry = _Word(word, word)
            elif (base := lemma(word)) is not None:
                entry = _Word(base, word)
            elif (fixed := self.correct(word)) is not None:
                entry = _Word(fixed, word, corrected=True)
            else:
                entry = _Word(word, word, known=False)
            if entry.text in lx.FILLERS:
                continue
            if looked and looked[-1].text == entry.text and entry.text != ",":
                continue
            looked.append(entry)
        return looked

    def read(self, text: str) -> Reading:
        words = self.look_up(words_of(text))
        clauses = _clauses(words)
        if not clauses:
            return Reading(None, 0.0, "no words but fillers" if text.strip() else "no words")
        objects = [(i, lx.OBJECTS[w.text]) for i, w in enumerate(words) if w.text in lx.OBJECTS]
        corrections = [k for k, c in enumerate(clauses) if c.after_correction]
        counted = clauses[corrections[-1] :] if corrections else clauses
        readings = [_read_clause(c, objects) for c in counted]
        acted = [(r, c) for r, c in zip(readings, counted) if r.action is not None]
        if not acted:
            if corrections and not any(c.words for c in counted):
                return Reading(None, 0.0, "a correction with no instruction after it")
            refusals = [r for r in readings if r.reason]
            best = max(refusals, key=lambda r: r.confidence) if refusals else None
            return best or Reading(None, 0.0, "no action named")
        reading, clause = acted[0]
        confidence, notes = reading.confidence, []
        unknown = [w.said for w in clause.words if not w.known]
        corrected = [f"{w.said}->{w.text}" for w in clause.words if w.corrected]
        confidence -= UNKNOWN_COST * len(unknown) + CORRECTED_COST * len(corrected)
        if unknown:
            notes.append(f"unknown {', '.join(repr(u) for u in unknown)}")
        if corrected:
            notes.append(f"read {', '.join(corrected)}")
        if any(r.action != reading.action for r, _ in acted[1:]):
            confidence -= SECOND_ACTION_COST
            notes.append("the first of two instructions")
        if corrections:
            notes.append("after a correction")
        confidence = max(0.0, min(1.0, confidence))
        reason = reading.reason + (f" ({'; '.join(notes)})" if notes else "")
        if confidence < self.min_confidence:
            return Reading(
                None,
                round(confidence, 3),
                f"unsure: {reason}, confidence under {self.min_confidence}",
            )
        return Reading(reading.action, round(confidence, 3), reason)


def _clauses(words: list[_Word]) -> list[_Clause]:
    """Step 3: clauses at commas, and/then and corrections (a correction flags the clause
    after it, which may be empty: "go left, no")."""
    clauses: list[_Clause] = []
    current: list[_Word] = []
    start, flagged = 0, False
    for position, word in enumerate(words):
        if word.text in (",", "and", "then") or word.text in lx.CORRECTIONS:
            if current:
                clauses.append(_Clause(current, start, flagged))
                flagged = False
            flagged = flagged or word.text in lx.CORRECTIONS
            current, start = [], position + 1
            continue
        current.append(word)
    if current or flagged:
        clauses.append(_Clause(current, start, flagged))
    return clauses


def _slot_unknown(words: list[_Word], i: int) -> bool:
    """An unknown word standing where a noun goes: after a verb, determiner, adjective or
    preposition."""
    if words[i].known or i == 0:
        return False
    before = words[i - 1].text
    return (
        before in lx.VERBS
        or before in lx.DETERMINERS
        or before in lx.ADJECTIVES
        or before in lx.PREPOSITIONS
    )


def _read_clause(clause: _Clause, objects: list[tuple[int, str]]) -> Reading:
    """Step 4: one clause -> an action or a refusal with its reason (naming the words)."""
    words = clause.words
    texts = [w.text for w in words]
    if not words:
        return Reading(None, 0.0, "")
    if any(t in lx.NEGATIONS for t in texts):
        return Reading(None, 0.0, "negated: not an instruction to act")
    if texts[0] in lx.QUESTION_STARTS:
        return Reading(None, 0.0, "a question, not an instruction")
    if any(t in lx.COPULAS for t in texts):
        return Reading(None, 0.0, "a statement, not an instruction")
    if any(t in lx.FIRST_PERSON for t in texts):
        return Reading(None, 0.0, "the speaker speaks of themselves, not an instruction")
    verbs: list[tuple[str, str]] = []  # (kind, word as said)
    places: list[tuple[str, str]] = []
    things: list[tuple[str, str]] = []
    pronoun = None  # (position in the text, word as said)
    for i, (t, word) in enumerate(zip(texts, words)):
        before = texts[i - 1] if i else ""
        if t == "place" and (before in lx.DETERMINERS or before in lx.ADJECTIVES):
            continue  # "the place": a noun
        if (
            t in ("this", "that")
            and i + 1 < len(texts)
            and (
                texts[i + 1] in lx.OBJECTS or texts[i + 1] in lx.SURFACES or not words[i + 1].known
            )
        ):
            continue  # a determiner
        if t in lx.VERBS:
            verbs.append((lx.VERBS[t], word.said))
        elif t in lx.OBJECTS:
            things.append((lx.OBJECTS[t], word.said))
        elif t in lx.PLACES:
            places.append((lx.PLACES[t], word.said))
        elif t in lx.PRONOUNS and pronoun is None:
            pronoun = (clause.start + i, word.said)
    unknown_slot = [w.said for i, w in enumerate(words) if _slot_unknown(words, i)]
    surface = any(t in lx.SURFACES for t in texts)
    thing, named = things[0] if things else (None, "")
    if thing is None and pronoun is not None:
        thing = _antecedent(pronoun[0], objects)
        named = f"{pronoun[1]!r} for the {thing}"
    else:
        named = repr(named)
    kind, verb = next((v for v in verbs if v[0] != "go"), verbs[0] if verbs else (None, ""))
    if kind == "get-or-go":
        kind = "get" if thing or not (places or "back" in texts) else "go"
    elif kind == "drop-or-go":
        kind = "drop" if thing else "go"
    if kind in ("get", "drop"):
        if thing is not None:
            return Reading(
                _CODE[f"{kind} {thing}"],
                IMPLIED if pronoun and not things else EXPLICIT,
                f"{kind} {thing}: verb {verb!r}, object {named}",
            )
        if unknown_slot:
            return Reading(
                None,
                0.0,
                f"{unknown_slot[0]!r} is not an object of this task (the sponge or the cup)",
            )
        return Reading(
            None, 0.0, f"{kind} what? {verb!r} names no object: say the sponge or the cup"
        )
    if kind == "clean":
        if unknown_slot and not (surface or things or places or pronoun):
            return Reading(None, 0.0, f"{unknown_slot[0]!r} is not part of this table")
        return Reading(_CODE["clean"], EXPLICIT, f"clean: verb {verb!r}")
    if kind == "go":
        return _go(places, texts, unknown_slot, EXPLICIT, f"verb {verb!r}")
    if "down" in texts and thing is not None:
        return Reading(_CODE[f"drop {thing}"], IMPLIED, f"drop {thing}: {named} 'down'")
    if places and not things:
        return _go(places, texts, unknown_slot, IMPLIED, "no verb")
    control = [t for t in texts if t in lx.CONTROL]
    if control:
        return Reading(
            None, 0.0, f"{control[0]!r} steers the session; it is not one of the 8 actions"
        )
    if things:
        return Reading(None, 0.0, f"names the {things[0][0]} but no action")
    return Reading(None, 0.0, "no action named")


def _go(
    places: list[tuple[str, str]],
    texts: list[str],
    unknown_slot: list[str],
    confidence: float,
    how: str,
) -> Reading:
    distinct = sorted({place for place, _ in places})
    if len(distinct) > 1:
        return Reading(None, 0.0, f"two places named ({' and '.join(distinct)}); name one")
    if distinct:
        said = next(word for place, word in places if place == distinct[0])
        return Reading(
            _CODE[f"go {distinct[0]}"], confidence, f"go {distinct[0]}: {how}, place {said!r}"
        )
    if "back" in texts:
        return Reading(_CODE["go home"], IMPLIED, f"go home: {how}, 'back'")
    if unknown_slot:
        return Reading(
            None, 0.0, f"{unknown_slot[0]!r} is not a place of this task (home, left or right)"
        )
    return Reading(None, 0.0, "go where? say home, left or right")


def _antecedent(position: int, objects: list[tuple[int, str]]) -> str | None:
    """The object a pronoun at ``position`` stands for: the nearest one named before it, else
    the first named after it."""
    before = [o for i, o in objects if i < position]
    after = [o for i, o in objects if i > position]
    return before[-1] if before else (after[0] if after else None)
