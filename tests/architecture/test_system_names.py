"""docs/ARCHITECTURE.md: every system inside a Diagram is named by the builder that adds it
(``DiagramBuilder.AddNamedSystem``), never by itself (``self.set_name``) and never left to
``AddSystem``'s default. Read from the source with ``ast``; a root Diagram's ``set_name`` on the
built diagram (not ``self``) is how a builder function names what it returns, and is allowed."""

import ast
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]
SOURCES = sorted(
    path.relative_to(ROOT).as_posix()
    for folder in ("apprentice", "systems", "diagrams", "models")
    for path in (ROOT / folder).rglob("*.py")
)


def naming_violations(path: Path) -> list[str]:
    """``self.set_name(...)`` and ``.AddSystem(...)`` calls in ``path``, as ``file:line`` texts."""
    found = []
    for node in ast.walk(ast.parse(path.read_text())):
        if not (isinstance(node, ast.Call) and isinstance(node.func, ast.Attribute)):
            continue
        target, called = node.func.value, node.func.attr
        by_itself = called == "set_name" and isinstance(target, ast.Name) and target.id == "self"
        if by_itself or called == "AddSystem":
            found.append(f"{path.name}:{node.lineno} {called}")
    return found


@pytest.mark.parametrize("source", SOURCES)
def test_every_system_is_named_by_its_builder(source):
    assert naming_violations(ROOT / source) == []


@pytest.mark.parametrize(
    ("source", "found"),
    [
        ("class S:\n    def __init__(self):\n        self.set_name('s')\n", ["p.py:3 set_name"]),
        ("builder.AddSystem(S())\n", ["p.py:1 AddSystem"]),
        ("builder.AddNamedSystem('s', S())\ndiagram.set_name('root')\n", []),
    ],
)
def test_a_planted_self_naming_is_caught(tmp_path, source, found):
    planted = tmp_path / "p.py"
    planted.write_text(source)
    assert naming_violations(planted) == found
