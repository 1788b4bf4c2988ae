"""What one task computes, wherever it runs: some runs of one set-up, in one Diagram, to the end.

Every backend (the local pool of ``apprentice.backends``, ``apprentice.ray_backend``, and
``reproduce`` in one process) computes a task through ``simulate_task_from_text``, so a task's
numbers do not depend on where it ran.
"""

from __future__ import annotations

import os
import sys

import numpy as np

from apprentice.diagrams.cleaning_diagram import MakeCleaningDiagram, SimulateUntilDone
from apprentice.diagrams.config import ExperimentConfig, load_config_text
from apprentice.results import RESULT_FIELDS, Task
from apprentice.systems.learning.sarsa import SarsaState


def simulate_task(config: ExperimentConfig, task: Task) -> dict[str, np.ndarray]:
    """Build the Diagram for one task, run it to the end, and return its per-run arrays."""
    learner = SimulateUntilDone(MakeCleaningDiagram(config, task.setup, task.runs))
    return task_arrays(task, learner)


def task_arrays(task: Task, learner: SarsaState) -> dict[str, np.ndarray]:
    """The arrays a part file keeps for a finished task."""
    arrays = {name: np.asarray(getattr(learner, name)) for name in RESULT_FIELDS}
    arrays["runs"] = np.asarray(task.runs, dtype=np.int64)
    return arrays


def initialise_worker() -> None:
    """Keep each worker on one thread: the pool, not torch or BLAS, uses the cores. Torch is
    not imported for this (a task needs it only to rebuild a stale affordance answers table,
    and then reads OMP_NUM_THREADS); if it is already loaded, it is told directly."""
    os.environ.setdefault("OMP_NUM_THREADS", "1")
    torch = sys.modules.get("torch")
    if torch is not None:
        torch.set_num_threads(1)


def simulate_task_from_text(config_text: str, task: Task) -> tuple[Task, dict[str, np.ndarray]]:
    """What a worker runs: the config arrives as YAML text, the worker builds its own Diagram.

    Shared by the local pool here and by the sweep backends (``apprentice.backends``,
    ``apprentice.ray_backend``), so every backend computes a task the same way.
    """
    return task, simulate_task(load_config_text(config_text), task)


def default_workers() -> int:
    """All the cores this process may use."""
    return max(
        1,
        len(os.sched_getaffinity(0)) if hasattr(os, "sched_getaffinity") else (os.cpu_count() or 1),
    )
