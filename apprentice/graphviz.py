"""``--graphviz FILE``: a Diagram written as Drake draws it (Graphviz DOT text).

Render it with Graphviz, e.g. ``dot -Tsvg diagram.dot -o diagram.svg``. Written through the
project's one atomic writer, so a killed command never leaves half a file.
"""

from __future__ import annotations

import argparse
import typing
from pathlib import Path

from apprentice.systems.atomic_file import write_atomically
from apprentice.systems.errors import UsageError

if typing.TYPE_CHECKING:  # pydrake is imported only by the commands that build a Diagram
    from pydrake.systems.framework import Diagram


def add_graphviz_argument(parser: argparse.ArgumentParser) -> None:
    """The ``--graphviz FILE`` option of the commands that build a Diagram."""
    parser.add_argument(
        "--graphviz",
        metavar="FILE",
        help="also write the Diagram as Graphviz DOT text (render it with "
        "`dot -Tsvg FILE -o diagram.svg`)",
    )


def check_graphviz_target(path: str | Path, out: str | Path | None = None) -> Path:
    """Refuse, before any work, a ``--graphviz`` file that would overwrite what is not a
    drawing: anything but a regular file holding DOT text (a CSV, a folder, a FIFO), or a file
    in a results folder (one holding a ``command.txt``) other than this command's ``--out``."""
    path = Path(path)
    if path.is_symlink() or (path.exists() and not path.is_file()):
        raise UsageError(f"--graphviz {path} is not a regular file; give a new .dot file")
    if path.is_file() and not _holds_dot_text(path):
        raise UsageError(
            f"--graphviz {path} exists and is not Graphviz DOT text; it would be overwritten: "
            f"give a new .dot file"
        )
    folder = path.absolute().parent
    ours = out is not None and folder == Path(out).absolute()
    if (folder / "command.txt").exists() and not ours:
        raise UsageError(
            f"--graphviz {path} is inside the results folder {folder} of another command; "
            f"give a file elsewhere"
        )
    return path


def _holds_dot_text(path: Path) -> bool:
    try:
        with path.open("rb") as handle:
            head = handle.read(64).lstrip()
    except OSError:
        return False
    return head.startswith((b"digraph", b"graph", b"strict", b"//", b"/*")) or head == b""


def graphviz_of(diagrams: dict[str, Diagram]) -> str:
    """DOT text of one or more Diagrams: one Diagram as Drake draws it, several as one graph
    with each Drake drawing a labelled cluster (``dot -Tsvg`` renders them side by side)."""
    if len(diagrams) == 1:
        return next(iter(diagrams.values())).GetGraphvizString()
    bodies = []
    for name, diagram in diagrams.items():
        text = diagram.GetGraphvizString()
        body = text[text.index("{") + 1 : text.rindex("}")]
        bodies.append(f'subgraph "cluster_{name}" {{\nlabel="{name}"\n{body}}}\n')
    return "digraph diagrams {\nrankdir=LR\n" + "".join(bodies) + "}\n"


def write_graphviz(diagrams: Diagram | dict[str, Diagram], path: str | Path) -> Path:
    """Write ``diagrams`` (one Diagram, or several by name) as DOT text to ``path``; a folder
    that cannot be written is a UsageError naming it."""
    path = Path(path)
    if not isinstance(diagrams, dict):
        diagrams = {"diagram": diagrams}
    try:
        write_atomically(path, graphviz_of(diagrams))
    except OSError as error:
        raise UsageError(
            f"--graphviz {path}: cannot write there ({error.strerror}); "
            f"give a file in a writable folder"
        ) from None
    return path
