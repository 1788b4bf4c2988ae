"""The package's modules as the architecture tests read them: each source file by its dotted
name (``apprentice.systems.task.task_model`` for ``systems/task/task_model.py``), following the
package-dir mapping of ``pyproject.toml``."""

from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]
PACKAGE_DIRS = {
    "apprentice": ROOT / "apprentice",
    "apprentice.systems": ROOT / "systems",
    "apprentice.diagrams": ROOT / "diagrams",
    "apprentice.models": ROOT / "models",
}


def package_modules() -> dict[str, Path]:
    """Every module of the package by its dotted name."""
    modules = {}
    for package, folder in PACKAGE_DIRS.items():
        for path in folder.rglob("*.py"):
            parts = path.relative_to(folder).with_suffix("").parts
            if package == "apprentice" and parts[0] in ("systems", "diagrams", "models"):
                continue
            if parts[-1] == "__init__":
                parts = parts[:-1]
            modules[".".join((package, *parts))] = path
    return modules
