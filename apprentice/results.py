"""A run folder: the resolved config, one part file per finished task, and the assembled results.

Layout of ``--out``::

    command.txt               the command that owns the folder (``reproduce``, ``sweep``,
                              ``simulate``, ``teach``, ``asr-eval``)
    config.yaml               the resolved config, its first line naming that command
                              (``CONFIG_HEADER``); a rerun must match it
    .apprentice.lock          held by the command writing the folder (``folder_lock``)
    parts/<setup>/runs_<first>-<last>.npz
                              one file per finished task, written whole or not at all
    episodes.csv, summary.json, qtables.npz, fig11.png
                              assembled from the parts once every task is done

Another command refuses the folder in one line, touching nothing: the owner is what the folder
holds (``command.txt``, config.yaml's first line, and files only one command writes:
``MARKS``), not one editable line. Every file is written to a temporary name in the same folder
and renamed into place, so a killed run never leaves a half-written file, and a rerun with the
same ``--out`` skips the tasks whose part files exist.
"""

from __future__ import annotations

import dataclasses
import io
import re
import time
import zipfile
import zlib
from pathlib import Path

import numpy as np
import yaml

from apprentice.folder_lock import (
    LOCK_FILE,
    created_count,
    forget_unused_folders,
    lock_folder,
    make_folder,
)
from apprentice.systems.atomic_file import temporary_target, write_atomically
from apprentice.systems.errors import UsageError

CONFIG_FILE = "config.yaml"
RESULT_FIELDS = (
    "episode_actions",
    "episode_rewards",
    "q",
    "advice_heard",
    "advice_followed",
    "advice_correct",
    "hearing_failures",
    "decisions",
)
"""The per-run arrays of a SarsaState that a task returns and a part file keeps (with
``runs``)."""
COMMAND_FILE = "command.txt"
"""Names the command that owns a run folder, so no command writes into another's results."""
CONFIG_HEADER = "# the resolved config of `apprentice {command}`; a rerun must match it\n"
"""The first line of a run folder's config.yaml: the config's own record of its command,
checked against ``command.txt`` (a YAML comment, so the file still loads as a scenario)."""
MARKS = {
    "reproduce": ("qtables.npz", "fig11.png", "summary.json"),
    "sweep": ("grid.yaml", "points", "summary.csv", "curves.png", "heatmap.png"),
    "teach": ("advice.csv", "session.json", "decisions.csv", "events.csv", "heard", "qtables"),
    "asr-eval": ("table2.csv", "table2_by_voice.csv", "table2.png"),
    "train-affordances": ("report.json", "dmlp.pt", "onehot.pt"),
}
"""Files and folders only one command writes at the top of its folder: a folder holding
another command's marks is that command's, whatever its ``command.txt`` says."""
OUTPUTS = ("episodes.csv", "failures.csv", "actions_per_episode.png")
"""Files at the top of a run folder that more than one command writes."""
_PART_NAME = re.compile(r"runs_\d{4,}-\d{4,}\.npz")


def npz_bytes(arrays: dict[str, np.ndarray]) -> bytes:
    """The bytes of a compressed .npz holding ``arrays`` (for ``write_atomically``)."""
    buffer = io.BytesIO()
    np.savez_compressed(buffer, **arrays)
    return buffer.getvalue()


@dataclasses.dataclass(frozen=True)
class Task:
    """One unit of work: some runs of one set-up, stepped together in one Diagram."""

    setup: str
    runs: tuple[int, ...]

    @property
    def part_name(self) -> str:
        return f"{self.setup}/runs_{self.runs[0]:04d}-{self.runs[-1]:04d}.npz"


