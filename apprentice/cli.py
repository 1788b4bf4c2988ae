"""The ``apprentice`` console script: one subcommand per module of ``apprentice.commands``.

Each command module defines ``add_arguments(parser)`` and ``run(args)``, which returns the exit
status; its name and one-line help are written once, in ``COMMAND_MODULES`` below. Commands are
imported only when chosen, so ``--help`` is fast and one command's heavy imports never slow
another.
"""

from __future__ import annotations

import argparse
import importlib
import sys

from apprentice.folder_lock import created_count, forget_unused_folders
from apprentice.interrupts import catching_interrupts, caused_by_interrupt, interrupted
from apprentice.systems.errors import ApprenticeError

COMMAND_MODULES = {
    # name: (module under apprentice.commands, one-line help)
    "reproduce": ("reproduce", "Reproduce the paper's Fig. 11 (RL against IRL) and its table."),
    "sweep": (
        "sweep",
        "Sweep a grid of parameters (L, C, microphone, epsilon...) on the local pool or Ray.",
    ),
    "train-affordances": (
        "train_affordances",
        "Train the affordance networks and save their weights (default: the user cache).",
    ),
    "simulate": (
        "simulate",
        "Run episodes on one robot (the Baxter in Meshcat, or the symbolic table).",
    ),
    "build-speech-cache": (
        "build_speech_cache",
        "Render and decode the speech pools that reproduce and asr-eval replay.",
    ),
    "asr-eval": ("asr_eval", "Reproduce Table II: WER and SER per microphone and placement."),
    "recognize": (
        "recognize",
        "Recognise WAV files, or understand typed texts (--text): one JSON line each.",
    ),
    "teach": (
        "teach",
        "Teach the robot live: click in the teaching page, type, or speak; it learns from you.",
    ),
    "replay": ("replay", "Replay a recorded teaching session in Meshcat (or as one HTML page)."),
}


def _load(module_name: str):
    return importlib.import_module(f"apprentice.commands.{module_name}")


def main(argv: list[str] | None = None) -> int:
    """Parse ``argv`` and run the chosen command; bad input exits with status 2 and one line,
    Ctrl-C at any moment with status 130 and one line (``apprentice.interrupts``)."""
    argv = sys.argv[1:] if argv is None else argv
    name = argv[0] if argv and argv[0] in COMMAND_MODULES else None
    with catching_interrupts():
        made = created_count()
        try:
            parser = build_parser_for(argv)
            args = parser.parse_args(argv)
            if not getattr(args, "_module", None):
                parser.print_help()
                return 2
            return int(_load(args._module).run(args) or 0)
        except ApprenticeError as error:
            forget_unused_folders(made)  # a command refused at its start leaves no new folder
            print(f"apprentice {name}: error: {error}", file=sys.stderr)
            return 2
        except KeyboardInterrupt as interrupt:
            # A command may say what it kept and how to resume, as the interrupt's message.
            return _report_interrupt(name, str(interrupt))
        except Exception as error:
            # Ctrl-C inside an extension's C code can surface as another error; it is still
            # the user's Ctrl-C, not a bug.
            if not (interrupted() or caused_by_interrupt(error)):
                raise
            return _report_interrupt(name, "")


def _report_interrupt(name: str | None, note: str) -> int:
    """The one line of an interrupted command (after a line break that ends a progress bar's
    line on a terminal); status 130, as a shell reports SIGINT."""
    where = f"apprentice {name}" if name else "apprentice"
    start = "\n" if sys.stderr.isatty() else ""
    print(f"{start}{where}: interrupted{': ' + note if note else ''}", file=sys.stderr)
    return 130


def build_parser_for(argv: list[str]) -> argparse.ArgumentParser:
    """The parser with the arguments of the command named in ``argv`` (all of them for help)."""
    parser = argparse.ArgumentParser(
        prog="apprentice",
        description="A robot apprentice learns to clean a table by reinforcement learning, "
        "sped up by a teacher's spoken advice (Cruz et al., IJCNN 2015).",
    )
    subparsers = parser.add_subparsers(dest="command", metavar="COMMAND")
    chosen = argv[0] if argv else None
    for name, (module_name, help_text) in COMMAND_MODULES.items():
        sub = subparsers.add_parser(name, help=help_text, description=help_text)
        sub.set_defaults(_module=module_name)
        if name == chosen:
            _load(module_name).add_arguments(sub)
    return parser


if __name__ == "__main__":
    sys.exit(main())
