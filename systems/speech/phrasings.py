"""Common phrasings of the 8 action classes, generated from the lexicon's verbs, objects and
places: a larger sentence list for the phonetic matcher, so that speech the recogniser got
wrong can still be matched to the nearest phrasing when it is a paraphrase rather than one of
the 33 sentences ("grab the mug" heard as "grab the mob").

Each phrasing is a verb (or verb with particle) and its object or place, in the orders people
use ("put down the cup", "put the cup down"); politeness is not part of them: ``core`` strips
it (and fillers) from a hypothesis before it is matched.
"""

from __future__ import annotations

import functools

from apprentice.systems.speech import lexicon
from apprentice.systems.speech.free_text import words_of
from apprentice.systems.speech.instructions import Instructions
from apprentice.systems.task.task_model import action_code

GET = ("get", "grab", "take", "fetch", "lift", "grasp", "hold", "collect", "bring")
DROP = ("drop", "place", "release", "leave", "let go of", "put down", "set down", "lay down")
DROP_SPLIT = (
    "put {} down",
    "set {} down",
    "lay {} down",
    "put {} away",
    "put {} back",
    "let {} go",
)
GO = ("go", "move", "head", "come", "shift", "get")
CLEAN = ("clean", "wipe", "scrub", "wash", "rub")
OBJECT_WORDS = {"sponge": ("sponge",), "cup": ("cup", "mug")}


def _phrasings() -> list[tuple[str, str]]:
    """(phrasing, class name) pairs, without duplicates."""
    rows: list[tuple[str, str]] = []
    for thing, names in OBJECT_WORDS.items():
        for name in names:
            the = f"the {name}"
            rows += [(f"{verb} {the}", f"get {thing}") for verb in GET]
            rows += [
                (f"pick up {the}", f"get {thing}"),
                (f"pick {the} up", f"get {thing}"),
                (f"take hold of {the}", f"get {thing}"),
            ]
            rows += [(f"{verb} {the}", f"drop {thing}") for verb in DROP]
            rows += [(form.format(the), f"drop {thing}") for form in DROP_SPLIT]
    for place in ("left", "right"):
        rows += [
            (place, f"go {place}"),
            (f"the {place} side", f"go {place}"),
            (f"to the {place}", f"go {place}"),
            (f"over on the {place}", f"go {place}"),
        ]
        for verb in GO:
            rows += [
                (f"{verb} {place}", f"go {place}"),
                (f"{verb} to the {place}", f"go {place}"),
                (f"{verb} over to the {place}", f"go {place}"),
                (f"{verb} to the {place} side", f"go {place}"),
            ]
    rows += [
        ("home", "go home"),
        ("back home", "go home"),
        ("return home", "go home"),
        ("return to the start", "go home"),
    ]
    for verb in GO:
        rows += [
            (f"{verb} home", "go home"),
            (f"{verb} back home", "go home"),
            (f"{verb} back to the start", "go home"),
            (f"{verb} to the home position", "go home"),
        ]
    for verb in CLEAN:
        rows += [
            (verb, "clean"),
            (f"{verb} the table", "clean"),
            (f"{verb} it", "clean"),
            (f"{verb} this side", "clean"),
            (f"{verb} the dirt", "clean"),
        ]
    return list(dict(rows).items())


# what ``core`` strips: politeness, address and fillers
_NOT_CORE = lexicon.POLITE | lexicon.FILLERS | {",", "for", "me"}


@functools.lru_cache(maxsize=1)
def phrasings() -> Instructions:
    """The phrasings as an instruction set (what ``PhoneticMatcher`` takes)."""
    rows = _phrasings()
    return Instructions(
        sentences=tuple(p for p, _ in rows),
        classes=tuple(action_code(c) for _, c in rows),
        source="apprentice.systems.speech.phrasings",
    )


def core(hypothesis: str) -> str:
    """A hypothesis without politeness, address and fillers ("could you please grab the
    sponge" -> "grab the sponge"): the part a phrasing may match."""
    return " ".join(w for w in words_of(hypothesis) if w not in _NOT_CORE)
