"""Every tutorial notebook runs top to bottom (short horizons under APPRENTICE_TEST=1, in a
temporary folder that is also its TMPDIR), and the committed copy carries fresh outputs
(refreshed by ``notebooks/refresh_outputs.py``): its cells' sources are the ones it was run
with, and every cell whose text output does not depend on the horizons (recorded by the
refresh) prints today what the committed copy shows."""

import importlib.util
from pathlib import Path

import nbformat
import pytest

FOLDER = Path(__file__).resolve().parents[2] / "notebooks"
NOTEBOOKS = sorted(FOLDER.glob("*.ipynb"))
_spec = importlib.util.spec_from_file_location("refresh_outputs", FOLDER / "refresh_outputs.py")
refresh_outputs = importlib.util.module_from_spec(_spec)
_spec.loader.exec_module(refresh_outputs)


def _refresh_hint(path: Path) -> str:
    return f"run `python notebooks/refresh_outputs.py {path.stem}` and commit the notebook"


@pytest.mark.parametrize("path", NOTEBOOKS, ids=[path.name for path in NOTEBOOKS])
def test_notebook_runs_and_prints_what_it_shows(path):
    committed = nbformat.read(path, as_version=4)
    executed = nbformat.read(path, as_version=4)
    refresh_outputs.execute(executed, short=True, timeout=600)
    same = committed.metadata.get("apprentice", {}).get("same_in_short_run", [])
    stale = refresh_outputs.stale_cells(committed, executed, same)
    assert not stale, (
        f"{path.name}: cell(s) {stale} print something else than the committed outputs "
        f"(first: {refresh_outputs.text_output(executed.cells[stale[0]])!r}); "
        + _refresh_hint(path)
    )


@pytest.mark.parametrize("path", NOTEBOOKS, ids=[path.name for path in NOTEBOOKS])
def test_committed_notebook_has_fresh_outputs(path):
    notebook = nbformat.read(path, as_version=4)
    record = notebook.metadata.get("apprentice", {})
    assert record.get("source_sha256") == refresh_outputs.source_hash(notebook), (
        f"{path.name}: cells changed since its outputs were saved; " + _refresh_hint(path)
    )
    assert "same_in_short_run" in record, (
        f"{path.name}: saved without the record of its horizon-free cells; " + _refresh_hint(path)
    )
    for cell in notebook.cells:
        if cell.cell_type == "code":
            assert cell.execution_count is not None, f"{path.name}: a cell was never run"
            assert not any(output.get("output_type") == "error" for output in cell.outputs)
