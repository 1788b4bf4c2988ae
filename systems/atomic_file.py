"""The project's one way to write a file: whole or not at all.

Results, caches, weights, figures and recordings are written through a temporary file in the
target's folder and an atomic rename, so a killed process never leaves half a file where a
finished one is expected, and readers never see a partial write.
"""

from __future__ import annotations

import os
import re
import tempfile
from pathlib import Path

from apprentice.systems.errors import ApprenticeError

TEMPORARY_MARK = ".apprentice-"
"""What every temporary name of ``write_atomically`` holds: ``.<name>.apprentice-XXXXXXXX.tmp``
(``XXXXXXXX``: ``tempfile``'s eight random characters), so that a cleanup deletes our own
leftovers and nothing else."""

_TEMPORARY_NAME = re.compile(r"\.(.+)" + re.escape(TEMPORARY_MARK) + r"[a-z0-9_]{8}\.tmp")


def is_temporary_name(name: str) -> bool:
    """Whether ``name`` is a temporary file name that ``write_atomically`` makes."""
    return _TEMPORARY_NAME.fullmatch(name) is not None


def temporary_target(name: str) -> str | None:
    """The file name a temporary of ``write_atomically`` was to become (``episodes.csv`` for
    ``.episodes.csv.apprentice-k3x_9q2z.tmp``), or None for any other name."""
    match = _TEMPORARY_NAME.fullmatch(name)
    return match.group(1) if match else None


def write_atomically(path: Path, data: bytes | str) -> None:
    """Write ``data`` to ``path`` through a temporary file and an atomic rename. A ``path``
    that is a folder or another non-file (a FIFO, a device) is an ApprenticeError naming it:
    the rename would fail there, or replace what is not ours to replace."""
    path = Path(path)
    if path.exists() and not path.is_file():
        kind = "a folder" if path.is_dir() else "not a regular file"
        raise ApprenticeError(
            f"{path} is {kind}, where a file is to be written; move it away and run again"
        )
    path.parent.mkdir(parents=True, exist_ok=True)
    payload = data.encode() if isinstance(data, str) else data
    fd, tmp = tempfile.mkstemp(
        dir=path.parent, prefix=f".{path.name}{TEMPORARY_MARK}", suffix=".tmp"
    )
    try:
        os.fchmod(fd, 0o644)
        with os.fdopen(fd, "wb") as handle:
            handle.write(payload)
            handle.flush()
            os.fsync(handle.fileno())
        os.replace(tmp, path)
    except BaseException:
        Path(tmp).unlink(missing_ok=True)
        raise
