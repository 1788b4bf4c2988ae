"""One line saying what this machine is and how fast it is right now, printed at the start of
every benchmark, so that each figure can be read against the machine and the load it was
measured under (a shared 2-core machine runs a benchmark several times slower under load).

    python benchmarks/calibration.py

The line names the CPU model, the cores (all, and those this process may use), the load
average (1, 5, 15 min), and the best of three timings of two fixed kernels: a pure-Python loop
(``PYTHON_LOOP`` additions of squares, the kind of work the Diagram's per-step Python does) and
a numpy sort of ``NUMPY_SORT`` floats (single-threaded, unlike a matrix product whose BLAS
threads would make the figure depend on the thread settings).
"""

from __future__ import annotations

import os
import platform
import time

import numpy as np

PYTHON_LOOP = 2_000_000
NUMPY_SORT = 1_000_000
REPEATS = 3


def cpu_model() -> str:
    """The CPU's model name and clock as Linux reports them (/proc/cpuinfo)."""
    info = {}
    try:
        with open("/proc/cpuinfo") as cpuinfo:
            for line in cpuinfo:
                key, _, value = line.partition(":")
                info.setdefault(key.strip(), " ".join(value.split()))
    except OSError:
        pass
    name = info.get("model name") or platform.processor() or platform.machine() or "unknown CPU"
    mhz = info.get("cpu MHz")
    return f"{name} at {float(mhz) / 1000:.1f} GHz" if mhz else name


def usable_cores() -> int:
    return (
        len(os.sched_getaffinity(0)) if hasattr(os, "sched_getaffinity") else (os.cpu_count() or 1)
    )


def _best_of(kernel) -> float:
    best = float("inf")
    for _ in range(REPEATS):
        started = time.perf_counter()
        kernel()
        best = min(best, time.perf_counter() - started)
    return best


def _python_loop() -> None:
    total = 0
    for i in range(PYTHON_LOOP):
        total += i * i


def python_loop_seconds() -> float:
    return _best_of(_python_loop)


def numpy_sort_seconds() -> float:
    values = np.random.default_rng(0).random(NUMPY_SORT)
    return _best_of(lambda: np.sort(values, kind="quicksort"))


def calibration_line() -> str:
    """The one-line calibration (takes about a second on a 2.0 GHz Xeon core)."""
    load = "/".join(f"{value:.2f}" for value in os.getloadavg())
    return (
        f"calibration: {cpu_model()}, {os.cpu_count()} cores ({usable_cores()} usable), "
        f"load {load}; pure-Python loop of {PYTHON_LOOP:.0e} adds "
        f"{python_loop_seconds():.3f} s, numpy sort of {NUMPY_SORT:.0e} floats "
        f"{numpy_sort_seconds():.3f} s (best of {REPEATS})"
    )


def print_calibration() -> None:
    """Print the calibration line (every benchmark calls this first)."""
    print(calibration_line(), flush=True)


if __name__ == "__main__":
    print_calibration()
