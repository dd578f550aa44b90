"""Where lessons run: Ray tasks (the optional extra ``[scale]``), or one after another in-process.

An engine takes jobs (a name, a function of :mod:`shapeshaper.curriculum.task` and its arguments)
and reports each job's result as it ends, in whatever order they end. :class:`RayEngine` runs each
job as one Ray task on a local instance started for the run (``workers`` CPUs) or on an existing
cluster (``address``); a task whose worker dies is retried :data:`TASK_RETRIES` time(s), then
reported as failed. :class:`SequentialEngine` runs them in this process.
"""

from __future__ import annotations

import logging
import os
from collections.abc import Callable, Sequence
from typing import Any

from shapeshaper.errors import UserError

__all__ = ["Job", "SequentialEngine", "RayEngine", "ray_available", "make_engine", "check_reachable",
           "TASK_RETRIES", "INSTALL_HINT"]

TASK_RETRIES = 1
"""Times Ray runs a lesson again after its worker died (killed, out of memory) before it is reported."""
INSTALL_HINT = "pip install shapeshaper[scale]"

Job = tuple[str, Callable[..., Any], tuple]
"""(name, function, arguments) of one task."""
Done = Callable[[str, Any], None]


def check_reachable(address: str, timeout_s: float = 5.0) -> None:
    """Refuse (one line) a ``HOST:PORT`` address nothing answers on, before Ray spends minutes
    retrying it; other forms (``auto``, ``ray://...``) are left to Ray."""
    import socket

    host, sep, port = address.rpartition(":")
    if not sep or not port.isdigit() or "/" in address:
        return
    try:
        socket.create_connection((host or "127.0.0.1", int(port)), timeout=timeout_s).close()
    except OSError as exc:
        raise UserError(f"no Ray cluster answers at {address} ({exc.strerror or exc.__class__.__name__}): start one "
                        "with `ray start --head`, or leave out --address for a local instance") from None


def ray_available() -> bool:
    """Ray can be imported here."""
    try:
        import ray  # noqa: F401
    except ImportError:
        return False
    return True


class SequentialEngine:
    """Jobs one after another in this process (``slots`` = 1)."""

    name = "in-process"
    slots = 1
    threads_per_task = None
    """Threads a lesson's parallel loops may use (None: numba's default, every core)."""

    def run(self, jobs: Sequence[Job], on_done: Done, on_start: Callable[[str], None] | None = None,
            on_tick: Callable[[], None] | None = None) -> None:
        for name, fn, args in jobs:
            if on_start is not None:
                on_start(name)
            on_done(name, fn(*args))

    def put(self, value):
        """A value shared by many jobs (in-process: itself)."""
        return value

    def close(self) -> None:
        pass


class RayEngine:
    """Jobs as Ray tasks: on a local Ray instance of ``workers`` CPUs started for the run, or on the
    cluster at ``address`` (then ``workers`` is ignored and the cluster's CPUs count)."""

    name = "ray"
    threads_per_task = 1
    """Each task asks Ray for one CPU, so its parallel loops (the batched mental simulations) run on
    one thread: lessons, not threads, share the cores."""

    def __init__(self, workers: int | None = None, address: str | None = None):
        import ray

        self._ray = ray
        env = {k: os.environ[k] for k in ("MUJOCO_GL", "PYTHONPATH", "SHAPESHAPER_HOME") if k in os.environ}
        kw: dict[str, Any] = {"include_dashboard": False, "log_to_driver": False, "logging_level": logging.ERROR,
                              "configure_logging": True}
        try:
            if address is not None:
                check_reachable(address)
                ray.init(address=address, runtime_env={"env_vars": env} if env else None, **kw)
            else:
                # "local": a new instance of our own, whatever cluster this machine runs or last ran
                ray.init(address="local", num_cpus=int(workers or os.cpu_count() or 1),
                         runtime_env={"env_vars": env} if env else None, **kw)
        except (ConnectionError, RuntimeError, ValueError) as exc:
            where = f"the Ray cluster at {address}" if address else "a local Ray instance"
            raise UserError(f"cannot start or join {where}: {str(exc).strip().splitlines()[0]}") from None
        self.started_here = address is None
        self.slots = max(1, int(ray.cluster_resources().get("CPU", 1)))
        self.address = address
        self._remote: dict[Callable, Any] = {}

    def put(self, value):
        """A value shared by many jobs, stored once in Ray's object store."""
        return self._ray.put(value)

    def _task(self, fn):
        if fn not in self._remote:
            self._remote[fn] = self._ray.remote(num_cpus=self.threads_per_task, max_retries=TASK_RETRIES,
                                                retry_exceptions=False)(fn)
        return self._remote[fn]

    def run(self, jobs: Sequence[Job], on_done: Done, on_start: Callable[[str], None] | None = None,
            on_tick: Callable[[], None] | None = None) -> None:
        ray = self._ray
        pending = {}
        for name, fn, args in jobs:
            pending[self._task(fn).remote(*args)] = name
            if on_start is not None:
                on_start(name)
        while pending:
            ready, _ = ray.wait(list(pending), num_returns=1, timeout=0.5)
            for ref in ready:
                name = pending.pop(ref)
                try:
                    result = ray.get(ref)
                except ray.exceptions.RayError as exc:  # the worker died and the retries did too
                    first = str(exc).strip().splitlines()[0] if str(exc).strip() else ""
                    result = {"status": "failed", "lost": True, "worker": None, "wall_s": None,
                              "error": f"worker lost after {TASK_RETRIES} retry: {exc.__class__.__name__}: {first}"}
                on_done(name, result)
            if not ready and on_tick is not None:
                on_tick()  # nothing ended within the timeout: a display may refresh

    def close(self) -> None:
        if self._ray.is_initialized():
            self._ray.shutdown()


def make_engine(workers: int | None, address: str | None, *, say: Callable[[str], None]):
    """The engine of a run: Ray if it is installed, else in-process (saying how to get Ray)."""
    if workers is not None and workers < 1:
        raise UserError(f"--workers must be >= 1, got {workers}")
    if not ray_available():
        if address is not None:
            raise UserError(f"--address needs Ray: {INSTALL_HINT}")
        say(f"Ray is not installed: lessons run one after another in this process ({INSTALL_HINT} parallelises them)")
        return SequentialEngine()
    return RayEngine(workers, address)
