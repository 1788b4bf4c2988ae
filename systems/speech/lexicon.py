"""The words of the cleaning task that free understanding knows: verbs, objects, places, and the
words that carry no instruction (politeness, fillers, function words).

Written by hand for the task's 8 action classes; every word maps to one role. ``VERBS`` maps a
verb (base form; ``free_text.lemma`` strips -s, -ed, -ing) to its kind: ``get``, ``drop``,
``clean``, ``go``, or ``get-or-go`` / ``drop-or-go`` for verbs whose meaning depends on the
object (``get the cup`` / ``get back home``; ``return the sponge`` / ``return home``).
``PHRASES`` rewrites multi-word expressions into one known word before the words are looked
up. Unknown words are not errors: they lower the confidence, and an unknown noun where the
object or place should be is a refusal ("go to the kitchen").
"""

from __future__ import annotations

import re

VERBS = {
    **dict.fromkeys(
        (
            "grab",
            "fetch",
            "pick",
            "grasp",
            "lift",
            "collect",
            "hold",
            "bring",
            "seize",
            "retrieve",
            "obtain",
            "snatch",
            "raise",
            "carry",
            "hand",
        ),
        "get",
    ),
    "take": "get",
    "get": "get-or-go",
    **dict.fromkeys(
        ("drop", "put", "place", "release", "leave", "set", "lay", "deposit", "lower", "unload"),
        "drop",
    ),
    "return": "drop-or-go",
    **dict.fromkeys(
        (
            "clean",
            "wipe",
            "scrub",
            "wash",
            "rub",
            "mop",
            "scour",
            "polish",
            "dust",
            "tidy",
            "sweep",
            "brush",
        ),
        "clean",
    ),
    **dict.fromkeys(
        (
            "go",
            "move",
            "head",
            "come",
            "shift",
            "travel",
            "turn",
            "slide",
            "proceed",
            "walk",
            "drive",
            "reach",
            "steer",
        ),
        "go",
    ),
}

OBJECTS = {
    **dict.fromkeys(("sponge", "scrubber", "rag", "cloth", "washcloth"), "sponge"),
    **dict.fromkeys(("cup", "mug", "glass", "tumbler", "beaker"), "cup"),
}

PLACES = {
    **dict.fromkeys(
        ("home", "start", "starting", "beginning", "base", "origin", "rest", "resting"), "home"
    ),
    "left": "left",
    "right": "right",
}

SURFACES = frozenset(
    (
        "table",
        "tabletop",
        "surface",
        "side",
        "zone",
        "area",
        "part",
        "half",
        "spot",
        "point",
        "position",
        "place",
        "dirt",
        "mess",
        "stain",
        "stains",
        "crumbs",
        "spill",
        "grime",
        "top",
        "desk",
        "section",
        "corner",
        "edge",
        "end",
        "location",
        "pose",
    )
)
"""Nouns of the table and its zones: they fill the object slot of ``clean`` and the place
slot of ``go`` without naming an object or a place themselves."""

PRONOUNS = frozenset(("it", "them", "this", "that", "one"))
DETERMINERS = frozenset(
    (
        "the",
        "a",
        "an",
        "some",
        "my",
        "your",
        "our",
        "its",
        "this",
        "that",
        "these",
        "those",
        "which",
    )
)
PREPOSITIONS = frozenset(
    (
        "to",
        "on",
        "at",
        "into",
        "onto",
        "in",
        "toward",
        "towards",
        "by",
        "near",
        "from",
        "of",
        "with",
        "off",
        "for",
        "over",
        "up",
        "down",
        "away",
        "back",
        "out",
        "there",
        "here",
        "around",
        "through",
        "across",
        "again",
        "where",
    )
)
ADJECTIVES = frozenset(
    (
        "dirty",
        "clean",
        "cleaned",
        "wet",
        "yellow",
        "blue",
        "green",
        "red",
        "little",
        "big",
        "small",
        "other",
        "same",
        "far",
        "near",
        "whole",
        "entire",
        "first",
        "second",
        "next",
        "last",
        "original",
        "usual",
        "initial",
        "messy",
        "filthy",
        "soiled",
        "empty",
        "old",
    )
)
FILLERS = frozenset(
    (
        "uh",
        "um",
        "er",
        "erm",
        "uhm",
        "umm",
        "uhh",
        "hmm",
        "hm",
        "ah",
        "eh",
        "mm",
        "mmm",
        "like",
        "well",
        "so",
        "okay",
        "ok",
        "alright",
        "oh",
    )
)
"""Words that carry nothing at all; "like" and "well" are fillers when they are not part of a
frame ("i would like you to" is rewritten before fillers are dropped)."""

POLITE = frozenset(
    (
        "please",
        "could",
        "can",
        "would",
        "will",
        "you",
        "kindly",
        "now",
        "then",
        "next",
        "just",
        "me",
        "us",
        "and",
        "also",
        "hey",
        "robot",
        "baxter",
        "apprentice",
        "mind",
        "yourself",
        "quickly",
        "slowly",
        "carefully",
        "gently",
        "go-ahead",
        "thanks",
        "maybe",
        "finally",
        "immediately",
        "right-away",
        "should",
        "must",
        "may",
        "might",
        "do",
        "yet",
        "too",
        "very",
        "all",
        "again",
        "already",
        "more",
        "bit",
    )
)
"""Politeness, address and request frames: they neither name an action nor make a text
something other than an instruction."""

