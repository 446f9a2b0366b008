"""The worker pool: checks run in worker processes with a hard time limit, and each client
gets its fair share.

Reading and comparing a formula can take arbitrarily long (``expand`` of a large power,
``simplify``…) and a thread cannot be stopped, so each check runs in one of
:data:`POOL_SIZE` worker processes, started from a ``multiprocessing`` *forkserver* (safe
in a multi-threaded server, unlike a bare fork). The caller waits ``timeout`` seconds for
the answer; past that, the worker is killed (SIGKILL), a fresh one is started in the
background, and the caller gets "timeout". Workers also run under a memory limit.

**Fairness.** One tab (or one script on ``POST /api/check``) must not delay the other
students' checks. Each call names its *client* (the tab's id for the GUI, the remote
address for the API):

* a client has at most :data:`CLIENT_LIMIT` checks running or waiting; one more is
  answered "limit" at once (the app says "busy"), so a flood never fills the queue;
* a free worker goes to the clients in turn (round robin over the clients that wait),
  not to whoever asked first, so a client waits for at most one check per other client
  ahead of it, each bounded by the time limit.

Calls without a client (``client=None``: the grading of answer sheets, scripts in the
same process) have no limit and take their turn as one client.
"""

from __future__ import annotations

import multiprocessing
import os
import sys
import threading
import time
from collections import deque
from typing import Any

from app.check.worker import CHECK_JOB, worker_main
from models.answers import answer_check as ac

#: Time limit of one check (parse, compare, typeset), in seconds, enforced by killing the worker.
TIMEOUT_S = 1.0
#: Number of worker processes: two per core, at most 4 (quick checks still run while slow
#: ones use up their second).
POOL_SIZE = max(2, min(4, 2 * (os.cpu_count() or 1)))
#: Most checks one client may have running or waiting at once (more: "busy" at once).
CLIENT_LIMIT = 2
#: Longest wait for a free worker before answering "busy", in seconds.
QUEUE_WAIT_S = 15.0
#: Longest wait for a new worker to be ready, in seconds.
STARTUP_TIMEOUT_S = 120.0


def _context() -> Any:
    methods = multiprocessing.get_all_start_methods()
    if "forkserver" in methods:
        ctx = multiprocessing.get_context("forkserver")
        # Workers fork from a server that already imported sympy and the checker: they
        # start in milliseconds. (Only takes effect if the forkserver is not running yet.)
        ctx.set_forkserver_preload(["app.check"])
        return ctx
    return multiprocessing.get_context("spawn")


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


class _Ticket:
    """One call waiting for a worker; ``worker`` is set when its turn comes."""

    __slots__ = ("client", "worker")

    def __init__(self, client: str | None) -> None:
        self.client = client
        self.worker: _Worker | None = None


