"""The worker pool: every heavy request (a check, a simulation, a batch of panels, the checks
of a graded sheet) runs in a worker process, with a CPU-time limit, and each student gets a
fair share.

Reading and comparing a formula can take arbitrarily long (``expand`` of a large power,
``simplify``…), a simulation or a batch of 10,000 states takes seconds, and a thread cannot
be stopped; in the process that relays the class's websockets such work also holds the
interpreter (the GIL) while every tab waits. So each job runs in one of :data:`POOL_SIZE`
worker processes (:mod:`app.check.process`: CPU-time limits, SIGKILL past them), shared
by the clients in turn (:mod:`app.check.fair`: at most :data:`CLIENT_LIMIT` jobs per
client, :data:`QUEUE_LIMIT` waiting in all, "busy" at once beyond). A job that waited
:data:`QUEUE_WAIT_S` for a worker is answered "busy".

A job is a name of :data:`app.check.worker.JOBS` and its arguments. Each worker has a
runner thread that takes the next client's job; callers either wait (:meth:`WorkerPool.call`)
or are called back (:meth:`WorkerPool.submit`), so that no viser callback thread waits for
a check.
"""

from __future__ import annotations

import os
import sys
import threading
import time
from collections.abc import Callable
from typing import Any, Concatenate, ParamSpec

from app.check.fair import FairQueue
from app.check.fair import Ticket as Ticket  # where callers found it
from app.check.process import POLL_S as POLL_S  # these four: where callers found them
from app.check.process import STARTUP_TIMEOUT_S, Outcome, Worker, context
from app.check.process import WALL_FACTOR as WALL_FACTOR
from app.check.process import WALL_GRACE_S as WALL_GRACE_S
from app.check.process import cpu_seconds as cpu_seconds
from app.check.worker import CHECK_JOB
from app.threads import start_daemon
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
#: Seconds a client told "busy" is advised to wait (``Retry-After``).
RETRY_AFTER_S = 2


_P = ParamSpec("_P")


