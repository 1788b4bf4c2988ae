"""Ctrl-C at any moment of a command: the CLI's one line and exit status 130, never a traceback.

Python turns SIGINT into ``KeyboardInterrupt`` wherever the program happens to be. Inside an
extension's initialisation that exception is swallowed or rewrapped: a Ctrl-C during pydrake's
import makes it log "Could not initialize pydrake" and raise ``ImportError: initialization
failed``. ``catching_interrupts()`` therefore (1) counts every SIGINT, so the CLI can tell an
error that a Ctrl-C caused from a bug, and (2) holds a SIGINT back while a package of
``DEFERRED_IMPORTS`` is being imported, raising it once that import has finished (pydrake's
takes under a second).
"""

from __future__ import annotations

import contextlib
import importlib.abc
import importlib.machinery
import signal
import sys

DEFERRED_IMPORTS = ("pydrake",)
"""Top-level packages whose import a KeyboardInterrupt would leave half done and noisy."""


class _State:
    interrupts = 0  # SIGINTs received while catching
    deferring = 0  # depth of deferred imports under way
    pending = False  # a SIGINT held back until the import ends


def interrupted() -> bool:
    """Whether a SIGINT arrived since ``catching_interrupts`` began."""
    return _State.interrupts > 0


def _on_interrupt(signum, frame) -> None:
    _State.interrupts += 1
    if _State.deferring:
        _State.pending = True
        return
    raise KeyboardInterrupt


class _DeferringLoader:
    """Runs the wrapped loader's ``exec_module`` with SIGINT held back."""

    def __init__(self, loader):
        self._loader = loader

    def __getattr__(self, name):
        return getattr(self._loader, name)

    def create_module(self, spec):
        return self._loader.create_module(spec)

    def exec_module(self, module) -> None:
        _State.deferring += 1
        try:
            self._loader.exec_module(module)
        finally:
            _State.deferring -= 1
        if _State.pending and not _State.deferring:
            _State.pending = False
            raise KeyboardInterrupt


class _DeferringFinder(importlib.abc.MetaPathFinder):
    def find_spec(self, name, path, target=None):
        if name not in DEFERRED_IMPORTS:
            return None
        spec = importlib.machinery.PathFinder.find_spec(name, path)
        if spec is not None and spec.loader is not None:
            spec.loader = _DeferringLoader(spec.loader)
        return spec


@contextlib.contextmanager
def catching_interrupts():
    """Within the block, count SIGINTs and hold them back during ``DEFERRED_IMPORTS``' import.
    Does nothing where SIGINT is ignored (a background job) or handled by someone else."""
    _State.interrupts, _State.pending = 0, False
    if signal.getsignal(signal.SIGINT) is not signal.default_int_handler:
        yield
        return
    finder = _DeferringFinder()
    sys.meta_path.insert(0, finder)
    previous = signal.signal(signal.SIGINT, _on_interrupt)
    try:
        yield
    finally:
        signal.signal(signal.SIGINT, previous)
        sys.meta_path.remove(finder)


def caused_by_interrupt(error: BaseException) -> bool:
    """Whether ``error`` or an exception it was raised from or during is a KeyboardInterrupt."""
    seen = set()
    current: BaseException | None = error
    while current is not None and id(current) not in seen:
        if isinstance(current, KeyboardInterrupt):
            return True
        seen.add(id(current))
        current = current.__cause__ or current.__context__
    return False
