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


def write_graphviz(diagram: Diagram, path: str | Path) -> Path:
    """Write ``diagram`` as DOT text to ``path``; a folder that cannot be written is a
    UsageError naming it."""
    path = Path(path)
    try:
        write_atomically(path, diagram.GetGraphvizString())
    except OSError as error:
        raise UsageError(
            f"--graphviz {path}: cannot write there ({error.strerror}); "
            f"give a file in a writable folder"
        ) from None
    return path


def setup_graph_path(path: str | Path, setup: str, setups: int) -> Path:
    """Where one set-up's Diagram goes: ``path`` itself for one set-up, else
    ``<stem>.<setup><suffix>`` beside it."""
    path = Path(path)
    if setups == 1:
        return path
    return path.with_name(f"{path.stem}.{setup}{path.suffix or '.dot'}")
