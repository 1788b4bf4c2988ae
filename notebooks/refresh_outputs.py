"""Execute the tutorial notebooks in full and save them with their outputs.

    python notebooks/refresh_outputs.py            # every notebook
    python notebooks/refresh_outputs.py 02_speech  # the ones whose names contain a word

Committed notebooks carry their outputs, so the figures show on a code host. Each saved notebook
records a hash of its cells' sources (``metadata.apprentice.source_sha256``);
``tests/app/test_notebooks.py`` fails when a cell was edited and the outputs not refreshed.
"""

from __future__ import annotations

import hashlib
import sys
from pathlib import Path

import nbformat
from nbclient import NotebookClient

HERE = Path(__file__).resolve().parent


def source_hash(notebook) -> str:
    """The hash of every cell's type and source, in order."""
    digest = hashlib.sha256()
    for cell in notebook.cells:
        digest.update(cell.cell_type.encode() + b"\0" + cell.source.encode() + b"\0")
    return digest.hexdigest()


def refresh(path: Path) -> None:
    """Run ``path`` top to bottom (full horizons) and save it with its outputs."""
    from apprentice.systems.atomic_file import write_atomically

    notebook = nbformat.read(path, as_version=4)
    NotebookClient(notebook, timeout=1800, kernel_name="python3",
                   resources={"metadata": {"path": str(HERE)}}).execute()
    notebook.metadata.setdefault("apprentice", {})["source_sha256"] = source_hash(notebook)
    write_atomically(path, nbformat.writes(notebook))


def main(words: list[str]) -> None:
    for path in sorted(HERE.glob("*.ipynb")):
        if not words or any(word in path.name for word in words):
            print(f"executing {path.name} ...", flush=True)
            refresh(path)


if __name__ == "__main__":
    main(sys.argv[1:])
