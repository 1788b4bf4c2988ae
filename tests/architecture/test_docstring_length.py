"""A docstring says what and why in at most 20 lines; a longer explanation (rules, derivations,
tables) lives in one file under docs/, which the docstring names."""

import ast
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]
PACKAGES = ("apprentice", "systems", "diagrams", "models")
MAX_LINES = 20
SOURCES = sorted(
    path.relative_to(ROOT).as_posix()
    for folder in PACKAGES
    for path in (ROOT / folder).rglob("*.py")
)
DOCUMENTED = (ast.Module, ast.ClassDef, ast.FunctionDef, ast.AsyncFunctionDef)


def long_docstrings(text: str, limit: int = MAX_LINES) -> list[tuple[str, int]]:
    """Each module, class or function docstring in ``text`` over ``limit`` lines: (name, lines)."""
    found = []
    for node in ast.walk(ast.parse(text)):
        if isinstance(node, DOCUMENTED):
            docstring = ast.get_docstring(node, clean=False)
            if docstring is not None and len(docstring.splitlines()) > limit:
                found.append((getattr(node, "name", "<module>"), len(docstring.splitlines())))
    return found


def test_the_check_finds_a_long_docstring_at_every_level():
    body = "\n".join(f"line {i}" for i in range(MAX_LINES + 1))
    short = "\n".join(f"line {i}" for i in range(MAX_LINES))
    source = (
        f'"""{body}"""\n'
        f'class C:\n    """{short}"""\n'
        f'    def f(self):\n        """{body}"""\n'
        f'def g():\n    """{body}"""\n'
    )
    assert sorted(long_docstrings(source)) == [("<module>", 21), ("f", 21), ("g", 21)]


@pytest.mark.parametrize("source", SOURCES)
def test_no_docstring_is_longer_than_20_lines(source):
    assert long_docstrings((ROOT / source).read_text()) == []
