"""The worker pool: every heavy request (a check, a simulation, a batch of panels, the checks
of a graded sheet) runs in a worker process, with a CPU-time limit, and each student gets a
fair share.

Reading and comparing a formula can take arbitrarily long (``expand`` of a large power,
``simplify``…), a simulation or a batch of 10,000 states takes seconds, and a thread cannot
be stopped; in the process that relays the class's websockets such work also holds the
interpreter (the GIL) while every tab waits. So each job runs in one of :data:`POOL_SIZE`
worker processes, started from a ``multiprocessing`` *forkserver* (safe in a
multi-threaded server, unlike a bare fork). Workers run under a memory limit.

**Time limits are CPU time in the worker.** A job's limit counts the worker's own CPU
seconds (``/proc/<pid>/stat``), not the time it waited for a worker or for a core: a
check that takes 0.4 s alone gets the same verdict on a busy server. A worker over its
limit is killed (SIGKILL), a fresh one is started, and the job answers "timeout". A job
that does not use the CPU (stuck) is killed after :data:`WALL_FACTOR` times its limit.

**Fair shares.** Each job names its *client*: a student (the client's address), or the
instructor (the private link's cookie):

* a client has at most :data:`CLIENT_LIMIT` jobs running or waiting, whatever their kind
  and however many tabs it has open; one more is answered "limit" at once (the app says
  "busy", the API 429 with ``Retry-After``), never queued;
* at most :data:`QUEUE_LIMIT` jobs wait in all; beyond, "busy" at once (503);
* a free worker goes to the clients in turn (round robin over the clients that wait),
  not to whoever asked first, so a client waits for at most one job per other client
  ahead of it, each bounded by its limit;
* a job that waited :data:`QUEUE_WAIT_S` for a worker is answered "busy".

Each worker has a runner thread that takes the next client's job; callers either wait
(:meth:`WorkerPool.call`) or are called back (:meth:`WorkerPool.submit`), so that no
viser callback thread waits for a check. Calls without a client (``client=None``: scripts
in the same process, the CLI's grading) have no limit and take their turn as one client.
"""

from __future__ import annotations

import multiprocessing
import os
import sys
import threading
import time
from collections import deque
from collections.abc import Callable
from typing import Any

from app.check.worker import CHECK_JOB, worker_main
from models.answers import answer_check as ac

#: CPU-time limit of one check (parse, compare, typeset), in seconds of the worker's CPU.
TIMEOUT_S = 1.0
#: Number of worker processes: two per core, at most 4 (quick checks still run while slow
#: ones use up their second).
POOL_SIZE = max(2, min(4, 2 * (os.cpu_count() or 1)))
#: Most jobs one client may have running or waiting at once (more: "busy" at once).
CLIENT_LIMIT = 2
#: Most jobs waiting for a worker, all clients together (more: "busy" at once).
QUEUE_LIMIT = 64
#: Longest wait for a free worker before answering "busy", in seconds.
QUEUE_WAIT_S = 15.0
#: Longest wait for a new worker to be ready, in seconds.
STARTUP_TIMEOUT_S = 120.0
#: A job is killed after this many times its CPU limit in wall-clock time, even if it did
#: not use the CPU (a stuck worker), plus :data:`WALL_GRACE_S`.
WALL_FACTOR = 10.0
WALL_GRACE_S = 5.0
#: How often a running job's CPU time is read, in seconds.
POLL_S = 0.02
#: Seconds a client told "busy" is advised to wait (``Retry-After``).
RETRY_AFTER_S = 2

_TICKS = os.sysconf("SC_CLK_TCK") if hasattr(os, "sysconf") else 100


def _context() -> Any:
    methods = multiprocessing.get_all_start_methods()
    if "forkserver" in methods:
        ctx = multiprocessing.get_context("forkserver")
        # Workers fork from a server that already imported sympy, the checker and the
        # numeric model: they start in milliseconds. (Only takes effect if the forkserver
        # is not running yet.)
        ctx.set_forkserver_preload(["app.check", "app.check.jobs"])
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


class _Worker:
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
    ) -> tuple[str, Any]:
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
            return "ok", self.conn.recv()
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


Outcome = tuple[str, Any]


class Ticket:
    """One job: waiting, running, or answered (:attr:`outcome`)."""

    __slots__ = (
        "args",
        "cancelled",
        "client",
        "deadline",
        "done",
        "job",
        "limit_s",
        "on_done",
        "outcome",
    )

    def __init__(
        self,
        job: str,
        args: tuple[Any, ...],
        limit_s: float,
        client: str | None,
        deadline: float,
        on_done: Callable[[Outcome], None] | None,
    ) -> None:
        self.job, self.args, self.limit_s, self.client = job, args, limit_s, client
        self.deadline = deadline
        self.on_done = on_done
        self.done = threading.Event()
        self.cancelled = threading.Event()
        self.outcome: Outcome = ("error", None)

    def wait(self, timeout: float | None = None) -> Outcome:
        self.done.wait(timeout)
        return self.outcome


