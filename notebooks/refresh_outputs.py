"""Execute the tutorial notebooks in full and save them with their outputs.

    python notebooks/refresh_outputs.py            # every notebook
    python notebooks/refresh_outputs.py 02_speech  # the ones whose names contain a word

Committed notebooks carry their outputs, so the figures show on a code host. Each saved notebook
records a hash of its cells' sources (``metadata.apprentice.source_sha256``), and which code
cells print the same text in the short run the tests make (``APPRENTICE_TEST=1``) as in the full
run (``metadata.apprentice.same_in_short_run``, cell indices): their output depends on the code,
not on the horizons. ``tests/app/test_notebooks.py`` fails when a cell was edited and the outputs
not refreshed, and when one of those cells prints something else than its committed output (the
code changed under the notebook).

Every run (the full one, the short one, the tests') has its working directory and its ``TMPDIR``
in a temporary folder that is removed afterwards, so a notebook that writes files leaves none.
"""

from __future__ import annotations

import contextlib
import hashlib
import os
import re
import sys
import tempfile
from pathlib import Path

import nbformat
from nbclient import NotebookClient

HERE = Path(__file__).resolve().parent

# Text that differs from run to run whatever the code: memory addresses, served ports,
# temporary paths, timings.
_VOLATILE = [
    (re.compile(r"\b0x[0-9a-fA-F]{4,}"), "0x…"),
    (re.compile(r"localhost:\d+"), "localhost:…"),
    (re.compile(r"(/tmp|/var/folders)/\S*"), "TMP"),
    (re.compile(r"\d+(\.\d+)? ?(s|ms|seconds)\b"), "… s"),
]


def source_hash(notebook) -> str:
    """The hash of every cell's type and source, in order."""
    digest = hashlib.sha256()
    for cell in notebook.cells:
        digest.update(cell.cell_type.encode() + b"\0" + cell.source.encode() + b"\0")
    return digest.hexdigest()


def text_output(cell) -> str:
    """What a code cell printed (stdout) and the plain-text form of what it displayed, with
    the volatile parts (``_VOLATILE``) replaced by placeholders."""
    parts = []
    for output in cell.get("outputs", []):
        if output.get("output_type") == "stream" and output.get("name") == "stdout":
            parts.append(output.get("text", ""))
        elif "data" in output:
            parts.append(output["data"].get("text/plain", "") + "\n")
    text = "".join(parts)
    for pattern, placeholder in _VOLATILE:
        text = pattern.sub(placeholder, text)
    return text


def stale_cells(committed, executed, indices) -> list[int]:
    """The cells among ``indices`` whose text output in ``executed`` is not ``committed``'s."""
    return [
        index
        for index in indices
        if text_output(executed.cells[index]) != text_output(committed.cells[index])
    ]


@contextlib.contextmanager
def _environment(**variables: str):
    saved = {name: os.environ.get(name) for name in variables}
    os.environ.update(variables)
    try:
        yield
    finally:
        for name, value in saved.items():
            if value is None:
                os.environ.pop(name, None)
            else:
                os.environ[name] = value


def execute(notebook, short: bool, timeout: int = 1800) -> None:
    """Run ``notebook`` in place (``short``: with ``APPRENTICE_TEST=1``), in a temporary
    working directory that is also its ``TMPDIR``, removed afterwards."""
    with tempfile.TemporaryDirectory(prefix="apprentice-notebook-") as folder:
        variables = {"TMPDIR": folder}
        if short:
            variables["APPRENTICE_TEST"] = "1"
        with _environment(**variables):
            NotebookClient(
                notebook,
                timeout=timeout,
                kernel_name="python3",
                resources={"metadata": {"path": folder}},
            ).execute()


def refresh(path: Path) -> None:
    """Run ``path`` top to bottom (full horizons) and save it with its outputs, recording the
    cells whose text output the short run repeats."""
    from apprentice.systems.atomic_file import write_atomically

    notebook = nbformat.read(path, as_version=4)
    short = nbformat.read(path, as_version=4)
    execute(notebook, short=False)
    execute(short, short=True)
    code = [index for index, cell in enumerate(notebook.cells) if cell.cell_type == "code"]
    same = [index for index in code if not stale_cells(notebook, short, [index])]
    record = notebook.metadata.setdefault("apprentice", {})
    record["source_sha256"] = source_hash(notebook)
    record["same_in_short_run"] = same
    write_atomically(path, nbformat.writes(notebook))


def main(words: list[str]) -> None:
    for path in sorted(HERE.glob("*.ipynb")):
        if not words or any(word in path.name for word in words):
            print(f"executing {path.name} ...", flush=True)
            refresh(path)


if __name__ == "__main__":
    main(sys.argv[1:])