def _then_wait(
    submit: Callable[Concatenate[WorkerPool, _P], Ticket],
) -> Callable[Concatenate[WorkerPool, _P], Outcome]:
    def call(self: WorkerPool, *args: _P.args, **kwargs: _P.kwargs) -> Outcome:
        return self.wait(submit(self, *args, **kwargs))

    call.__doc__ = ":meth:`submit`, then :meth:`wait` for its outcome (the same arguments)."
    return call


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
        self._cond = threading.Condition()
        self._generation = 0
        self._runners = 0  # runner threads of the current generation
        self._ready: set[Worker] = set()  # idle workers, ready for a job
        self._running: set[Worker] = set()
        self._ctx: Any = None
        self._failed_at: float | None = None  # last failure to start a worker
        self._fair = FairQueue(client_limit, queue_limit)
        self._sweeper = False
        self._orphans: list[Ticket] = []  # answered in bulk, to be called back by the sweeper
        self.restarts = 0  # workers killed (timeouts, crashes)
        self.cancelled = 0  # jobs stopped because their caller left
        #: Closed for good (the server is stopping): every job is answered "error" at once.
        self.closed = False

    @property
    def refused(self) -> int:
        """Jobs answered "limit" (a client over its share)."""
        return self._fair.refused

    # -- workers ---------------------------------------------------------------------------

    def prepare(self) -> None:
        """Start the forkserver now: it imports sympy and the checker (about 1 s) in its own
        process, alongside the derivation of the catalogue in this one."""
        with self._cond:
            if self._ctx is None:
                self._ctx = context()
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
            start_daemon(self._runner, "scara-check-run", self._generation)
        if not self._sweeper:
            self._sweeper = True
            start_daemon(self._sweep, "scara-check-sweep")

    def _new_worker(self, generation: int) -> Worker | None:
        while True:
            with self._cond:
                if generation != self._generation:
                    return None
                failed = self._failed_at
                if self._ctx is None:
                    self._ctx = context()
                ctx = self._ctx
            if failed is not None:
                wait = self.RETRY_AFTER_S - (time.monotonic() - failed)
                if wait > 0:
                    time.sleep(min(wait, 0.5))
                    continue
            worker: Worker | None = None
            try:
                worker = Worker(ctx, _catalogue_payload(), generation)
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
        worker: Worker | None = None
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

    def _next_ticket(self, worker: Worker, generation: int) -> Ticket | None:
        with self._cond:
            self._ready.add(worker)
            self._cond.notify_all()
            try:
                while True:
                    if generation != self._generation:
                        return None
                    if not worker.process.is_alive():
                        raise _Dead
                    ticket = self._fair.pop()
                    if ticket is not None:
                        self._running.add(worker)
                        return ticket
                    self._cond.wait(1.0)
            finally:
                self._ready.discard(worker)

    def _finish(self, ticket: Ticket, outcome: Outcome) -> None:
        with self._cond:
            self._fair.done(ticket)
        ticket.outcome = outcome
        ticket.done.set()
        if ticket.on_done is not None:
            try:
                ticket.on_done(outcome)
            except Exception as exc:  # a caller's callback must not stop a runner
                print(f"scara-lab check: a callback failed: {exc!r}"[:300], file=sys.stderr)

    def _fail_waiting_locked(self, status: str) -> list[Ticket]:
        failed = self._fair.withdraw_all()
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
                if not self._runners and not self._fair and not self._orphans:
                    self._sweeper = False
                    return
                # While the first workers start (seconds: the catalogue is derived), nobody
                # waits behind another client: the wait counts once a worker serves.
                expired = self._fair.withdraw_all(now) if self._ready or self._running else []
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
        timeout: float = TIMEOUT_S,
        client: str | None = None,
        on_done: Callable[[Outcome], None] | None = None,
        wait_s: float = QUEUE_WAIT_S,
    ) -> Ticket:
        """Queue ``job(*args)`` (a job of :data:`app.check.worker.JOBS`) for ``client``,
        within ``timeout`` CPU seconds, and return at once; ``on_done(outcome)`` is called
        (from a pool thread) when it is answered: ``("ok", result)``, ``("timeout",
        None)``, ``("limit", None)`` (the client already has :attr:`client_limit` jobs
        running or waiting), ``("busy", None)`` (the queue is full, or no worker was free
        within ``wait_s``), ``("cancelled", None)`` or ``("error", None)`` (no worker, or
        the pool stopped). A job refused at once is answered before this returns."""
        ticket = Ticket(job, args, timeout, client, time.monotonic() + wait_s, on_done)
        with self._cond:
            refusal = "error" if self.closed else self._fair.refusal(client)
            if refusal is None and (
                self._failed_at is not None
                and not self._ready
                and not self._running
                and time.monotonic() - self._failed_at < self.RETRY_AFTER_S
            ):
                refusal = "error"  # no worker can start now: do not make anyone wait
            if refusal is None:
                self._start_locked()
                self._fair.push(ticket)
                self._cond.notify()
        if refusal is not None:
            ticket.outcome = (refusal, None)
            ticket.done.set()
            if on_done is not None:
                on_done(ticket.outcome)
        return ticket

    def wait(self, ticket: Ticket) -> Outcome:
        """``ticket``'s outcome, once answered; a caller interrupted while it waits gives
        back its place."""
        try:
            while not ticket.done.wait(0.5):
                pass
        except BaseException:
            with self._cond:
                if self._fair.withdraw(ticket):
                    self._orphans.append(ticket)
            raise
        return ticket.outcome

    #: :meth:`submit`, then :meth:`wait` for its outcome (the same arguments).
    call = _then_wait(submit)

    def cancel(self, ticket: Ticket) -> None:
        """The caller left: a waiting job gives up its turn, a running one is stopped (its
        worker killed and replaced); either answers "cancelled"."""
        ticket.cancelled.set()
        with self._cond:
            if self._fair.withdraw(ticket):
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
                "waiting": self._fair.waiting,
                "running": len(self._running),
                "clients": self._fair.clients,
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
    entry = next(e for e in ac.catalogue().values() if e.kind == "expr")  # "0" is one formula
    status, result = _POOL.call(CHECK_JOB, (entry.id, "0"))
    if status != "ok" or not isinstance(result, dict) or result.get("status") != "checked":
        raise RuntimeError(f"a first check did not answer: {status} {result!r:.100}")