class RunFolder:
    """The output folder of one experiment (see the module docstring), owned by ``command``
    (the subcommand's name, e.g. ``reproduce``)."""

    def __init__(self, root: str | Path, command: str):
        self.root = Path(root)
        self.command = command

    def claim(self, config_text: str, lock: bool = True) -> None:
        """Make the folder ours: create it with ``config_text``, or check that it is this
        command's and that its config matches; then hold its lock (``folder_lock``) for the
        rest of the process, unless ``lock`` is False (a folder inside one already held).

        Raises UsageError, touching nothing, when the folder belongs to another command, holds
        results of another config, is in use by another process, or cannot be created.
        """
        started = time.time()
        if self.root.exists() and not self.root.is_dir():
            raise UsageError(f"--out {self.root} is a file, not a folder; choose another --out")
        self._check(config_text)  # before the lock, so a refused folder is not touched
        new, mark = not self.root.exists(), created_count()
        if lock:
            self._create()
            try:
                lock_folder(self.root, self.command)
                if not new:
                    self._check(config_text)  # again: another process may have written since
            except UsageError:
                if new:
                    forget_unused_folders(mark)
                raise
        if (self.root / CONFIG_FILE).exists():
            self._remove_stale_temporaries(started)
            return
        self._create()
        # The owner first: a kill between the two writes leaves a folder this command resumes.
        write_atomically(self.root / COMMAND_FILE, f"{self.command}\n")
        write_atomically(
            self.root / CONFIG_FILE, CONFIG_HEADER.format(command=self.command) + config_text
        )

    def _check(self, config_text: str) -> None:
        """Refuse, in one line, a folder this command must not write (see ``claim``)."""
        if not self.root.is_dir():
            return
        config_path = self.root / CONFIG_FILE
        owner = self.refuse_foreign()
        if config_path.exists():
            if owner is None:
                raise UsageError(
                    f"--out {self.root} holds a {CONFIG_FILE} but no {COMMAND_FILE}, so "
                    f"nothing says which command wrote it; use another --out, or delete "
                    f"{self.root} to start afresh"
                )
            existing = _read_text(config_path)
            if self._config_command() is not None:  # ours (refuse_foreign checked it)
                existing = existing.partition("\n")[2]
            if existing != config_text:
                raise UsageError(
                    f"--out {self.root} holds results of a different config "
                    f"({_first_difference(existing, config_text)}); use another --out, or "
                    f"delete {self.root} to start afresh"
                )
            return
        if {path.name for path in self.root.iterdir()} - {COMMAND_FILE, LOCK_FILE}:
            raise UsageError(
                f"--out {self.root} is not empty and holds no {CONFIG_FILE}; "
                f"use an empty or new folder"
            )

    def refuse_foreign(self) -> str | None:
        """Refuse in one line a folder that another command owns: by its ``command.txt``, or
        by another command's marks (see ``MARKS``) whatever that line says. Returns the owner
        named in ``command.txt`` (this command, or None)."""
        owner = self.owner()
        if owner is not None and owner != self.command:
            raise UsageError(
                f"--out {self.root} holds the results of `apprentice {owner}` (see its "
                f"{COMMAND_FILE}); `apprentice {self.command}` will not write there: use "
                f"another --out, or delete {self.root} to start afresh"
            )
        for command, marks in MARKS.items():
            found = [name for name in marks if (self.root / name).exists()]
            if command != self.command and found:
                raise UsageError(
                    f"--out {self.root} holds {found[0]}, which `apprentice {command}` writes "
                    f"(whatever its {COMMAND_FILE} says); `apprentice {self.command}` will "
                    f"not write there: use another --out"
                )
        recorded = self._config_command()
        if recorded is not None and recorded != self.command:
            raise UsageError(
                f"--out {self.root} holds the config of `apprentice {recorded}` (see its "
                f"{CONFIG_FILE}), whatever its {COMMAND_FILE} says; `apprentice "
                f"{self.command}` will not write there: use another --out"
            )
        return owner

    def _config_command(self) -> str | None:
        """The command that config.yaml's first line names (``CONFIG_HEADER``), or None."""
        path = self.root / CONFIG_FILE
        if not path.is_file():
            return None
        header = _read_text(path).partition("\n")[0]
        recorded = header.partition("`apprentice ")[2].partition("`")[0]
        return recorded if header.startswith("# ") and recorded else None

    def owner(self) -> str | None:
        """The command named in the folder's ``command.txt``, or None when there is none (or it
        cannot be read)."""
        try:
            return (self.root / COMMAND_FILE).read_text().strip() or None
        except (OSError, UnicodeDecodeError):
            return None

    def _create(self) -> None:
        """Create the folder, or say in one line why it cannot be."""
        try:
            make_folder(self.root)
        except OSError as error:
            existing = next(p for p in (self.root, *self.root.parents) if p.exists())
            why = (
                f"{existing} is a file, not a folder"
                if not existing.is_dir()
                else error.strerror or type(error).__name__
            )
            raise UsageError(
                f"--out {self.root} cannot be created ({why}); choose a folder you can write to"
            ) from None

    def _remove_stale_temporaries(self, started: float) -> None:
        """Delete what a run killed in the middle of a write left: the temporary files of
        ``write_atomically`` (``.<name>.apprentice-XXXXXXXX.tmp``) of this folder's own outputs
        (see ``_is_own_output``) last written before ``started`` (the time this claim began),
        and no other file: not a temporary another process is writing now, nor one of a file
        the folder's command does not write."""
        for stale in self.root.rglob(".*.tmp"):
            target = temporary_target(stale.name)
            if target is None or not self._is_own_output(stale.parent / target):
                continue
            try:
                if stale.is_file() and stale.stat().st_mtime < started:
                    stale.unlink()
            except OSError:  # gone or replaced meanwhile: not ours to delete
                pass

    def _is_own_output(self, path: Path) -> bool:
        """Whether ``path`` is a file this folder's command writes: a part file
        (``parts/<setup>/runs_<first>-<last>.npz``, in this folder or a sweep point's), or a
        file at the top that the command writes (its bookkeeping, its marks, ``OUTPUTS``)."""
        if _PART_NAME.fullmatch(path.name) and path.parent.parent.name == "parts":
            return True
        own = {COMMAND_FILE, CONFIG_FILE, *MARKS.get(self.command, ()), *OUTPUTS}
        return path.parent == self.root and path.name in own

    def part_path(self, task: Task) -> Path:
        return self.root / "parts" / task.part_name

    def load_part(self, task: Task) -> dict[str, np.ndarray] | None:
        """The saved arrays of a finished task, or None where it is missing or damaged
        (empty, truncated, not an .npz, or not holding every result field with one row per run
        of the task): such a task is computed again. A folder or other non-file at its path is
        a UsageError naming it (checked before any task runs)."""
        path = self.part_path(task)
        if not path.exists():
            return None
        if (
            not path.is_file()
        ):  # a folder or a FIFO there: neither read (a FIFO blocks) nor replaced
            raise UsageError(
                f"{path} is {'a folder' if path.is_dir() else 'not a regular file'}, where a "
                f"part file belongs; move it away and rerun to compute that task again"
            )
        try:
            data = np.load(path)
            if not isinstance(data, np.lib.npyio.NpzFile):
                return None
            with data:
                arrays = {name: data[name] for name in data.files}
        except (OSError, ValueError, EOFError, KeyError, zipfile.BadZipFile, zlib.error):
            return None
        if tuple(arrays.get("runs", ())) != task.runs or not set(RESULT_FIELDS) <= set(arrays):
            return None
        if any(array.ndim == 0 or len(array) != len(task.runs) for array in arrays.values()):
            return None
        return arrays

    def save_part(self, task: Task, arrays: dict[str, np.ndarray]) -> None:
        write_atomically(self.part_path(task), npz_bytes(arrays))


