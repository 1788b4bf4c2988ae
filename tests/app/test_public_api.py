"""The public API: ``from apprentice import ...`` gives every name of ``__all__`` (lazily, so
``import apprentice`` stays light), ``py.typed`` ships, and the README's library example (a
Diagram with a teacher of the user's own) runs as written."""

import ast
import importlib
import re
import subprocess
import sys
import tomllib
from pathlib import Path

import numpy as np
import pytest

import apprentice

ROOT = Path(__file__).resolve().parents[2]
README = ROOT / "README.md"


def readme_blocks(heading: str) -> list[str]:
    """The Python blocks of the README section ``heading`` (up to its next heading)."""
    text = README.read_text()
    section = text[text.index(f"\n{heading}\n") + 1 :]
    section = section[: re.search(r"\n##+ ", section[1:]).start() + 1]
    return re.findall(r"```python\n(.*?)```", section, flags=re.S)


@pytest.mark.parametrize("name", apprentice.__all__)
def test_every_public_name_is_its_modules_object(name):
    module = importlib.import_module(apprentice.PUBLIC_NAMES[name])
    assert getattr(apprentice, name) is getattr(module, name)


def test_the_public_names_cover_builders_config_systems_messages_and_the_env():
    expected = {
        "MakeCleaningDiagram",
        "SimulateUntilDone",
        "load_config",
        "ExperimentConfig",
        "Learner",
        "Teacher",
        "SymbolicTable",
        "AffordancePredictor",
        "RecognitionChannel",
        "Observation",
        "Advice",
        "HeardInstruction",
        "ActionCommand",
        "AffordanceMask",
        "LearningRule",
        "CleanTableEnv",
        "FollowAdvice",
        "ApprenticeError",
    }
    assert expected <= set(apprentice.__all__)
    assert set(dir(apprentice)) >= set(apprentice.__all__)
    with pytest.raises(AttributeError, match="no attribute 'MakeDiagram'"):
        apprentice.MakeDiagram  # noqa: B018


def test_the_type_checking_imports_name_exactly_the_public_names():
    tree = ast.parse((ROOT / "apprentice" / "__init__.py").read_text())
    block = next(
        node
        for node in tree.body
        if isinstance(node, ast.If) and "TYPE_CHECKING" in ast.unparse(node.test)
    )
    imported = {
        alias.name: node.module
        for node in block.body
        if isinstance(node, ast.ImportFrom)
        for alias in node.names
    }
    assert imported == apprentice.PUBLIC_NAMES


def test_import_apprentice_loads_neither_pydrake_nor_gymnasium_nor_torch():
    probe = (
        "import sys, apprentice; "
        "print(sorted(m for m in ('pydrake', 'gymnasium', 'torch') if m in sys.modules))"
    )
    done = subprocess.run(
        [sys.executable, "-c", probe], capture_output=True, text=True, check=True, cwd=ROOT
    )
    assert done.stdout.strip() == "[]"


def test_py_typed_ships_as_package_data():
    assert (ROOT / "apprentice" / "py.typed").is_file()
    pyproject = tomllib.loads((ROOT / "pyproject.toml").read_text())
    assert "py.typed" in pyproject["tool"]["setuptools"]["package-data"]["apprentice"]


def test_the_readme_library_example_runs_a_diagram_with_the_users_own_teacher(capsys):
    (block,) = readme_blocks("## Use it as a library")
    namespace: dict = {"__name__": "readme_example"}
    exec(compile(block, str(README), "exec"), namespace)
    learned, runs = namespace["learned"], namespace["runs"]
    assert learned.all_done() and learned.episode_actions.shape == (runs, 10)
    assert (learned.episode_actions >= 13).all() and (learned.episode_rewards == 1).all()
    assert learned.advice_followed.sum() > 0  # the user's teacher was heard and followed
    printed = capsys.readouterr().out
    np.testing.assert_allclose(
        np.array(printed.strip(" []\n").split(), dtype=float),
        learned.episode_actions.mean(axis=0),
    )
