"""Imports run one way: base -> task -> the domains -> diagrams -> the application, and never in
a circle. Read from the source with ``ast``: every import statement, at module level or inside a
function, absolute or relative (resolved against the importing module's package), and every
``importlib.import_module`` / ``__import__`` call whose module name is written in the source, so
neither a lazy nor a relative nor a dynamic import can hide an upward dependency. Ruff's TID252
(``pyproject.toml``) bans relative imports outright; this test resolves them anyway, so the
layer check does not depend on the linter having run."""

import ast
import subprocess
import sys
from pathlib import Path

import pytest
from package_sources import ROOT, package_modules

DOMAINS = ("learning", "affordance", "speech", "baxter")
DYNAMIC_IMPORTERS = ("import_module", "__import__")


def package_of(module: str, path: Path) -> str:
    """The package a relative import in ``module`` (read from ``path``) starts from."""
    return module if path.name == "__init__.py" else module.rpartition(".")[0]


def resolve_relative(package: str, level: int, name: str | None) -> str | None:
    """``from <level dots><name> import ...`` in ``package``, as an absolute name (None when
    it climbs above the top package)."""
    parts = package.split(".")
    if level - 1 >= len(parts):
        return None
    base = ".".join(parts[: len(parts) - (level - 1)])
    return f"{base}.{name}" if name else base


def dynamic_import_name(node: ast.Call, package: str) -> str | None:
    """The module named in the source by an ``import_module("...")`` / ``__import__("...")``
    call (an f-string counts by its literal head up to its last dot), else None."""
    function = node.func
    called = function.attr if isinstance(function, ast.Attribute) else getattr(function, "id", "")
    if called not in DYNAMIC_IMPORTERS or not node.args:
        return None
    first = node.args[0]
    if isinstance(first, ast.Constant) and isinstance(first.value, str):
        name = first.value
    elif (
        isinstance(first, ast.JoinedStr)
        and first.values
        and isinstance(first.values[0], ast.Constant)
    ):
        name = first.values[0].value.rpartition(".")[0]
    else:
        return None
    if name.startswith("."):
        level = len(name) - len(name.lstrip("."))
        return resolve_relative(package, level, name.lstrip(".") or None)
    return name or None


def imports_of(module: str, path: Path, known: set[str]) -> set[str]:
    """The project modules ``module`` (read from ``path``) imports (``from a import b`` counts
    ``a.b`` when a module)."""
    package = package_of(module, path)
    found = set()
    for node in ast.walk(ast.parse(path.read_text())):
        if isinstance(node, ast.Import):
            names = [alias.name for alias in node.names]
        elif isinstance(node, ast.ImportFrom):
            source = (
                resolve_relative(package, node.level, node.module) if node.level else node.module
            )
            if source is None:
                continue
            names = [source] + [f"{source}.{alias.name}" for alias in node.names]
        elif isinstance(node, ast.Call):
            names = [dynamic_import_name(node, package)]
        else:
            continue
        found.update(name for name in names if name in known)
    return found


def layer(module: str) -> tuple[int, str]:
    """(rank, domain) of a module: a module may import only lower ranks, or its own rank and
    domain."""
    if module.startswith("apprentice.models") or module in (
        "apprentice.systems",
        "apprentice.systems.errors",
        "apprentice.systems.atomic_file",
        "apprentice.systems.yaml_file",
    ):
        return 0, "base"
    if module.startswith("apprentice.systems.task"):
        return 1, "task"
    for domain in DOMAINS:
        if module.startswith(f"apprentice.systems.{domain}"):
            return 2, domain
    if module.startswith("apprentice.diagrams"):
        return 3, "diagrams"
    return 4, "app"


def import_graph(modules: dict[str, Path]) -> dict[str, set[str]]:
    """Each module -> the project modules it imports."""
    known = set(modules)
    return {name: imports_of(name, path, known) - {name} for name, path in modules.items()}


def layer_violations(module: str, graph: dict[str, set[str]]) -> list[str]:
    """The imports of ``module`` that go upward or across domains, as messages."""
    rank, domain = layer(module)
    found = []
    for target in sorted(graph[module]):
        target_rank, target_domain = layer(target)
        if not (target_rank < rank or (target_rank == rank and target_domain == domain)):
            found.append(f"{module} ({domain}) imports {target} ({target_domain})")
    return found


