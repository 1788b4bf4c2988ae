"""One writer per results folder: an exclusive lock held for the life of the command.

``lock_folder(root, command)`` takes an exclusive ``fcntl.flock`` on ``root/.apprentice.lock``
and keeps it until the process ends, so two commands (two ``teach`` sessions, a ``reproduce``
and a ``sweep``, ...) never write the same ``--out`` at once: the second gets one line naming the
folder and the process that holds it. The lock file records that process's id and command; it
stays in the folder (an empty, hidden file) and means nothing once no process holds its lock.

``forget_unused_folders()`` removes the folders this process created that hold nothing but the
lock and a command's own bookkeeping, so a command whose start fails after its folder was made
(a refused device, a bad file found late) leaves no new folder behind.
"""

from __future__ import annotations

import fcntl
import os
import shutil
from pathlib import Path

from apprentice.systems.atomic_file import is_temporary_name
from apprentice.systems.errors import UsageError

LOCK_FILE = ".apprentice.lock"
BOOKKEEPING = frozenset({LOCK_FILE, "command.txt", "config.yaml", "grid.yaml"})
"""What a folder holds before its command has produced anything (the lock, the owner, the
configs): a folder made by this process holding only these is removed when its command fails."""

_held: dict[Path, int] = {}
"""The lock file descriptors this process holds, by folder; kept open for its life."""
_created: list[Path] = []
"""The folders this process created, in creation order."""


def lock_folder(root: str | Path, command: str) -> None:
    """Make this process the only writer of the folder ``root`` until it ends.

    Raises UsageError naming the folder and, where it can be read, the other process (its pid
    and command) when another process holds the lock. Idempotent within one process.
    """
    root = Path(root)
    key = root.resolve()
    if key in _held:
        if _same_file(_held[key], root / LOCK_FILE):
            return
        os.close(_held.pop(key))  # the folder was deleted and made again since
    while True:
        fd = os.open(root / LOCK_FILE, os.O_RDWR | os.O_CREAT | os.O_CLOEXEC, 0o644)
        try:
            fcntl.flock(fd, fcntl.LOCK_EX | fcntl.LOCK_NB)
        except BlockingIOError:
            holder = _read_holder(fd)
            os.close(fd)
            raise UsageError(
                f"--out {root} is in use by {holder or 'another process'}; wait for it to "
                f"end, or use another --out"
            ) from None
        if _same_file(fd, root / LOCK_FILE):
            break
        os.close(fd)  # the lock file was replaced while we waited: lock the new one
    os.ftruncate(fd, 0)
    os.pwrite(fd, f"{os.getpid()} apprentice {command}\n".encode(), 0)
    _held[key] = fd


def make_folder(root: str | Path) -> None:
    """Create ``root`` and its missing parents, remembering the topmost folder this call made
    itself (not one another process made meanwhile), for ``forget_unused_folders``. OSError as
    ``os.mkdir`` raises it."""
    root = Path(root).absolute()
    missing = [path for path in (root, *root.parents) if not path.exists()]
    made = None
    for path in reversed(missing):
        try:
            path.mkdir()
        except FileExistsError:
            if not path.is_dir():
                raise
            continue
        made = made or path
    if made is not None:
        _created.append(made.resolve())


def created_count() -> int:
    """How many folders this process has made so far (a mark for ``forget_unused_folders``)."""
    return len(_created)


def forget_unused_folders(since: int = 0) -> None:
    """Remove every folder this process made after mark ``since`` (``created_count``) that
    holds only bookkeeping (see ``BOOKKEEPING``) and empty folders: no result, nothing a user
    put there, and no lock another process holds."""
    while len(_created) > since:
        root = _created.pop()
        if not root.is_dir() or not _holds_only_bookkeeping(root) or _locked_elsewhere(root):
            continue
        fd = _held.pop(root, None)
        if fd is not None:
            os.close(fd)
        shutil.rmtree(root, ignore_errors=True)


def _locked_elsewhere(root: Path) -> bool:
    """Whether another process holds the lock of ``root`` or of a folder under it."""
    for lock in root.rglob(LOCK_FILE):
        if lock.parent.resolve() in _held:
            continue
        try:
            fd = os.open(lock, os.O_RDONLY | os.O_CLOEXEC)
        except OSError:
            continue
        try:
            fcntl.flock(fd, fcntl.LOCK_SH | fcntl.LOCK_NB)
        except BlockingIOError:
            return True
        finally:
            os.close(fd)
    return False


def _holds_only_bookkeeping(root: Path) -> bool:
    for path in root.rglob("*"):
        if path.is_symlink() or not (path.is_dir() or path.is_file()):
            return False
        if path.is_file() and path.name not in BOOKKEEPING and not is_temporary_name(path.name):
            return False
    return True


def _same_file(fd: int, path: Path) -> bool:
    """Whether ``fd`` is still the file at ``path`` (not one deleted or replaced since)."""
    try:
        held, current = os.fstat(fd), os.stat(path)
    except OSError:
        return False
    return (held.st_dev, held.st_ino) == (current.st_dev, current.st_ino)


def _read_holder(fd: int) -> str:
    """``apprentice <command> (pid N)`` as the holder wrote it, or "" if unreadable."""
    try:
        pid, _, command = os.pread(fd, 200, 0).decode().strip().partition(" ")
    except (OSError, UnicodeDecodeError):
        return ""
    return f"`{command}` (pid {pid})" if pid.isdigit() and command else ""
