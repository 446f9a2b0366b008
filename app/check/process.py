"""One worker process: started from a *forkserver*, sent one job at a time over a pipe, and
stopped (SIGKILL) when the job goes over its CPU-time limit.

**Time limits are CPU time in the worker.** A job's limit counts the worker's own CPU
seconds (``/proc/<pid>/stat``), not the time it waited for a worker or for a core: a
check that takes 0.4 s alone gets the same verdict on a busy server. A job that does not
use the CPU (stuck) is stopped after :data:`WALL_FACTOR` times its limit, plus
:data:`WALL_GRACE_S`.

A job's answer crosses the pipe, except a large one that the job spooled to a file
(:mod:`app.check.spool`): only the file's descriptor crosses, and the main process reads
it in chunks.
"""

from __future__ import annotations

import multiprocessing
import os
import threading
import time
from typing import Any

from app.check import spool
from app.check.worker import worker_main
from models.answers import answer_check as ac

#: Longest wait for a new worker to be ready, in seconds.
STARTUP_TIMEOUT_S = 120.0
#: A job is stopped after this many times its CPU limit in wall-clock time, even if it did
#: not use the CPU (a stuck worker), plus :data:`WALL_GRACE_S`.
WALL_FACTOR = 10.0
WALL_GRACE_S = 5.0
#: How often a running job's CPU time is read, in seconds.
POLL_S = 0.02

_TICKS = os.sysconf("SC_CLK_TCK") if hasattr(os, "sysconf") else 100

#: What :meth:`Worker.run` answers: ``(status, result)``.
Outcome = tuple[str, Any]


def context() -> Any:
    """The ``multiprocessing`` context workers start from: a forkserver where there is one
    (safe in a multi-threaded server, unlike a bare fork), else spawn."""
    methods = multiprocessing.get_all_start_methods()
    if "forkserver" in methods:
        ctx = multiprocessing.get_context("forkserver")
        # Workers fork from a server that already imported sympy, the checker, the
        # numeric model and scipy's integrators (a run's first import would eat its CPU
        # budget): they start in milliseconds. (Only takes effect if the forkserver is not
        # running yet.)
        ctx.set_forkserver_preload(["app.check", "app.check.jobs", "scipy.integrate"])
        return ctx
    return multiprocessing.get_context("spawn")


def cpu_seconds(pid: int) -> float | None:
    """User + system CPU seconds of process ``pid`` (None where /proc cannot tell)."""
    try:
        with open(f"/proc/{pid}/stat", encoding="ascii") as f:
            fields = f.read().rsplit(")", 1)[1].split()
    except (OSError, IndexError):
        return None
    return (int(fields[11]) + int(fields[12])) / _TICKS


class Worker:
    """A worker process and its end of the pipe."""

    def __init__(self, ctx: Any, catalogue: dict[str, ac.Quantity], generation: int) -> None:
        self.generation = generation
        self.conn, child = ctx.Pipe(duplex=True)
        self.process = ctx.Process(
            target=worker_main, args=(child, catalogue), daemon=True, name="scara-check"
        )
        self.process.start()
        child.close()

    def wait_ready(self, timeout: float) -> bool:
        try:
            return bool(self.conn.poll(timeout)) and self.conn.recv() == "ready"
        except (EOFError, OSError):
            return False

    def run(
        self,
        job: str,
        args: tuple[Any, ...],
        limit_s: float,
        cancelled: threading.Event | None = None,
    ) -> Outcome:
        """Send the job and wait for its answer, within ``limit_s`` CPU seconds of this
        worker: ``("ok", result)``, ``("timeout", None)``, ``("cancelled", None)`` (the
        caller left) or ``("error", None)``; the worker is to be killed unless "ok"."""
        pid = self.process.pid
        start_cpu = cpu_seconds(pid) if pid is not None else None
        started = time.monotonic()
        wall_limit = limit_s * WALL_FACTOR + WALL_GRACE_S if start_cpu is not None else limit_s
        try:
            self.conn.send((job, args))
            while not self.conn.poll(POLL_S):
                if cancelled is not None and cancelled.is_set():
                    return "cancelled", None
                if time.monotonic() - started > wall_limit:
                    return "timeout", None
                if start_cpu is not None and pid is not None:
                    used = cpu_seconds(pid)
                    if used is None:  # the process is gone
                        return "error", None
                    if used - start_cpu > limit_s:
                        return "timeout", None
            return "ok", spool.receive(self.conn, self.conn.recv())
        except (EOFError, OSError, ValueError):
            return "error", None

    def kill(self) -> None:
        try:
            self.process.kill()
            self.process.join(5)
        except (OSError, ValueError, AssertionError):
            pass
        try:
            self.conn.close()
        except OSError:
            pass
