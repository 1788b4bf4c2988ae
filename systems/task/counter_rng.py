"""Counter-based random numbers, vectorised over independent runs.

Every random draw of a run is a pure function of (the run's key, the decision index, a stream
id), so a run's numbers do not depend on which other runs share its batch, which worker runs it,
or how many systems draw before it. That is what makes results identical whatever ``--workers``
and whatever the batching, and it lets the learner, the teacher and the hearing systems draw
without sharing a generator. The mixer is SplitMix64's finaliser, applied twice.
"""

from __future__ import annotations

import numpy as np

from apprentice.systems.errors import ParameterError

_GOLDEN = np.uint64(0x9E3779B97F4A7C15)
_M1 = np.uint64(0xBF58476D1CE4E5B9)
_M2 = np.uint64(0x94D049BB133111EB)
_STREAM_BITS = 8
_STREAM_STRIDE = np.uint64(1 << _STREAM_BITS)
_TO_UNIT = 1.0 / float(1 << 53)
_SHIFTS = (30, 27, 31)
"""SplitMix64's finaliser: z ^= z >> 30; z *= M1; z ^= z >> 27; z *= M2; z ^= z >> 31."""
_S30, _S27, _S31 = (np.uint64(shift) for shift in _SHIFTS)


def _mix(z: np.ndarray) -> np.ndarray:
    """SplitMix64's finaliser, elementwise (in place on a fresh array: ``z`` is consumed)."""
    shifted = z >> _S30
    z ^= shifted
    z *= _M1
    z ^= np.right_shift(z, _S27, out=shifted)
    z *= _M2
    z ^= np.right_shift(z, _S31, out=shifted)
    return z


def _mix_int(z: int) -> int:
    """``_mix`` of one 64-bit value in Python integers."""
    s30, s27, s31 = _SHIFTS
    z = ((z ^ (z >> s30)) * _M1_INT) & _MASK
    z = ((z ^ (z >> s27)) * _M2_INT) & _MASK
    return z ^ (z >> s31)


def run_keys(seed: int, label: str, run_indices: np.ndarray | list[int]) -> np.ndarray:
    """One 64-bit key per run, from the experiment seed, a label (e.g. the set-up) and the run.

    Uses numpy's SeedSequence so that nearby seeds and run numbers give unrelated keys.
    """
    label_entropy = [ord(ch) for ch in label]
    keys = [
        np.random.SeedSequence([int(seed), int(run), *label_entropy]).generate_state(1, np.uint64)[
            0
        ]
        for run in run_indices
    ]
    return np.asarray(keys, dtype=np.uint64)


def check_keys(keys, who: str) -> np.ndarray:
    """``keys`` as the uint64 array ``run_keys`` makes, or a ParameterError naming ``who``.

    A key is a 64-bit integer: integer arrays of non-negative values are taken as they are;
    floats (which cannot hold 64 bits), negative numbers, an empty or a nested list are refused.
    """
    array = np.asarray(keys)
    ok = array.ndim == 1 and array.size >= 1 and np.issubdtype(array.dtype, np.integer)
    if ok and not np.issubdtype(array.dtype, np.unsignedinteger):
        ok = bool((array >= 0).all())
    if not ok:
        raise ParameterError(
            f"{who}: keys must be one non-negative 64-bit integer per run, as "
            f"counter_rng.run_keys(seed, label, runs) makes them, not {_describe(array)}"
        )
    return array.astype(np.uint64)


def _describe(array: np.ndarray) -> str:
    return f"an array of dtype {array.dtype} and shape {array.shape}"


def uniform(keys: np.ndarray, counters: np.ndarray, stream: int) -> np.ndarray:
    """Uniform numbers in [0, 1), one per run: ``u[i] = U(keys[i], counters[i], stream)``.

    ``counters`` is each run's decision index; ``stream`` (0..255) separates the draws made at
    the same decision for different purposes. Draws with distinct (counter, stream) pairs are
    independent for practical purposes.
    """
    return uniform_streams(keys, counters, (stream,))[0]


