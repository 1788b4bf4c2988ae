"""Reading the input files a user can name (scenarios, sentences, microphone profiles, weights,
Q-tables) with errors that name the file, refused by their size before they are read.

Every such file is small (a scenario or profile: a few kB; the shipped weights: tens of kB); a
huge one is a mistake, and reading it whole first (as ``Path.read_bytes`` does) costs as much
memory before anything can say so (a 1 GB scenario reached 2.1 GB resident before "not valid
YAML").
"""

from __future__ import annotations

import os
import stat
from pathlib import Path

import yaml

from apprentice.systems.errors import UsageError

DATA_FILE_LIMIT = 4 * 1024 * 1024
"""The largest YAML data file read (bytes)."""


def read_bytes_at_most(
    path: str | Path, limit: int, what: str, error: type[Exception] = UsageError
) -> bytes:
    """The bytes of the regular file ``path``; ``error`` naming it (``what`` says what kind of
    file it is) when it is not a regular file (a FIFO is never waited on) or holds more than
    ``limit`` bytes (checked before reading, and while reading, should it grow). OSError from
    opening it (missing, not permitted) passes through."""
    fd = os.open(path, os.O_RDONLY | os.O_NONBLOCK)
    with os.fdopen(fd, "rb") as handle:
        info = os.fstat(fd)
        if not stat.S_ISREG(info.st_mode):
            raise error(f"{what} {path} is not a regular file; give a file")
        data = handle.read(limit + 1) if info.st_size <= limit else b""
        if info.st_size > limit or len(data) > limit:
            raise error(
                f"{what} {path} is {_size(max(info.st_size, len(data)))}, more than the "
                f"{_size(limit)} such a file can be; give the right file"
            )
    return data


def _size(count: int) -> str:
    return f"{count / 1024 / 1024:.1f} MB" if count >= 1024 * 1024 else f"{count} bytes"


def read_yaml_file(path: str, error: type[Exception], what: str):
    """The parsed contents of ``path``; ``error`` naming the file when it is missing, too large
    (``DATA_FILE_LIMIT``) or is not valid YAML (``what`` says what kind of file it is, e.g.
    "instruction file")."""
    file = Path(path)
    if not file.is_file():
        raise error(f"{what} {path!r} does not exist")
    try:
        text = read_bytes_at_most(file, DATA_FILE_LIMIT, what, error).decode()
        return yaml.safe_load(text)
    except yaml.YAMLError as problem:
        raise error(f"{path}: not valid YAML ({problem})") from None
    except UnicodeDecodeError as problem:
        raise error(f"{path}: not UTF-8 text (byte {problem.start}); save it as UTF-8") from None
    except OSError as problem:
        raise error(f"{what} {path}: cannot be read ({problem.strerror})") from None
