"""An experiment's memory, estimated from its size before it starts and checked against the
memory this machine has available, so that one that cannot fit is refused in one line before
it claims a folder (instead of a MemoryError after minutes, with the folder already taken).

The estimate is linear in the size. The driver (the process of ``reproduce``, ``sweep`` or
``simulate``) holds every run's results while it gathers the part files and writes
episodes.csv, qtables.npz and summary.json; each worker holds the learner's state of one task
(``runs_per_task`` runs) and the copies Drake makes of it, on top of the process itself. The
per-run and per-run-episode figures are measured by ``benchmarks/result_memory.py`` (rounded
up); the process figure is the peak resident size of a one-task ``reproduce`` (Drake, torch
and the Diagram).
"""

from __future__ import annotations

import dataclasses
import os
import typing

from apprentice.systems.errors import UsageError

DRIVER_BYTES_PER_EPISODE = 60
DRIVER_BYTES_PER_RUN = 18_000
WORKER_BYTES_PER_EPISODE = 50
WORKER_BYTES_PER_RUN = 10_000
PROCESS_BYTES = 450 * 2**20
"""Peak resident size of ``reproduce --runs 2 --episodes 3 --workers 1`` (452 MB)."""
MEMORY_SHARE = 0.8
"""The share of the available memory an experiment may plan to use."""


@dataclasses.dataclass(frozen=True)
class Block:
    """Runs of one set-up (or one sweep point): how many, of how many episodes, how many a task."""

    runs: int
    episodes: int
    runs_per_task: int

    @property
    def tasks(self) -> int:
        return -(-self.runs // self.runs_per_task)

    @property
    def task_bytes(self) -> int:
        runs = min(self.runs, self.runs_per_task)
        return runs * (self.episodes * WORKER_BYTES_PER_EPISODE + WORKER_BYTES_PER_RUN)


@dataclasses.dataclass(frozen=True)
class SizeEstimate:
    """The estimated peak memory of an experiment, in bytes."""

    driver: int
    per_worker: int
    workers: int

    @property
    def total(self) -> int:
        return self.driver + self.workers * self.per_worker


def estimate(blocks: typing.Sequence[Block], workers: int) -> SizeEstimate:
    """The memory of the runs of ``blocks`` on ``workers`` worker processes (1: the tasks run
    in the driver)."""
    driver = PROCESS_BYTES + sum(
        block.runs * (block.episodes * DRIVER_BYTES_PER_EPISODE + DRIVER_BYTES_PER_RUN)
        for block in blocks
    )
    task = max((block.task_bytes for block in blocks), default=0)
    workers = min(workers, sum(block.tasks for block in blocks))
    if workers <= 1:
        return SizeEstimate(driver=driver + task, per_worker=0, workers=0)
    return SizeEstimate(driver=driver, per_worker=PROCESS_BYTES + task, workers=workers)


def available_memory() -> int | None:
    """Bytes of memory available to new work now (Linux's MemAvailable), or None if unknown."""
    try:
        with open("/proc/meminfo") as meminfo:
            for line in meminfo:
                if line.startswith("MemAvailable:"):
                    return int(line.split()[1]) * 1024
    except (OSError, ValueError, IndexError):
        pass
    try:
        return os.sysconf("SC_AVPHYS_PAGES") * os.sysconf("SC_PAGE_SIZE")
    except (ValueError, OSError, AttributeError):
        return None


def gib(size: float) -> str:
    return f"{size / 2**30:.1f} GiB" if size >= 2**29 else f"{size / 2**20:.0f} MiB"


REMEDY = "use fewer --runs or --episodes, or fewer --workers or a smaller runs_per_task"


def check_fits(
    blocks: typing.Sequence[Block],
    workers: int,
    what: str,
    available: int | None = None,
    remedy: str = REMEDY,
) -> SizeEstimate:
    """The estimate, or a UsageError naming it and the limit when it exceeds
    ``MEMORY_SHARE`` of the ``available`` memory (default: what this machine has now).
    ``what`` names the experiment's size in the message, e.g. ``3 set-ups x 100 runs``."""
    size = estimate(blocks, workers)
    available = available_memory() if available is None else available
    if available is None:
        return size
    limit = int(MEMORY_SHARE * available)
    if size.total > limit:
        workers_part = (
            f" + {size.workers} worker(s) x {gib(size.per_worker)}" if size.workers else ""
        )
        raise UsageError(
            f"{what} would need about {gib(size.total)} of memory ({gib(size.driver)} for "
            f"the results{workers_part}); the limit is {gib(limit)} ({MEMORY_SHARE:.0%} of "
            f"the {gib(available)} available now): {remedy}"
        )
    return size
