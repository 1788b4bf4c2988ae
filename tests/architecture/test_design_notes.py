"""Design notes live in one place each: a docstring or a data file's comment that needs the long
explanation points to ``docs/``, and every ``docs/...`` it points to exists. The boundary
microphone's pressure-zone gain was explained three times (the module, the profile file, the
README); its physics is now in docs/speech.md alone."""

import re
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]
SOURCES = sorted(
    path.relative_to(ROOT).as_posix()
    for folder in ("apprentice", "systems", "diagrams", "models")
    for pattern in ("*.py", "*.yaml")
    for path in (ROOT / folder).rglob(pattern)
)
DOCS_REFERENCE = re.compile(r"\bdocs/[\w./-]*\w")


@pytest.mark.parametrize("source", SOURCES)
def test_every_docs_file_a_source_points_to_exists(source):
    text = (ROOT / source).read_text()
    missing = [ref for ref in DOCS_REFERENCE.findall(text) if not (ROOT / ref).exists()]
    assert missing == []


def test_the_pressure_zone_physics_is_explained_once():
    # The explanation's source (Waterhouse's energy density at a rigid wall) is cited in one
    # file; the model and its profile file point there.
    explained = [
        path.relative_to(ROOT).as_posix()
        for folder in ("apprentice", "systems", "diagrams", "models", "docs")
        for path in (ROOT / folder).rglob("*")
        if path.suffix in (".py", ".yaml", ".md") and "Waterhouse" in path.read_text()
    ]
    readme = (ROOT / "README.md").read_text()
    assert explained == ["docs/speech.md"] and "Waterhouse" not in readme
    for pointer in ("systems/speech/microphone_model.py", "models/microphones.yaml"):
        assert "docs/speech.md" in (ROOT / pointer).read_text(), pointer