class CheckPool:
    """Worker processes that run jobs with a hard time limit, shared fairly by clients; safe
    to call from many threads.

    :meth:`call` waits for its client's turn at a free worker (at most
    :data:`QUEUE_WAIT_S`), sends the job, and waits ``timeout`` seconds for the answer; a
    worker that does not answer in time is killed and replaced, in the background.

    Like every ``multiprocessing`` start method but fork, the workers import the
    ``__main__`` module of the program: a script using this pool must keep its
    top-level code under ``if __name__ == "__main__":`` (uvicorn, pytest, the
    ``scara-lab`` command do).
    """

    #: After a worker failed to start, seconds before trying again (calls fail fast meanwhile).
    RETRY_AFTER_S = 5.0

    def __init__(self, size: int = POOL_SIZE, client_limit: int = CLIENT_LIMIT) -> None:
        self.size = size
        self.client_limit = client_limit
        self._cond = threading.Condition()
        self._idle: list[_Worker] = []
        self._live = 0  # workers started or starting, of the current generation
        self._generation = 0
        self._ctx: Any = None
        self._failed_at: float | None = None  # last failure to start a worker
        self._pending: dict[str | None, int] = {}  # calls running or waiting, per client
        self._queues: dict[str | None, deque[_Ticket]] = {}  # waiting calls, per client
        self._turns: deque[str | None] = deque()  # clients that wait, in turn order
        self.restarts = 0  # workers killed (timeouts, crashes)
        self.refused = 0  # calls answered "limit" (a client over its share)

    # -- workers ---------------------------------------------------------------------------

    def _spawn(self, generation: int) -> None:
        worker: _Worker | None = None
        ok = False
        try:
            with self._cond:
                if self._ctx is None:
                    self._ctx = _context()
                ctx = self._ctx
            worker = _Worker(ctx, _catalogue_payload(), generation)
            ok = worker.wait_ready(STARTUP_TIMEOUT_S)
        except Exception as exc:  # cannot start a worker: say so, a later call retries
            print(f"scara-lab check: cannot start a worker: {exc!r}"[:300], file=sys.stderr)
        with self._cond:
            current = generation == self._generation
            if ok and current:
                assert worker is not None
                self._failed_at = None
                self._idle.append(worker)
                self._dispatch_locked()
                self._cond.notify_all()
                return
            if current:
                self._live -= 1
                self._failed_at = time.monotonic()
                self._cond.notify_all()
        if worker is not None:
            worker.kill()

    def _start_locked(self) -> None:
        if self._failed_at is not None and time.monotonic() - self._failed_at < self.RETRY_AFTER_S:
            return
        missing = self.size - self._live
        if missing <= 0:
            return
        self._live += missing
        for _ in range(missing):
            threading.Thread(
                target=self._spawn, args=(self._generation,), daemon=True, name="scara-check-spawn"
            ).start()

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
        """Start the missing workers (in the background; returns at once)."""
        with self._cond:
            self._start_locked()

    def _discard(self, worker: _Worker) -> None:
        worker.kill()
        with self._cond:
            self.restarts += 1
            if worker.generation == self._generation:
                self._live -= 1
            self._start_locked()

    def _release(self, worker: _Worker) -> None:
        with self._cond:
            if worker.generation == self._generation:
                self._idle.append(worker)
                self._dispatch_locked()
                self._cond.notify_all()
                return
        worker.kill()

    # -- turns -------------------------------------------------------------------------------

    def _enqueue_locked(self, ticket: _Ticket) -> None:
        queue = self._queues.get(ticket.client)
        if queue is None:
            queue = self._queues[ticket.client] = deque()
            self._turns.append(ticket.client)
        queue.append(ticket)

    def _dequeue_locked(self, ticket: _Ticket) -> None:
        queue = self._queues.get(ticket.client)
        if queue is None or ticket not in queue:
            return
        queue.remove(ticket)
        if not queue:
            del self._queues[ticket.client]
            self._turns.remove(ticket.client)

    def _dispatch_locked(self) -> None:
        """Give the idle workers to the waiting calls, one client after another."""
        while self._idle and self._turns:
            worker = self._idle.pop()
            if not worker.process.is_alive():
                worker.kill()
                self._live -= 1
                self.restarts += 1
                self._start_locked()
                continue
            client = self._turns.popleft()
            queue = self._queues[client]
            queue.popleft().worker = worker
            if queue:
                self._turns.append(client)  # its next call waits for its next turn
            else:
                del self._queues[client]

    def _acquire(self, wait: float, client: str | None) -> tuple[str, _Worker | None]:
        deadline = time.monotonic() + wait
        ticket = _Ticket(client)
        with self._cond:
            self._enqueue_locked(ticket)
            try:
                while True:
                    self._start_locked()
                    self._dispatch_locked()
                    if ticket.worker is not None:
                        return "ok", ticket.worker
                    if self._live == 0 and self._failed_at is not None:
                        self._dequeue_locked(ticket)
                        return "error", None  # no worker can start now: do not make anyone wait
                    remaining = deadline - time.monotonic()
                    if remaining <= 0:
                        self._dequeue_locked(ticket)
                        return "busy", None
                    self._cond.wait(remaining)
            except BaseException:  # interrupted while waiting: give back what was taken
                self._dequeue_locked(ticket)
                if ticket.worker is not None:
                    self._idle.append(ticket.worker)
                    self._dispatch_locked()
                    self._cond.notify_all()
                raise

    # -- calls ---------------------------------------------------------------------------------

    def call(
        self,
        job: str,
        args: tuple[Any, ...],
        timeout: float = TIMEOUT_S,
        client: str | None = None,
    ) -> tuple[str, Any]:
        """Run ``job(*args)`` in a worker for ``client``: ``("ok", result)``,
        ``("timeout", None)``, ``("limit", None)`` (the client already has
        :attr:`client_limit` checks running or waiting), ``("busy", None)`` (no worker free
        in time) or ``("error", None)`` (no worker)."""
        with self._cond:
            if client is not None and self._pending.get(client, 0) >= self.client_limit:
                self.refused += 1
                return "limit", None
            self._pending[client] = self._pending.get(client, 0) + 1
        try:
            return self._run(job, args, timeout, client)
        finally:
            with self._cond:
                left = self._pending[client] - 1
                if left:
                    self._pending[client] = left
                else:
                    del self._pending[client]

    def _run(
        self, job: str, args: tuple[Any, ...], timeout: float, client: str | None
    ) -> tuple[str, Any]:
        status, worker = self._acquire(QUEUE_WAIT_S, client)
        if worker is None:
            return status, None
        try:
            worker.conn.send((job, args))
            if not worker.conn.poll(timeout):
                self._discard(worker)  # SIGKILL: the only way to stop a computation for sure
                return "timeout", None
            result = worker.conn.recv()
        except (EOFError, OSError, ValueError):
            self._discard(worker)
            return "error", None
        self._release(worker)
        return "ok", result

    def shutdown(self) -> None:
        """Kill every worker (a later :meth:`call` starts new ones)."""
        with self._cond:
            self._generation += 1
            self._live = 0
            self._failed_at = None
            idle, self._idle = self._idle, []
        for worker in idle:
            worker.kill()

    def wait_ready(self, timeout: float = STARTUP_TIMEOUT_S) -> bool:
        """Start the workers and wait until all are idle and ready (warm-up, tests)."""
        deadline = time.monotonic() + timeout
        with self._cond:
            self._start_locked()
            while len(self._idle) < self.size:
                if self._live < self.size and self._failed_at is not None:
                    return False
                remaining = deadline - time.monotonic()
                if remaining <= 0:
                    return False
                self._cond.wait(remaining)
            return True

    def pids(self) -> list[int]:
        """The process ids of the idle workers (for tests)."""
        with self._cond:
            return [w.process.pid for w in self._idle if w.process.pid is not None]


_payload_lock = threading.Lock()


def _catalogue_payload() -> dict[str, ac.Quantity]:
    with _payload_lock:  # derive() takes seconds: compute it once, not once per thread
        return ac.catalogue()


_POOL = CheckPool()


def pool() -> CheckPool:
    """The process-wide pool of check workers."""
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
