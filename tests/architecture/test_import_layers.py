"""Imports run one way: base -> task -> the domains -> diagrams -> the application, and never in
a circle. Read from the source with ``ast`` (every import, at module level or inside a
function), so a lazy import cannot hide an upward dependency."""

import ast
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]
PACKAGE_DIRS = {
    "apprentice": ROOT / "apprentice",
    "apprentice.systems": ROOT / "systems",
    "apprentice.diagrams": ROOT / "diagrams",
    "apprentice.models": ROOT / "models",
}
DOMAINS = ("learning", "affordance", "speech", "baxter")


def module_files() -> dict[str, Path]:
    """Every module of the package by its dotted name."""
    modules = {}
    for package, folder in PACKAGE_DIRS.items():
        for path in folder.rglob("*.py"):
            parts = path.relative_to(folder).with_suffix("").parts
            if parts[-1] == "__init__":
                parts = parts[:-1]
            name = ".".join((package, *parts))
            if package == "apprentice" and parts and parts[0] in ("systems", "diagrams", "models"):
                continue
            modules[name] = path
    return modules


def imports_of(path: Path, known: set[str]) -> set[str]:
    """The project modules ``path`` imports (``from a import b`` counts ``a.b`` when a module)."""
    found = set()
    for node in ast.walk(ast.parse(path.read_text())):
        if isinstance(node, ast.Import):
            names = [alias.name for alias in node.names]
        elif isinstance(node, ast.ImportFrom) and node.module and node.level == 0:
            names = [node.module] + [f"{node.module}.{alias.name}" for alias in node.names]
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


MODULES = module_files()
GRAPH = {name: imports_of(path, set(MODULES)) - {name} for name, path in MODULES.items()}


def test_the_package_has_the_layout_of_fig_1():
    for domain in ("task", *DOMAINS):
        assert f"apprentice.systems.{domain}" in MODULES


@pytest.mark.parametrize("module", sorted(MODULES))
def test_no_module_imports_upward_or_across_domains(module):
    rank, domain = layer(module)
    for target in GRAPH[module]:
        target_rank, target_domain = layer(target)
        assert target_rank < rank or (target_rank == rank and target_domain == domain), (
            f"{module} ({domain}) imports {target} ({target_domain})"
        )


def test_no_import_cycle():
    # Tarjan-free check: depth-first search for a back edge.
    state: dict[str, int] = {}
    path: list[str] = []

    def visit(module):
        state[module] = 1
        path.append(module)
        for target in sorted(GRAPH[module]):
            if state.get(target) == 1:
                cycle = path[path.index(target) :] + [target]
                pytest.fail("import cycle: " + " -> ".join(cycle))
            if target not in state:
                visit(target)
        path.pop()
        state[module] = 2

    for module in sorted(GRAPH):
        if module not in state:
            visit(module)