def interrupted_note(root: str | Path) -> str:
    """What an interrupted run kept in ``root`` (a run folder, or a sweep's) and how to go on."""
    kept = sum(1 for _ in Path(root).glob("**/parts/*/*.npz"))
    if not kept:
        return "no task had finished yet; rerun the same command to run them"
    return (
        f"{kept} finished task(s) are kept in {root}/; rerun the same command to run only the rest"
    )


def _read_text(path: Path) -> str:
    """A bookkeeping file's text; one that cannot be read as text is a one-line UsageError."""
    try:
        return path.read_text()
    except (OSError, UnicodeDecodeError) as error:
        raise UsageError(
            f"{path} cannot be read ({getattr(error, 'strerror', None) or 'not UTF-8 text'}); "
            f"use another --out, or delete the folder to start afresh"
        ) from None


def _flatten(data, prefix: str = "") -> dict[str, object]:
    if isinstance(data, dict):
        flat = {}
        for key, value in data.items():
            flat.update(_flatten(value, f"{prefix}{key}."))
        return flat
    return {prefix.rstrip("."): data}


def _first_difference(old: str, new: str) -> str:
    """Name the first config field whose value differs, e.g. ``learner.alpha: 0.3 vs 0.5``."""
    try:
        old_flat, new_flat = _flatten(yaml.safe_load(old)), _flatten(yaml.safe_load(new))
    except yaml.YAMLError:
        return "its config.yaml is unreadable"
    for field in sorted(set(old_flat) | set(new_flat)):
        if old_flat.get(field) != new_flat.get(field):
            return f"{field} is {old_flat.get(field)!r} there and {new_flat.get(field)!r} here"
    return "the config files differ"
