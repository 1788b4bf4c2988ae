"""Every tutorial notebook runs top to bottom (short horizons under APPRENTICE_TEST=1), and the
committed copy carries fresh outputs (refreshed by ``notebooks/refresh_outputs.py``)."""

import importlib.util
from pathlib import Path

import nbformat
import pytest
from nbclient import NotebookClient

FOLDER = Path(__file__).resolve().parents[2] / "notebooks"
NOTEBOOKS = sorted(FOLDER.glob("*.ipynb"))
_spec = importlib.util.spec_from_file_location("refresh_outputs", FOLDER / "refresh_outputs.py")
refresh_outputs = importlib.util.module_from_spec(_spec)
_spec.loader.exec_module(refresh_outputs)


@pytest.mark.parametrize("path", NOTEBOOKS, ids=[path.name for path in NOTEBOOKS])
def test_notebook_runs(path, monkeypatch, tmp_path):
    monkeypatch.setenv("APPRENTICE_TEST", "1")
    monkeypatch.setenv("MPLBACKEND", "Agg")
    notebook = nbformat.read(path, as_version=4)
    NotebookClient(
        notebook,
        timeout=600,
        kernel_name="python3",
        resources={"metadata": {"path": str(tmp_path)}},
    ).execute()


@pytest.mark.parametrize("path", NOTEBOOKS, ids=[path.name for path in NOTEBOOKS])
def test_committed_notebook_has_fresh_outputs(path):
    notebook = nbformat.read(path, as_version=4)
    recorded = notebook.metadata.get("apprentice", {}).get("source_sha256")
    assert recorded == refresh_outputs.source_hash(notebook), (
        f"{path.name}: cells changed since its outputs were saved; run "
        f"`python notebooks/refresh_outputs.py {path.stem}` and commit the notebook"
    )
    for cell in notebook.cells:
        if cell.cell_type == "code":
            assert cell.execution_count is not None, f"{path.name}: a cell was never run"
            assert not any(output.get("output_type") == "error" for output in cell.outputs)
