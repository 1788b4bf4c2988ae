"""Docstrings and comments cite only what the repository holds: no "SPEC 5" nor "issue 10"
(documents of the project's making that are not in it; cite docs/ or state the fact). Read
with ``tokenize``, so only comments and string literals are searched, never code."""

import io
import re
import tokenize
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]
SOURCES = sorted(
    path.relative_to(ROOT).as_posix()
    for folder in ("apprentice", "systems", "diagrams", "models")
    for path in (ROOT / folder).rglob("*.py")
)
CITATION = re.compile(r"\bSPEC\b|\b[Ii]ssues? #?\d+")


def citations(source: str) -> list[str]:
    """``line: text`` of every comment or string literal in ``source`` that cites SPEC or an
    issue by number."""
    found = []
    for token in tokenize.generate_tokens(io.StringIO(source).readline):
        if token.type in (tokenize.COMMENT, tokenize.STRING) or (
            token.type == getattr(tokenize, "FSTRING_MIDDLE", None)
        ):
            for match in CITATION.finditer(token.string):
                line = token.start[0] + token.string[: match.start()].count("\n")
                found.append(f"{line}: {match.group(0)}")
    return found


@pytest.mark.parametrize("source", SOURCES)
def test_no_docstring_or_comment_cites_a_document_the_repository_lacks(source):
    assert citations((ROOT / source).read_text()) == []


@pytest.mark.parametrize(
    ("source", "found"),
    [
        ('"""The kinematics of SPEC 5."""\n', ["1: SPEC"]),
        ("x = 1  # as issue 10 measured\n", ["1: issue 10"]),
        ('def f():\n    """Text.\n\n    Issue #12 made it fast."""\n', ["4: Issue #12"]),
        ("SPEC_REFERENCE = {}  # reference figures\nspec = 2\n", []),
        ('"""See docs/baxter_station.md; the issue is speed."""\n', []),
    ],
)
def test_a_planted_citation_is_found(source, found):
    assert citations(source) == found
