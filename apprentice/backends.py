"""Where sweep tasks run, behind one small interface, and the driver that keeps a backend busy,
retries a failed task once and reports every failure. ``LocalBackend`` is also the pool of
``reproduce`` (``runner.run_tasks_locally``), so both commands run tasks locally one way.

A backend takes ``Job``s (a task plus its config as YAML text: workers build their own Diagram
from it) and hands back ``Outcome``s as tasks finish. Two exist: ``LocalBackend`` here, one
forked process per task on this machine, and ``apprentice.ray_backend.RayBackend``. Both run
``worker.simulate_task_from_text``, so a task's numbers do not depend on where it ran.

``LocalBackend`` gives each task a process of its own rather than a shared
``ProcessPoolExecutor``: when a worker dies (killed, out of memory, a crash in native code) the
executor breaks for every pending task and cannot say which task killed it, while a process per
task fails exactly that task and nothing else. A process per task costs about 35 ms here
(fork and config parsing, measured with a no-op task); a sweep task is a second or more.
"""

from __future__ import annotations

import collections
import ctypes
import dataclasses
import multiprocessing
import multiprocessing.connection
import os
import signal
import traceback
import typing

import numpy as np

from apprentice import worker
from apprentice.results import Task

Arrays = dict[str, np.ndarray]


@dataclasses.dataclass(frozen=True)
class Job:
    """One task for a backend: the caller's ``key`` for it, the config as YAML text, the task,
    and how a failure report names it (point, set-up, runs and seed)."""

    key: typing.Hashable
    config_text: str
    task: Task
    description: str


@dataclasses.dataclass(frozen=True)
class Outcome:
    """A finished job: its arrays, or a one-line ``error`` and the full ``details``."""

    job: Job
    arrays: Arrays | None
    error: str = ""
    details: str = ""


@dataclasses.dataclass(frozen=True)
class Failure:
    """A failed attempt of a job, and whether the driver will try it again."""

    job: Job
    attempt: int
    error: str
    details: str
    will_retry: bool


class Backend(typing.Protocol):
    """What the driver needs of a backend (also a context manager that stops its workers)."""

    capacity: int
    """How many jobs to keep submitted at once."""

    def submit(self, job: Job) -> None: ...

    def wait(self) -> list[Outcome]:
        """Block until at least one submitted job has finished; return the finished ones."""

    def __enter__(self): ...

    def __exit__(self, *exc) -> None: ...


def run_jobs(
    backend: Backend,
    jobs: typing.Iterable[Job],
    on_done: typing.Callable[[Job, Arrays], None],
    on_failure: typing.Callable[[Failure], None],
    retries: int = 1,
) -> list[Failure]:
    """Run every job on ``backend``, keeping ``backend.capacity`` of them in flight.

    ``on_done`` is called for each finished job, ``on_failure`` for each failed attempt. A job
    that fails is submitted again up to ``retries`` times; the failures of jobs that never
    succeeded are returned (none is dropped silently).
    """
    queue = collections.deque(jobs)
    attempts: collections.Counter = collections.Counter()
    in_flight = 0
    given_up = []
    while queue or in_flight:
        while queue and in_flight < backend.capacity:
            job = queue.popleft()
            attempts[job.key] += 1
            backend.submit(job)
            in_flight += 1
        for outcome in backend.wait():
            in_flight -= 1
            job = outcome.job
            if outcome.arrays is not None:
                on_done(job, outcome.arrays)
                continue
            failure = Failure(
                job=job,
                attempt=attempts[job.key],
                error=outcome.error,
                details=outcome.details,
                will_retry=attempts[job.key] <= retries,
            )
            on_failure(failure)
            if failure.will_retry:
                queue.appendleft(job)
            else:
                given_up.append(failure)
    return given_up


def error_line(error: BaseException) -> str:
    """An exception as one line: its type and the first line of its message."""
    message = str(error).strip().splitlines()
    return f"{type(error).__name__}: {message[0]}" if message else type(error).__name__


class LocalBackend:
    """Tasks on this machine, one forked worker process per task, ``workers`` at a time."""

    def __init__(self, workers: int):
        self.capacity = max(1, workers)
        self._context = multiprocessing.get_context("fork")
        self._running: dict[
            multiprocessing.connection.Connection, tuple[Job, multiprocessing.process.BaseProcess]
        ] = {}

    def __enter__(self) -> LocalBackend:
        return self

    def __exit__(self, *exc) -> None:
        """Stop every worker still running (after an interrupt or an error in the caller)."""
        for receiver, (_, process) in self._running.items():
            process.terminate()
            process.join()
            receiver.close()
        self._running.clear()

    def submit(self, job: Job) -> None:
        receiver, sender = self._context.Pipe(duplex=False)
        process = self._context.Process(
            target=_work_in_child,
            daemon=True,
            args=(sender, job.config_text, job.task, os.getpid()),
        )
        process.start()
        sender.close()
        self._running[receiver] = (job, process)

    def wait(self) -> list[Outcome]:
        outcomes = []
        for receiver in multiprocessing.connection.wait(list(self._running)):
            job, process = self._running.pop(receiver)
            try:
                message = receiver.recv()
            except EOFError:
                message = None
            receiver.close()
            process.join()
            if message is None:
                outcomes.append(Outcome(job, None, _death_line(process.exitcode)))
            elif message[0] == "ok":
                outcomes.append(Outcome(job, message[1]))
            else:
                outcomes.append(Outcome(job, None, message[1], message[2]))
        return outcomes


def _death_line(exitcode: int | None) -> str:
    if exitcode is not None and exitcode < 0:
        return f"the worker process died (signal {signal.Signals(-exitcode).name})"
    return f"the worker process exited (status {exitcode}) without returning a result"


def _work_in_child(sender, config_text: str, task: Task, parent_pid: int) -> None:
    """A worker process: run one task and send back its arrays or the error."""
    signal.signal(signal.SIGINT, signal.SIG_IGN)  # Ctrl-C reaches the sweep, which stops us
    signal.signal(signal.SIGTERM, signal.SIG_DFL)
    _die_with_parent(parent_pid)
    worker.initialise_worker()
    try:
        _, arrays = worker.simulate_task_from_text(config_text, task)
        message = ("ok", arrays)
    except Exception as error:  # noqa: BLE001 - every error is reported to the sweep
        message = ("error", error_line(error), traceback.format_exc())
    sender.send(message)
    sender.close()


_PR_SET_PDEATHSIG = 1


def _die_with_parent(parent_pid: int) -> None:
    """On Linux, have the kernel end this worker when the sweep process dies (even by
    SIGKILL), so a killed sweep leaves no orphan computing for nobody."""
    try:
        ctypes.CDLL(None, use_errno=True).prctl(_PR_SET_PDEATHSIG, signal.SIGTERM)
    except (OSError, AttributeError):
        return
    if os.getppid() != parent_pid:
        os._exit(1)
