"""Fair shares of the workers: a queue per client, served in turn, with bounds.

Each job names its *client*: a student (the client's address), or the instructor (the
private link's cookie):

* a client has at most ``client_limit`` jobs running or waiting, whatever their kind and
  however many tabs it has open; one more is refused ("limit") at once, never queued;
* at most ``queue_limit`` jobs wait in all; beyond, "busy" at once;
* a free worker goes to the clients in turn (round robin over the clients that wait), not
  to whoever asked first, so a client waits for at most one job per other client ahead of
  it, each bounded by its limit.

:class:`FairQueue` holds no lock: the pool calls it under its own.
"""

from __future__ import annotations

import threading
from collections import deque
from collections.abc import Callable
from typing import Any

from app.check.process import Outcome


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


class FairQueue:
    """The jobs waiting, per client, and the jobs each client has running or waiting."""

    def __init__(self, client_limit: int, queue_limit: int) -> None:
        self.client_limit = client_limit
        self.queue_limit = queue_limit
        self._pending: dict[str | None, int] = {}  # jobs running or waiting, per client
        self._queues: dict[str | None, deque[Ticket]] = {}  # waiting jobs, per client
        self._turns: deque[str | None] = deque()  # clients that wait, in turn order
        self.waiting = 0
        self.refused = 0  # jobs answered "limit" (a client over its share)
        self.overflowed = 0  # jobs answered "busy" at once (the queue full)

    def __bool__(self) -> bool:
        return bool(self._queues)

    @property
    def clients(self) -> int:
        """Clients with jobs running or waiting."""
        return len(self._pending)

    def refusal(self, client: str | None) -> str | None:
        """ "limit" or "busy" if a job of ``client`` cannot be queued now (counted), else
        None. Calls without a client (``None``: scripts in the same process) have no limit
        and take their turn as one client."""
        if client is not None and self._pending.get(client, 0) >= self.client_limit:
            self.refused += 1
            return "limit"
        if self.waiting >= self.queue_limit:
            self.overflowed += 1
            return "busy"
        return None

    def push(self, ticket: Ticket) -> None:
        client = ticket.client
        self._pending[client] = self._pending.get(client, 0) + 1
        queue = self._queues.get(client)
        if queue is None:
            queue = self._queues[client] = deque()
            self._turns.append(client)
        queue.append(ticket)
        self.waiting += 1

    def pop(self) -> Ticket | None:
        """The next client's next job (it stays pending until :meth:`done`)."""
        if not self._turns:
            return None
        client = self._turns.popleft()
        queue = self._queues[client]
        ticket = queue.popleft()
        if queue:
            self._turns.append(client)  # its next job waits for its next turn
        else:
            del self._queues[client]
        self.waiting -= 1
        return ticket

    def done(self, ticket: Ticket) -> None:
        """``ticket`` is answered: its client's share is given back."""
        left = self._pending.get(ticket.client, 1) - 1
        if left > 0:
            self._pending[ticket.client] = left
        else:
            self._pending.pop(ticket.client, None)

    def withdraw(self, ticket: Ticket) -> bool:
        """Take a waiting ticket out of its queue (False if a runner has it already)."""
        queue = self._queues.get(ticket.client)
        if queue is None or ticket not in queue:
            return False
        queue.remove(ticket)
        self.waiting -= 1
        if not queue:
            del self._queues[ticket.client]
            self._turns.remove(ticket.client)
        return True

    def withdraw_all(self, due: float = float("inf")) -> list[Ticket]:
        """Take out every waiting ticket whose deadline is ``due`` or earlier (all, by
        default); returns them."""
        out = [t for q in self._queues.values() for t in q if t.deadline <= due]
        for t in out:
            self.withdraw(t)
        return out
