"""The notebook freshness check itself (no kernel): a cell whose printed text changed is
found, while what differs between any two runs (addresses, ports, temporary paths, timings)
is not taken for a change. The notebooks themselves run in test_notebooks.py (slow)."""

import importlib.util
from pathlib import Path

import nbformat
from nbformat.v4 import new_code_cell, new_notebook, new_output

FOLDER = Path(__file__).resolve().parents[2] / "notebooks"
_spec = importlib.util.spec_from_file_location("refresh_outputs", FOLDER / "refresh_outputs.py")
refresh_outputs = importlib.util.module_from_spec(_spec)
_spec.loader.exec_module(refresh_outputs)


def _notebook(*printed: str):
    return new_notebook(
        cells=[
            new_code_cell("print(x)", outputs=[new_output("stream", name="stdout", text=text)])
            for text in printed
        ]
    )


def test_a_cell_that_prints_another_list_is_stale():
    committed = _notebook("['symbolic_table', 'teacher', 'learner']\n", "46 states\n")
    executed = _notebook("['symbolic_table', 'learner', 'teacher']\n", "46 states\n")
    assert refresh_outputs.stale_cells(committed, executed, [0, 1]) == [0]


def test_what_differs_between_any_two_runs_is_not_a_change():
    committed = _notebook(
        "Meshcat: http://localhost:7000 <object at 0x7f00aa> in 4.2 s, /tmp/teach-abc1/x.csv\n"
    )
    executed = _notebook(
        "Meshcat: http://localhost:7003 <object at 0x7f11bb> in 13 s, /tmp/teach-zz9/x.csv\n"
    )
    assert refresh_outputs.stale_cells(committed, executed, [0]) == []


def test_displayed_values_count_and_stderr_does_not():
    cell = new_code_cell(
        "x",
        outputs=[
            new_output("stream", name="stderr", text="INFO: a log line\n"),
            new_output("execute_result", data={"text/plain": "42"}, execution_count=1),
        ],
    )
    assert refresh_outputs.text_output(cell) == "42\n"
    figure = new_code_cell(
        "plt.show()",
        outputs=[new_output("display_data", data={"text/plain": "<Figure size 900x600>"})],
    )
    assert refresh_outputs.text_output(figure) == "<Figure size 900x600>\n"


def test_the_committed_notebooks_record_their_horizon_free_cells():
    # Notebook 01's list of the Diagram's systems and its task-model facts do not depend on the
    # horizons: the refresh records them, so the slow test compares them.
    notebook = nbformat.read(FOLDER / "01_task_affordances_rl_vs_irl.ipynb", as_version=4)
    same = notebook.metadata["apprentice"]["same_in_short_run"]
    printed = [refresh_outputs.text_output(notebook.cells[index]) for index in same]
    assert any("symbolic_table" in text for text in printed)
    assert any("46 states" in text for text in printed)


def test_no_notebook_leaves_files_in_the_temporary_folder():
    # A notebook writes into a tempfile.TemporaryDirectory (removed with it), never into a
    # folder of its own making under /tmp that outlives it.
    for path in sorted(FOLDER.glob("*.ipynb")):
        for cell in nbformat.read(path, as_version=4).cells:
            if cell.cell_type == "code":
                for leaving in ("mkdtemp(", "gettempdir()", '"/tmp', "'/tmp"):
                    assert leaving not in cell.source, f"{path.name}: {leaving}"
