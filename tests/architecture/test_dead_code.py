"""No dead code: every function, class and constant a module of the package defines at module
level is read somewhere (in its own module, or imported from it, or reached as an attribute,
by the package, the tests, the benchmarks or the notebooks). Read from the source with ``ast``;
an attribute ``x.NAME`` or ``getattr(x, "NAME")`` anywhere counts as a read of every ``NAME`` (the
module behind ``x`` is not resolved), so the test errs on the side of keeping a name, never of
calling one dead. And every private attribute a module sets on ``self`` is read in it."""

import ast
import json
import re
from pathlib import Path

from package_sources import ROOT, package_modules

READERS = ("tests", "benchmarks")


def defined_names(tree: ast.Module) -> dict[str, int]:
    """Module-level functions, classes and assigned names -> their line (dunders left out)."""
    names = {}
    for node in tree.body:
        if isinstance(node, (ast.FunctionDef, ast.AsyncFunctionDef, ast.ClassDef)):
            names[node.name] = node.lineno
        elif isinstance(node, (ast.Assign, ast.AnnAssign)):
            targets = node.targets if isinstance(node, ast.Assign) else [node.target]
            for target in targets:
                if isinstance(target, ast.Name):
                    names[target.id] = node.lineno
    return {name: line for name, line in names.items() if not name.startswith("__")}


def names_read_locally(tree: ast.Module) -> set[str]:
    """Names a module reads itself."""
    read = set()
    for node in ast.walk(tree):
        if isinstance(node, ast.Name) and isinstance(node.ctx, ast.Load):
            read.add(node.id)
    return read


def names_read_anywhere(trees: list[ast.Module]) -> tuple[set[str], dict[str, set[str]]]:
    """(every attribute name in ``trees``, read as ``x.NAME`` (``x`` not ``self`` or ``cls``, whose
    attributes are no module's) or ``getattr(x, "NAME")``, and each
    module -> the names taken from it with ``from module import X``)."""
    anywhere, imported = set(), {}
    for tree in trees:
        for node in ast.walk(tree):
            if isinstance(node, ast.ImportFrom) and node.module:
                imported.setdefault(node.module, set()).update(a.name for a in node.names)
            elif isinstance(node, ast.Attribute) and getattr(node.value, "id", "") not in (
                "self",
                "cls",
            ):
                anywhere.add(node.attr)
            elif (
                isinstance(node, ast.Call)
                and getattr(node.func, "id", None) in ("getattr", "hasattr")
                and len(node.args) > 1
                and isinstance(node.args[1], ast.Constant)
            ):
                anywhere.add(node.args[1].value)
    return anywhere, imported


def notebook_words() -> set[str]:
    """Every identifier-like word in the notebooks' code cells."""
    words = set()
    for path in (ROOT / "notebooks").glob("*.ipynb"):
        for cell in json.loads(path.read_text())["cells"]:
            if cell["cell_type"] == "code":
                words.update(re.findall(r"[A-Za-z_]\w*", "".join(cell["source"])))
    return words


def dead_names(modules: dict[str, Path], readers: list[Path]) -> list[str]:
    """``module.NAME`` for every module-level name nothing reads."""
    trees = {path: ast.parse(path.read_text()) for path in {*modules.values(), *readers}}
    anywhere, imported = names_read_anywhere(list(trees.values()))
    anywhere |= notebook_words()
    dead = []
    for module, path in sorted(modules.items()):
        read = anywhere | imported.get(module, set()) | names_read_locally(trees[path])
        dead += [f"{module}.{name}" for name in defined_names(trees[path]) if name not in read]
    return dead


def unread_private_attributes(path: Path) -> list[str]:
    """``self._x`` attributes a module sets and never reads (a private attribute is read only
    by its own module)."""
    stored, loaded = {}, set()
    for node in ast.walk(ast.parse(path.read_text())):
        if isinstance(node, ast.Attribute) and node.attr.startswith("_"):
            if isinstance(node.ctx, ast.Store) and getattr(node.value, "id", "") == "self":
                stored.setdefault(node.attr, node.lineno)
            elif isinstance(node.ctx, ast.Load):
                loaded.add(node.attr)
        elif isinstance(node, ast.Call) and getattr(node.func, "id", None) == "getattr":
            if len(node.args) > 1 and isinstance(node.args[1], ast.Constant):
                loaded.add(node.args[1].value)
    return [
        f"{path.name}:{line} self.{name}" for name, line in stored.items() if name not in loaded
    ]


MODULES = package_modules()
READER_FILES = [path for folder in READERS for path in (ROOT / folder).rglob("*.py")]


def test_every_module_level_name_is_read_somewhere():
    assert dead_names(MODULES, READER_FILES) == []


def test_every_private_attribute_set_is_read():
    unread = [found for path in MODULES.values() for found in unread_private_attributes(path)]
    assert unread == []


def test_a_planted_unread_attribute_is_found(tmp_path):
    planted = tmp_path / "planted.py"
    planted.write_text(
        "class T:\n    def __init__(self, runs):\n        self._runs = runs\n"
        "        self._kept = runs\n\n    def kept(self):\n        return self._kept\n"
    )
    assert unread_private_attributes(planted) == ["planted.py:3 self._runs"]


def test_a_planted_unread_name_is_found(tmp_path):
    planted = tmp_path / "planted.py"
    planted.write_text(
        'NAME = "planted"\nHELP = "never read"\n\n\ndef run():\n    return NAME\n\n\n'
        "def copy_state(x):\n    return x\n"
    )
    modules = {"apprentice.commands.planted": planted}
    assert dead_names(modules, []) == [
        "apprentice.commands.planted.HELP",
        "apprentice.commands.planted.copy_state",
    ]
