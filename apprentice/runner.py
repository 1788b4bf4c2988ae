"""Run experiments: split set-ups x runs into tasks, run them on a local process pool, keep
every finished task on disk, and assemble the results.

A task steps ``runs_per_task`` runs of one set-up in one Diagram. Workers receive the config as
YAML text plus the task and build their own Diagram; every random number of a run is keyed by
(seed, set-up, run index), so results are identical whatever the number of workers or the
batching. ``run_tasks_locally`` is the local pool of ``reproduce``; it runs on the same local
backend as the sweeps.
"""

from __future__ import annotations

import typing

import numpy as np

from apprentice import worker
from apprentice.backends import Job, LocalBackend, run_jobs
from apprentice.diagrams.config import ExperimentConfig, dump_config
from apprentice.results import Task
from apprentice.systems.errors import ApprenticeError


def plan_tasks(config: ExperimentConfig, setup_names: typing.Sequence[str]) -> list[Task]:
    """All tasks of an experiment: each set-up's runs in chunks of ``runs_per_task``."""
    tasks = []
    for name in setup_names:
        config.setup(name)
        for first in range(0, config.runs, config.runs_per_task):
            last = min(first + config.runs_per_task, config.runs)
            tasks.append(Task(setup=name, runs=tuple(range(first, last))))
    return tasks


class TasksFailed(ApprenticeError, RuntimeError):
    """Some tasks failed twice (the first failure of a task is retried once); the finished
    ones are kept, and a rerun with the same run folder tries the failed ones again."""

    def __init__(self, failures):
        self.failures = list(failures)
        lines = [f"  {failure.job.description}: {failure.error}" for failure in self.failures]
        super().__init__(f"{len(self.failures)} task(s) failed twice:\n" + "\n".join(lines))


def run_tasks_locally(
    config: ExperimentConfig,
    tasks: typing.Sequence[Task],
    workers: int,
    on_done: typing.Callable[[Task, dict[str, np.ndarray]], None],
    on_retry: typing.Callable[[str], None] = lambda line: None,
) -> None:
    """Run ``tasks`` on ``workers`` processes (in this process when 1), calling ``on_done``
    in this process as each task finishes, in completion order.

    With several workers this is the local backend of the sweeps (``apprentice.backends``:
    one forked process per task, so a worker that dies fails only its own task): a failed task
    is reported through ``on_retry`` and run once more; tasks that fail twice raise
    ``TasksFailed`` after every other task has finished.
    """
    if not tasks:
        return
    if workers <= 1 or len(tasks) == 1:
        for task in tasks:
            on_done(task, worker.simulate_task(config, task))
        return

    config_text = dump_config(config)
    jobs = [
        Job(
            key=index,
            config_text=config_text,
            task=task,
            description=f"set-up {task.setup}, runs {task.runs[0]}-{task.runs[-1]}, "
            f"seed {config.seed}",
        )
        for index, task in enumerate(tasks)
    ]

    def on_failure(failure) -> None:
        if failure.will_retry:
            on_retry(f"task failed: {failure.job.description}: {failure.error}; retrying once")

    with LocalBackend(min(workers, len(tasks))) as backend:
        failures = run_jobs(
            backend, jobs, lambda job, arrays: on_done(job.task, arrays), on_failure
        )
    if failures:
        raise TasksFailed(failures)
