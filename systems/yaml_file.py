"""Reading the project's YAML data files (sentences, microphone profiles) with errors that
name the file."""

from __future__ import annotations

from pathlib import Path

import yaml


def read_yaml_file(path: str, error: type[Exception], what: str):
    """The parsed contents of ``path``; ``error`` naming the file when it is missing or is not
    valid YAML (``what`` says what kind of file it is, e.g. "instruction file")."""
    file = Path(path)
    if not file.is_file():
        raise error(f"{what} {path!r} does not exist")
    try:
        return yaml.safe_load(file.read_text())
    except yaml.YAMLError as problem:
        raise error(f"{path}: not valid YAML ({problem})") from None
