"""A run folder: the resolved config, one part file per finished task, and the assembled results.

Layout of ``--out``::

    config.yaml               the resolved config; a rerun must match it
    parts/<setup>/runs_<first>-<last>.npz
                              one file per finished task, written whole or not at all
    episodes.csv, summary.json, qtables.npz, fig11.png
                              assembled from the parts once every task is done

Every file is written to a temporary name in the same folder and renamed into place, so a
killed run never leaves a half-written file, and a rerun with the same ``--out`` skips the
tasks whose part files exist.
"""

from __future__ import annotations

import dataclasses
import io
import zipfile
from pathlib import Path

import numpy as np
import yaml

from apprentice.systems.atomic_file import write_atomically
from apprentice.systems.errors import UsageError

CONFIG_FILE = "config.yaml"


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
    """The output folder of one experiment (see the module docstring)."""

    def __init__(self, root: str | Path):
        self.root = Path(root)

    def claim(self, config_text: str) -> None:
        """Make the folder ours: create it with ``config_text``, or check that it matches.

        Raises UsageError, touching nothing, when the folder holds results of another config.
        """
        config_path = self.root / CONFIG_FILE
        if self.root.exists() and not self.root.is_dir():
            raise UsageError(f"--out {self.root} is a file, not a folder; choose another --out")
        if config_path.exists():
            existing = config_path.read_text()
            if existing != config_text:
                raise UsageError(
                    f"--out {self.root} holds results of a different config "
                    f"({_first_difference(existing, config_text)}); use another --out, or "
                    f"delete {self.root} to start afresh")
            self._remove_stale_temporaries()
            return
        if self.root.exists() and any(self.root.iterdir()):
            raise UsageError(f"--out {self.root} is not empty and holds no {CONFIG_FILE}; "
                             f"use an empty or new folder")
        write_atomically(config_path, config_text)

    def _remove_stale_temporaries(self) -> None:
        """Delete what a run killed in the middle of a write left: our own temporary files."""
        for stale in self.root.rglob(".*.tmp"):
            stale.unlink(missing_ok=True)

    def part_path(self, task: Task) -> Path:
        return self.root / "parts" / task.part_name

    def load_part(self, task: Task) -> dict[str, np.ndarray] | None:
        """The saved arrays of a finished task, or None where it is missing or unreadable."""
        path = self.part_path(task)
        if not path.exists():
            return None
        try:
            with np.load(path) as data:
                arrays = {name: data[name] for name in data.files}
        except (OSError, ValueError, zipfile.BadZipFile):
            return None
        if tuple(arrays.get("runs", ())) != task.runs:
            return None
        return arrays

    def save_part(self, task: Task, arrays: dict[str, np.ndarray]) -> None:
        write_atomically(self.part_path(task), npz_bytes(arrays))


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
            return (f"{field} is {old_flat.get(field)!r} there and {new_flat.get(field)!r} "
                    f"here")
    return "the config files differ"
