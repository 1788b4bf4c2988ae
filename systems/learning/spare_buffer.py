"""Copy-on-write without the copy: a state's new array made from the previous version's buffer.

Drake copies abstract state twice per unrestricted update (the context's value into a scratch
state, and the updated scratch back), and ``SarsaState`` makes those copies share its arrays
until one of them writes. The writer, the scratch state, must then own arrays no other state
sees. Copying the Q-table (and the episode records) for that is most of the cost of the
learner's state, although each update writes only one Q-value per run.

A ``SpareBuffer`` keeps the array a state replaced, the version before its writes, together with
those writes. When the state's copy (the next context value's scratch) must own its arrays,
that older buffer is usually observed by nobody any more: the context value that used it has
been replaced. Then it is taken, the recorded writes are replayed on it (one scatter per
write), and it holds the current version with no full copy. Whether nobody observes it is
exact, not assumed: the spare holds the only reference to its buffer (``sys.getrefcount``, so
a view, a user's variable, a snapshot of an older context, anything that still sees it keeps it
from being reused) and a taken spare is emptied, so no two states ever get the same buffer.
Where it cannot be taken, the array is copied as before.
"""

from __future__ import annotations

import sys

import numpy as np

# References to a spare's buffer when only the spare holds it, as ``take`` counts them: the
# spare's attribute, ``take``'s local name and ``getrefcount``'s argument.
_ONLY_THE_SPARE = 3
# A state written this often without being copied (not Drake's one update per copy) gives its
# spare up rather than keep every write.
_MAX_WRITES = 64


class SpareBuffer:
    """The version of an array before a state's writes, and those writes (see the module)."""

    __slots__ = ("_buffer", "_writes")

    def __init__(self, previous: np.ndarray):
        self._buffer = previous
        self._writes: list[tuple[np.ndarray, np.ndarray]] = []

    def record(self, flat_index: np.ndarray, values: np.ndarray) -> None:
        """Note a write ``np.put(array, flat_index, values)`` made to the newer version (neither
        array may be changed afterwards)."""
        if self._buffer is None:
            return
        if len(self._writes) == _MAX_WRITES:
            self._buffer, self._writes = None, []
            return
        self._writes.append((flat_index, values))

    def take(self) -> np.ndarray | None:
        """The previous version's buffer brought up to the newer version, if nothing but this
        spare refers to it; None if something does or it was taken already."""
        buffer = self._buffer
        if buffer is None or sys.getrefcount(buffer) > _ONLY_THE_SPARE:
            return None
        self._buffer = None
        for flat_index, values in self._writes:
            np.put(buffer, flat_index, values)
        self._writes = []
        return buffer


def own_array(current: np.ndarray, spare: SpareBuffer | None) -> tuple[np.ndarray, SpareBuffer]:
    """An array equal to ``current`` that no other state refers to (``spare``'s buffer brought
    up to date, or else a copy), and the spare that will remember ``current`` and the writes
    made to the new array."""
    taken = spare.take() if spare is not None else None
    return (current.copy() if taken is None else taken), SpareBuffer(current)