class WorkerPool:
    """Worker processes that run jobs with a CPU-time limit, shared fairly by clients; safe
    to call from many threads.

    Like every ``multiprocessing`` start method but fork, the workers import the
    ``__main__`` module of the program: a script using this pool must keep its
    top-level code under ``if __name__ == "__main__":`` (uvicorn, pytest, the
    ``scara-lab`` command do).
    """

    #: After a worker failed to start, seconds before trying again (calls fail fast meanwhile).
    RETRY_AFTER_S = 5.0

    def __init__(
        self,
        size: int = POOL_SIZE,
        client_limit: int = CLIENT_LIMIT,
        queue_limit: int = QUEUE_LIMIT,
    ) -> None:
        self.size = size
        self.client_limit = client_limit
        self.queue_limit = queue_limit
        self._cond = threading.Condition()
        self._generation = 0
        self._runners = 0  # runner threads of the current generation
        self._ready: set[_Worker] = set()  # idle workers, ready for a job
        self._running: set[_Worker] = set()
        self._ctx: Any = None
        self._failed_at: float | None = None  # last failure to start a worker
        self._pending: dict[str | None, int] = {}  # jobs running or waiting, per client
        self._queues: dict[str | None, deque[Ticket]] = {}  # waiting jobs, per client
        self._turns: deque[str | None] = deque()  # clients that wait, in turn order
        self._waiting = 0
        self._sweeper = False
        self._orphans: list[Ticket] = []  # answered in bulk, to be called back by the sweeper
        self.restarts = 0  # workers killed (timeouts, crashes)
        self.refused = 0  # jobs answered "limit" (a client over its share)
        self.overflowed = 0  # jobs answered "busy" at once (the queue full)
        self.cancelled = 0  # jobs stopped because their caller left
        #: Closed for good (the server is stopping): every job is answered "error" at once.
        self.closed = False

    # -- workers ---------------------------------------------------------------------------

    def prepare(self) -> None:
        """Start the forkserver now: it imports sympy and the checker (about 1 s) in its own
        process, alongside the derivation of the catalogue in this one."""
        with self._cond:
            if self._ctx is None:
                self._ctx = _context()
            ctx = self._ctx
        if ctx.get_start_method() == "forkserver":
            from multiprocessing import forkserver

            forkserver.ensure_running()

    def start(self) -> None:
        """Start the missing runners and their workers (in the background; returns at once)."""
        with self._cond:
            self._start_locked()

    def _start_locked(self) -> None:
        while self._runners < self.size:
            self._runners += 1
            threading.Thread(
                target=self._runner, args=(self._generation,), daemon=True, name="scara-check-run"
            ).start()
        if not self._sweeper:
            self._sweeper = True
            threading.Thread(target=self._sweep, daemon=True, name="scara-check-sweep").start()

    def _new_worker(self, generation: int) -> _Worker | None:
        while True:
            with self._cond:
                if generation != self._generation:
                    return None
                failed = self._failed_at
                if self._ctx is None:
                    self._ctx = _context()
                ctx = self._ctx
            if failed is not None:
                wait = self.RETRY_AFTER_S - (time.monotonic() - failed)
                if wait > 0:
                    time.sleep(min(wait, 0.5))
                    continue
            worker: _Worker | None = None
            try:
                worker = _Worker(ctx, _catalogue_payload(), generation)
                if worker.wait_ready(STARTUP_TIMEOUT_S):
                    with self._cond:
                        self._failed_at = None
                    return worker
            except Exception as exc:  # cannot start a worker: say so, retry later
                print(f"scara-lab check: cannot start a worker: {exc!r}"[:300], file=sys.stderr)
            if worker is not None:
                worker.kill()
            with self._cond:
                self._failed_at = time.monotonic()
                if not self._ready and not self._running:
                    self._fail_waiting_locked("error")  # nobody can serve them now
                self._cond.notify_all()

    def _runner(self, generation: int) -> None:
        worker: _Worker | None = None
        try:
            while True:
                if worker is None:
                    worker = self._new_worker(generation)
                    if worker is None:
                        return
                try:
                    ticket = self._next_ticket(worker, generation)
                except _Dead:
                    worker.kill()
                    worker = None
                    with self._cond:
                        self.restarts += 1
                    continue
                if ticket is None:
                    return
                outcome = worker.run(ticket.job, ticket.args, ticket.limit_s, ticket.cancelled)
                with self._cond:
                    self._running.discard(worker)
                if outcome[0] != "ok":
                    worker.kill()  # SIGKILL: the only way to stop a computation for sure
                    worker = None
                    with self._cond:
                        self.restarts += 1
                        self.cancelled += outcome[0] == "cancelled"
                self._finish(ticket, outcome)
        finally:
            if worker is not None:
                worker.kill()
            with self._cond:
                if worker is not None:
                    self._ready.discard(worker)
                    self._running.discard(worker)
                if generation == self._generation:
                    self._runners -= 1
                self._cond.notify_all()

    def _next_ticket(self, worker: _Worker, generation: int) -> Ticket | None:
        with self._cond:
            self._ready.add(worker)
            self._cond.notify_all()
            try:
                while True:
                    if generation != self._generation:
                        return None
                    if not worker.process.is_alive():
                        raise _Dead
                    if self._turns:
                        client = self._turns.popleft()
                        queue = self._queues[client]
                        ticket = queue.popleft()
                        if queue:
                            self._turns.append(client)  # its next job waits for its next turn
                        else:
                            del self._queues[client]
                        self._waiting -= 1
                        self._running.add(worker)
                        return ticket
                    self._cond.wait(1.0)
            finally:
                self._ready.discard(worker)

    def _finish(self, ticket: Ticket, outcome: Outcome) -> None:
        with self._cond:
            left = self._pending.get(ticket.client, 1) - 1
            if left > 0:
                self._pending[ticket.client] = left
            else:
                self._pending.pop(ticket.client, None)
        ticket.outcome = outcome
        ticket.done.set()
        if ticket.on_done is not None:
            try:
                ticket.on_done(outcome)
            except Exception as exc:  # a caller's callback must not stop a runner
                print(f"scara-lab check: a callback failed: {exc!r}"[:300], file=sys.stderr)

    def _withdraw_locked(self, ticket: Ticket) -> bool:
        """Take a waiting ticket out of its queue (False if a runner has it already)."""
        queue = self._queues.get(ticket.client)
        if queue is None or ticket not in queue:
            return False
        queue.remove(ticket)
        self._waiting -= 1
        if not queue:
            del self._queues[ticket.client]
            self._turns.remove(ticket.client)
        return True

    def _fail_waiting_locked(self, status: str) -> list[Ticket]:
        failed = [t for q in self._queues.values() for t in q]
        for t in failed:
            self._withdraw_locked(t)
        # Answered outside the lock by the sweeper: mark them now.
        for t in failed:
            t.outcome = (status, None)
        self._orphans.extend(failed)
        return failed

    def _sweep(self) -> None:
        """Answer "busy" to the jobs that waited too long, and the jobs failed in bulk;
        ends when the pool has stopped and nothing is left to answer."""
        while True:
            time.sleep(0.1)
            now = time.monotonic()
            with self._cond:
                if not self._runners and not self._queues and not self._orphans:
                    self._sweeper = False
                    return
                # While the first workers start (seconds: the catalogue is derived), nobody
                # waits behind another client: the wait counts once a worker serves.
                serving = bool(self._ready or self._running)
                expired = [
                    t for q in self._queues.values() for t in q if serving and t.deadline <= now
                ]
                for t in expired:
                    self._withdraw_locked(t)
                orphans, self._orphans = self._orphans, []
            for t in expired:
                self._finish(t, ("busy", None))
            for t in orphans:
                self._finish(t, t.outcome)

    # -- calls ---------------------------------------------------------------------------------

    def submit(
        self,
        job: str,
        args: tuple[Any, ...],
        limit_s: float = TIMEOUT_S,
        client: str | None = None,
        on_done: Callable[[Outcome], None] | None = None,
        wait_s: float = QUEUE_WAIT_S,
    ) -> Ticket:
        """Queue ``job(*args)`` for ``client`` and return at once; ``on_done(outcome)`` is
        called (from a pool thread) when it is answered, as :meth:`call` describes. A job
        refused at once is answered before this returns."""
        ticket = Ticket(job, args, limit_s, client, time.monotonic() + wait_s, on_done)
        refusal: str | None = None
        with self._cond:
            if self.closed:
                refusal = "error"
            elif client is not None and self._pending.get(client, 0) >= self.client_limit:
                self.refused += 1
                refusal = "limit"
            elif self._waiting >= self.queue_limit:
                self.overflowed += 1
                refusal = "busy"
            elif (
                self._failed_at is not None
                and not self._ready
                and not self._running
                and time.monotonic() - self._failed_at < self.RETRY_AFTER_S
            ):
                refusal = "error"  # no worker can start now: do not make anyone wait
            else:
                self._start_locked()
                self._pending[client] = self._pending.get(client, 0) + 1
                queue = self._queues.get(client)
                if queue is None:
                    queue = self._queues[client] = deque()
                    self._turns.append(client)
                queue.append(ticket)
                self._waiting += 1
                self._cond.notify()
        if refusal is not None:
            ticket.outcome = (refusal, None)
            ticket.done.set()
            if on_done is not None:
                on_done(ticket.outcome)
        return ticket

    def call(
        self,
        job: str,
        args: tuple[Any, ...],
        timeout: float = TIMEOUT_S,
        client: str | None = None,
        wait_s: float = QUEUE_WAIT_S,
    ) -> Outcome:
        """Run ``job(*args)`` in a worker for ``client``, within ``timeout`` CPU seconds:
        ``("ok", result)``, ``("timeout", None)``, ``("limit", None)`` (the client already
        has :attr:`client_limit` jobs running or waiting), ``("busy", None)`` (the queue is
        full, or no worker was free within ``wait_s``) or ``("error", None)`` (no worker,
        or the pool stopped)."""
        ticket = self.submit(job, args, timeout, client, wait_s=wait_s)
        try:
            while not ticket.done.wait(0.5):
                pass
        except BaseException:  # interrupted while waiting: give back what was taken
            with self._cond:
                if self._withdraw_locked(ticket):
                    self._orphans.append(ticket)
            raise
        return ticket.outcome

    def cancel(self, ticket: Ticket) -> None:
        """The caller left: a waiting job gives up its turn, a running one is stopped (its
        worker killed and replaced); either answers "cancelled"."""
        ticket.cancelled.set()
        with self._cond:
            if self._withdraw_locked(ticket):
                ticket.outcome = ("cancelled", None)
                self._orphans.append(ticket)

    def shutdown(self) -> None:
        """Kill every worker; waiting jobs are answered "busy" and running ones "error"
        (a later :meth:`call` starts new workers)."""
        with self._cond:
            self._generation += 1
            self._runners = 0
            self._failed_at = None
            workers = list(self._ready | self._running)
            self._ready.clear()
            self._running.clear()
            self._fail_waiting_locked("busy")
            self._cond.notify_all()
        for worker in workers:
            worker.kill()

    def close(self) -> None:
        """Stop for good (the server is stopping): kill the workers, answer every job."""
        with self._cond:
            self.closed = True
        self.shutdown()

    def wait_ready(self, timeout: float = STARTUP_TIMEOUT_S) -> bool:
        """Start the workers and wait until all are idle and ready (warm-up, tests)."""
        deadline = time.monotonic() + timeout
        with self._cond:
            self._start_locked()
            while len(self._ready) < self.size:
                if self._failed_at is not None and not self._ready and not self._running:
                    return False
                remaining = deadline - time.monotonic()
                if remaining <= 0:
                    return False
                self._cond.wait(min(remaining, 0.5))
            return True

    def pids(self) -> list[int]:
        """The process ids of the idle workers (for tests)."""
        with self._cond:
            return [w.process.pid for w in self._ready if w.process.pid is not None]

    def load(self) -> dict[str, int]:
        """Jobs waiting and running, and the clients with jobs (for health and tests)."""
        with self._cond:
            return {
                "waiting": self._waiting,
                "running": len(self._running),
                "clients": len(self._pending),
            }


class _Dead(Exception):
    """A worker died while idle."""


_payload_lock = threading.Lock()


def _catalogue_payload() -> dict[str, ac.Quantity]:
    with _payload_lock:  # derive() takes seconds: compute it once, not once per thread
        return ac.catalogue()


_POOL = WorkerPool()


def pool() -> WorkerPool:
    """The process-wide pool of workers."""
    return _POOL


def warm_up_now() -> None:
    """Derive the results, start every worker and run one check through the pool, before
    returning (the server's warm-up, :mod:`app.server.readiness`); RuntimeError if it fails."""
    _POOL.prepare()
    _catalogue_payload()
    if not _POOL.wait_ready():
        raise RuntimeError("the check workers did not start")
    entry = next(iter(ac.catalogue().values()))
    status, result = _POOL.call(CHECK_JOB, (entry.id, "0"))
    if status != "ok" or not isinstance(result, dict) or result.get("status") != "checked":
        raise RuntimeError(f"a first check did not answer: {status} {result!r:.100}")