def uniform_streams(keys: np.ndarray, counters: np.ndarray, streams: tuple[int, ...]) -> np.ndarray:
    """``uniform`` for several streams at once: shape (len(streams), runs), in one pass."""
    counters = np.asarray(counters)
    first = counters[0] if counters.size else 0
    # (count_nonzero is a direct C call; ndarray.any() wraps it in Python.)
    if counters.size and not np.count_nonzero(counters != first):
        inner = _lockstep_inner(int(first), tuple(streams))
    else:
        # Unsigned array arithmetic wraps modulo 2**64 silently, which is what the mixer wants.
        counter = (
            counters.astype(np.uint64)[None, :] * _STREAM_STRIDE
            + np.asarray(streams, np.uint64)[:, None]
        )
        inner = _mix(counter * _GOLDEN + _GOLDEN)
    z = _mix(np.asarray(keys, dtype=np.uint64)[None, :] ^ inner)
    z >>= np.uint64(11)
    u = z.astype(np.float64)
    u *= _TO_UNIT
    return u


def _lockstep_inner(counter: int, streams: tuple[int, ...]) -> np.ndarray:
    """The inner mix for runs in lockstep (one counter): (len(streams), 1), in Python integers
    (a handful of streams is cheaper so than through numpy)."""
    first = (counter << _STREAM_BITS) & _MASK
    inner = [
        _mix_int((((first + stream) & _MASK) * _GOLDEN_INT + _GOLDEN_INT) & _MASK)
        for stream in streams
    ]
    return np.array(inner, dtype=np.uint64)[:, None]


_GOLDEN_INT, _M1_INT, _M2_INT = int(_GOLDEN), int(_M1), int(_M2)
_MASK = (1 << 64) - 1


def choose_among(mask: np.ndarray, u: np.ndarray) -> np.ndarray:
    """Per row, the index of a uniformly chosen True entry of ``mask`` (shape (runs, n)).

    ``u`` holds one uniform number per row. Rows with no True entry give -1. The k-th True
    entry of a row is the one at position ``floor(u * count)`` (at most count - 1).
    """
    if mask.shape[1] > 8:
        return _choose_among_wide(mask, u)
    # Up to 8 columns: each row's pattern is one byte, and two tables of the 256 patterns
    # (how many entries are True, where the k-th True entry is) answer with no per-column work.
    pattern = _row_patterns(mask)
    counts = _POPCOUNT[pattern]
    pick = np.minimum((u * counts).astype(np.int64), np.maximum(counts - 1, 0))
    return _NTH_TRUE[pattern, pick]


def _row_patterns(mask: np.ndarray) -> np.ndarray:
    """Each row of a (runs, n <= 8) bool mask as the byte sum(mask[:, i] << i)."""
    if mask.shape[1] != 8 or not np.little_endian:
        return np.packbits(mask, axis=1, bitorder="little")[:, 0]
    # Eight bools are the eight bytes of a uint64 (0 or 1 each); one multiplication gathers
    # bit 0 of every byte into the top byte (no two partial products overlap there).
    rows = np.ascontiguousarray(mask, dtype=bool).view(np.uint64)[:, 0]
    return (rows * _GATHER_BITS) >> np.uint64(56)


_GATHER_BITS = np.uint64(0x0102040810204080)


def _choose_among_wide(mask: np.ndarray, u: np.ndarray) -> np.ndarray:
    counts = mask.sum(axis=1)
    pick = np.minimum((u * counts).astype(np.int64), np.maximum(counts - 1, 0))
    cumulative = np.cumsum(mask, axis=1)
    chosen = np.argmax(cumulative > pick[:, None], axis=1)
    return np.where(counts > 0, chosen, -1)


def _pattern_tables() -> tuple[np.ndarray, np.ndarray]:
    bits = (np.arange(256)[:, None] >> np.arange(8)) & 1
    nth = np.full((256, 8), -1, dtype=np.int64)
    for pattern in range(256):
        columns = np.flatnonzero(bits[pattern])
        nth[pattern, : columns.size] = columns
    return bits.sum(axis=1), nth


_POPCOUNT, _NTH_TRUE = _pattern_tables()
