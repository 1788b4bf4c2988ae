"""Sweep tasks on Ray: an existing cluster (``--address``) or a local Ray started for the run.

Each task is one Ray task running ``worker.simulate_task_from_text`` (the function the local
pool runs) on a worker that builds its own Diagram from the config text; nothing but the
config text, the task and the result arrays crosses the wire. Ray's own retries are switched
off (``max_retries=0``) so that the sweep's driver retries, reports and counts failures the
same way on every backend. Ray is an optional dependency: ``pip install -e ".[ray]"``.
"""

from __future__ import annotations

import logging
import socket

from apprentice import worker
from apprentice.backends import Arrays, Job, Outcome, error_line
from apprentice.results import Task
from apprentice.systems.errors import UsageError

INSTALL_HINT = (
    "Ray is not installed here; install the optional extra with "
    'pip install -e ".[ray]" (or pip install "ray[default]"), or use --backend local'
)

IN_FLIGHT_PER_CPU = 2
"""Jobs kept submitted per cluster CPU, so a worker never idles while the driver submits."""

CONNECT_TIMEOUT_S = 10.0
"""How long ``check_address`` waits for a cluster's port to answer (ray.init itself retries
for minutes against a port where nothing listens)."""

LOCAL_OBJECT_STORE_BYTES = 256 * 1024**2
"""Object store of a local Ray: results are a few kilobytes a task, so keep shared memory
small on a machine others use."""


def import_ray():
    """The ``ray`` module, or a UsageError saying how to install it."""
    try:
        import ray
    except ImportError:
        raise UsageError(INSTALL_HINT) from None
    return ray


def check_address(address: str, timeout: float = CONNECT_TIMEOUT_S) -> None:
    """A UsageError, within ``timeout`` seconds, when nothing answers at a ``HOST:PORT`` or
    ``ray://HOST:PORT`` address (other forms, such as ``auto``, are left to Ray)."""
    host, _, port = address.removeprefix("ray://").rpartition(":")
    if not host or not port.isdigit():
        return
    try:
        socket.create_connection((host.strip("[]"), int(port)), timeout=timeout).close()
    except OSError as error:
        why = (
            f"no answer within {timeout:g} s"
            if isinstance(error, TimeoutError)
            else error.strerror or str(error)
        )
        raise UsageError(
            f"--address {address}: no Ray cluster answers there ({why}); start "
            f"one with `ray start --head`, or leave --address out for a local "
            f"Ray"
        ) from None


def _run_on_worker(config_text: str, task: Task) -> Arrays:
    """The Ray task: one task of the sweep, computed exactly as on the local pool."""
    worker.initialise_worker()
    return worker.simulate_task_from_text(config_text, task)[1]


class RayBackend:
    """Jobs as Ray tasks, one CPU each.

    With ``address`` (``auto``, ``HOST:PORT`` or ``ray://HOST:PORT``) it joins that cluster,
    whose nodes must have this package installed at the same version; without, it starts a
    local Ray with ``num_cpus`` CPUs and stops it at the end. A Ray already initialised in this
    process is used as it is and left running.
    """

    def __init__(self, address: str | None = None, num_cpus: int | None = None):
        self._ray = ray = import_ray()
        self._owns_ray = not ray.is_initialized()
        if self._owns_ray:
            options = dict(log_to_driver=False, logging_level=logging.WARNING)
            if address:
                try:
                    ray.init(address=address, **options)
                except (ConnectionError, ValueError, RuntimeError) as error:
                    raise UsageError(
                        f"--address {address}: cannot join a Ray cluster there "
                        f"({error_line(error)}); start one with `ray start --head`, or leave "
                        f"--address out for a local Ray"
                    ) from None
            else:
                ray.init(
                    num_cpus=num_cpus or worker.default_workers(),
                    include_dashboard=False,
                    object_store_memory=LOCAL_OBJECT_STORE_BYTES,
                    **options,
                )
        cpus = int(ray.cluster_resources().get("CPU", 1))
        self.cpus = max(1, cpus)
        self.capacity = IN_FLIGHT_PER_CPU * self.cpus
        self._remote = ray.remote(num_cpus=1, max_retries=0)(_run_on_worker)
        self._pending: dict = {}

    def __enter__(self) -> RayBackend:
        return self

    def __exit__(self, *exc) -> None:
        """Cancel what is still running, and stop the local Ray if this backend started it."""
        for ref in self._pending:
            self._ray.cancel(ref, force=True)
        self._pending.clear()
        if self._owns_ray:
            self._ray.shutdown()

    def submit(self, job: Job) -> None:
        self._pending[self._remote.remote(job.config_text, job.task)] = job

    def wait(self) -> list[Outcome]:
        ray = self._ray
        ready, _ = ray.wait(list(self._pending), num_returns=1)
        outcomes = []
        for ref in ready:
            job = self._pending.pop(ref)
            try:
                outcomes.append(Outcome(job, ray.get(ref)))
            except ray.exceptions.RayTaskError as error:
                cause = error.cause if error.cause is not None else error
                outcomes.append(Outcome(job, None, error_line(cause), str(error)))
            except ray.exceptions.WorkerCrashedError as error:
                outcomes.append(Outcome(job, None, "the Ray worker process died", str(error)))
            except ray.exceptions.RayError as error:
                outcomes.append(Outcome(job, None, error_line(error), str(error)))
        return outcomes