NEGATIONS = frozenset(("not", "never", "nothing", "no-need", "without"))
CORRECTIONS = frozenset(
    (
        "no",
        "nope",
        "sorry",
        "actually",
        "rather",
        "instead",
        "oops",
        "i-mean",
        "wait",
        "correction",
        "scratch-that",
        "nah",
    )
)
"""Words after which a speaker starts over: what follows replaces what came before."""
CONTROL = frozenset(("stop", "pause", "resume", "halt", "freeze", "continue", "quit", "exit"))
"""Words that steer a teaching session rather than ask for one of the 8 actions."""
QUESTION_STARTS = frozenset(
    (
        "what",
        "where",
        "when",
        "why",
        "who",
        "whom",
        "whose",
        "how",
        "which",
        "is",
        "are",
        "am",
        "was",
        "were",
        "does",
        "did",
        "do",
        "have",
        "has",
        "had",
        "isn't",
        "shall",
        "should",
    )
)
COPULAS = frozenset(
    (
        "is",
        "are",
        "am",
        "was",
        "were",
        "be",
        "been",
        "being",
        "looks",
        "look",
        "seems",
        "seem",
        "feels",
        "feel",
        "sounds",
        "sound",
        "gets",
    )
)
FIRST_PERSON = frozenset(("i", "we"))

CONTRACTIONS = (
    (r"\bcan't\b", "can not"),
    (r"\bwon't\b", "will not"),
    (r"\bain't\b", "is not"),
    (r"n't\b", " not"),
    (r"'re\b", " are"),
    (r"'m\b", " am"),
    (r"'ll\b", " will"),
    (r"'ve\b", " have"),
    (r"'d\b", " would"),
    (r"\blet's\b", "let-us"),
    (r"\b(it|that|what|where|who|there|here|how|he|she)'s\b", r"\1 is"),
    (r"'s\b", ""),
)

PHRASES = (
    # self-corrections and discourse markers
    (r"\bi mean\b", " i-mean "),
    (r"\bscratch that\b", " scratch-that "),
    (r"\ball right\b", "alright"),
    (r"\bright (now|away)\b", "right-away"),
    (r"\bgo ahead and\b", "go-ahead"),
    (r"\bno need to\b", "no-need"),
    (r"\bthank you\b", "thanks"),
    # request frames that would otherwise read as questions or statements
    (r"\bwhy (do|would) not (you|we)\b", "please"),
    (r"\bhow about (you|we)\b", "please"),
    (r"\bwould you mind\b", "please"),
    (r"\bdo you mind\b", "please"),
    (
        r"\b(would|could|will)? ?(you )?be (so kind as|kind enough|good enough|a dear and)( to)?\b",
        "please",
    ),
    (r"\bi (said|say|told you to|asked you to)\b", "please"),
    (r"\b(i|we) (would like|want|need|wish|would love) (you|u) to\b", "please"),
    (r"\b(i|we) (would like|want|need) to see you\b", "please"),
    (r"\bit is time to\b", "please"),
    (r"\btime to\b", "please"),
    (r"\blet-us\b", "please"),
    (r"^(start|begin)( by)?\b", "please"),
    (r"\b(can|could|would|will) (you|u)\b", "please"),
    (r"\byou (can|could|should|may)\b", "please"),
    # multi-word verbs
    (r"\blet go of\b", "release"),
    (r"\blet (?:(the|that|this|your) )?(\w+) go\b", r"release \1 \2"),
    (r"\blet (it|them) go\b", r"release \1"),
    (r"\b(take|get|grab|catch) a? ?hold of\b", "grab"),
    (r"\bget rid of\b", "clean"),
    (r"\bgive (.*?) ?an? (wipe|scrub|clean|wash|rub|polish|mop)\b", r"\2 \1"),
    (r"\bwhere you (started|start|began|begin|were)\b", "home"),
    (r"\bhome (position|spot|place|point|base)\b", "home"),
)


def compiled(rules) -> tuple[tuple[re.Pattern, str], ...]:
    return tuple((re.compile(pattern), replacement) for pattern, replacement in rules)


KNOWN = (
    frozenset(VERBS)
    | frozenset(OBJECTS)
    | frozenset(PLACES)
    | SURFACES
    | PRONOUNS
    | DETERMINERS
    | PREPOSITIONS
    | ADJECTIVES
    | FILLERS
    | POLITE
    | NEGATIONS
    | CORRECTIONS
    | CONTROL
    | QUESTION_STARTS
    | COPULAS
    | FIRST_PERSON
)
"""Every word the lexicon gives a role."""

CONTENT = frozenset(VERBS) | frozenset(OBJECTS) | frozenset(PLACES) | SURFACES
"""The words a misspelt word may be corrected to."""

HEARD = frozenset(
    (
        "sponge",
        "cup",
        "mug",
        "home",
        "left",
        "right",
        "get",
        "grab",
        "take",
        "pick",
        "lift",
        "drop",
        "put",
        "place",
        "release",
        "clean",
        "wipe",
        "scrub",
        "go",
        "move",
        "table",
        "side",
    )
)
"""The words a misheard word may be corrected to: the task's objects and places and its most
common verbs (the rarer synonyms sound like too many other words: mop/mob, wash/watch)."""
