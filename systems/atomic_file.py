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

TEMPORARY_MARK = ".apprentice-"
"""What every temporary name of ``write_atomically`` holds: ``.<name>.apprentice-XXXXXXXX.tmp``
(``XXXXXXXX``: ``tempfile``'s eight random characters), so that a cleanup deletes our own
leftovers and nothing else."""

_TEMPORARY_NAME = re.compile(r"\..+" + re.escape(TEMPORARY_MARK) + r"[a-z0-9_]{8}\.tmp")


def is_temporary_name(name: str) -> bool:
    """Whether ``name`` is a temporary file name that ``write_atomically`` makes."""
    return _TEMPORARY_NAME.fullmatch(name) is not None


def write_atomically(path: Path, data: bytes | str) -> None:
    """Write ``data`` to ``path`` through a temporary file and an atomic rename."""
    path = Path(path)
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