def find_cycle(graph: dict[str, set[str]]) -> list[str] | None:
    """One import cycle (its modules, the first repeated at the end), or None."""
    state: dict[str, int] = {}
    path: list[str] = []

    def visit(module):
        state[module] = 1
        path.append(module)
        for target in sorted(graph[module]):
            if state.get(target) == 1:
                return path[path.index(target) :] + [target]
            if target not in state:
                cycle = visit(target)
                if cycle:
                    return cycle
        path.pop()
        state[module] = 2
        return None

    for module in sorted(graph):
        if module not in state:
            cycle = visit(module)
            if cycle:
                return cycle
    return None


MODULES = package_modules()
GRAPH = import_graph(MODULES)


def test_the_package_has_the_layout_of_fig_1():
    for domain in ("task", *DOMAINS):
        assert f"apprentice.systems.{domain}" in MODULES


@pytest.mark.parametrize("module", sorted(MODULES))
def test_no_module_imports_upward_or_across_domains(module):
    assert layer_violations(module, GRAPH) == []


def test_no_import_cycle():
    cycle = find_cycle(GRAPH)
    assert cycle is None, "import cycle: " + " -> ".join(cycle)


def _planted(tmp_path, module: str, source: str) -> dict[str, set[str]]:
    """The package's import graph with ``source`` planted as ``module`` (a file in tmp_path)."""
    path = tmp_path / (module.rpartition(".")[2] + ".py")
    path.write_text(source)
    return import_graph({**MODULES, module: path})


def test_a_relative_upward_import_inside_a_function_is_caught(tmp_path):
    module = "apprentice.systems.speech.planted"
    graph = _planted(tmp_path, module, "def later():\n    from ..learning import sarsa\n")
    assert graph[module] == {"apprentice.systems.learning", "apprentice.systems.learning.sarsa"}
    assert layer_violations(module, graph) == [
        f"{module} (speech) imports apprentice.systems.learning (learning)",
        f"{module} (speech) imports apprentice.systems.learning.sarsa (learning)",
    ]


def test_a_literal_import_module_upward_is_caught(tmp_path):
    module = "apprentice.systems.task.planted"
    source = 'import importlib\n\n\ndef later():\n    importlib.import_module("apprentice.cli")\n'
    graph = _planted(tmp_path, module, source)
    assert layer_violations(module, graph) == [f"{module} (task) imports apprentice.cli (app)"]


@pytest.mark.parametrize(
    ("source", "expected"),
    [
        (
            "from . import messages\n",
            {"apprentice.systems.task", "apprentice.systems.task.messages"},
        ),
        ("from .messages import Observation\n", {"apprentice.systems.task.messages"}),
        ("from ... import cli\n", {"apprentice", "apprentice.cli"}),
        ('__import__("apprentice.diagrams.config")\n', {"apprentice.diagrams.config"}),
        ('import_module(".counter_rng", __package__)\n', {"apprentice.systems.task.counter_rng"}),
        ('import_module(f"apprentice.commands.{name}")\n', {"apprentice.commands"}),
    ],
)
def test_relative_and_dynamic_imports_resolve_against_the_module(tmp_path, source, expected):
    module = "apprentice.systems.task.planted"
    assert _planted(tmp_path, module, source)[module] == expected


def test_a_planted_cycle_is_found(tmp_path):
    module = "apprentice.systems.planted"
    graph = _planted(tmp_path, module, "from apprentice.systems import errors\n")
    graph["apprentice.systems.errors"] = graph["apprentice.systems.errors"] | {module}
    assert find_cycle(graph) is not None


def test_ruff_refuses_a_relative_import(tmp_path):
    # The project's lint configuration (pyproject.toml) bans relative imports (TID252).
    pytest.importorskip("ruff")
    planted = tmp_path / "planted.py"
    planted.write_text("def later():\n    from ..learning import sarsa\n\n    return sarsa\n")
    checked = subprocess.run(
        [sys.executable, "-m", "ruff", "check", "--no-cache", "--config", ROOT / "pyproject.toml"]
        + [planted],
        capture_output=True,
        text=True,
    )
    assert checked.returncode == 1 and "TID252" in checked.stdout, checked.stdout + checked.stderr
