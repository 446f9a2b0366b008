"""Bounds on connections: no client can hold the server's sockets.

A process has a limit of open files (1,024 by default on many Linux machines), and each
connection is one (a tab is two in the main process: the browser's websocket and the relay's
to the GUI process). Without bounds, a script opening connections and never finishing its
headers (or never sending a request) keeps each one open forever, until no new tab, no page
and no ``/api/health`` can be accepted. So:

* a request's headers must be complete within :data:`HEADER_TIMEOUT_S` of the connection
  (or of the previous response): past that the connection is closed;
* a connection idle between requests is closed after :data:`KEEP_ALIVE_S` (uvicorn's
  keep-alive timeout);
* one client address holds at most :data:`PER_ADDRESS` connections; one more is closed
  at once (a student's machine with many tabs uses a few each);
* all together, :func:`concurrency_limit` requests and connections (uvicorn answers 503
  beyond), sized from the open-files limit so that a full server refuses, never fails.
"""

from __future__ import annotations

import asyncio
import sys
import threading
import weakref
from typing import Any

from uvicorn.protocols.http.h11_impl import H11Protocol

#: Seconds for a request's headers to arrive whole.
HEADER_TIMEOUT_S = 10.0
#: Seconds a connection may stay idle between requests.
KEEP_ALIVE_S = 5
#: Most connections open at once from one client address.
PER_ADDRESS = 256
#: Open files kept for what is not a client connection (pipes, workers, viser's ports).
RESERVED_FILES = 256


def raise_open_files_limit() -> int:
    """Raise this process's limit of open files to the hard limit; return the limit."""
    try:
        import resource

        soft, hard = resource.getrlimit(resource.RLIMIT_NOFILE)
        if hard == resource.RLIM_INFINITY or hard > soft:
            target = hard if hard != resource.RLIM_INFINITY else max(soft, 65536)
            resource.setrlimit(resource.RLIMIT_NOFILE, (target, hard))
            soft = target
        return int(soft)
    except (ImportError, ValueError, OSError):
        return 1024


def concurrency_limit(open_files: int) -> int:
    """Return how many connections and requests may be open at once.

    Parameters
    ----------
    open_files : int
        The process's limit of open files.

    Returns
    -------
    int
        A bound within ``open_files``: a tab holds two files (its websocket and viser's).
    """
    return max(64, (open_files - RESERVED_FILES) // 2)


class AddressLimit:
    """The open connections of each client address (transports, forgotten once closed)."""

    def __init__(self, per_address: int = PER_ADDRESS) -> None:
        self.per_address = per_address
        self._open: dict[str, weakref.WeakSet[Any]] = {}
        self._lock = threading.Lock()
        self.refused = 0

    def admit(self, address: str, transport: asyncio.BaseTransport) -> bool:
        with self._lock:
            live = self._open.setdefault(address, weakref.WeakSet())
            for t in [t for t in live if t.is_closing()]:
                live.discard(t)
            if len(live) >= self.per_address:
                self.refused += 1
                first, admitted = self.refused == 1, False
            else:
                live.add(transport)
                first, admitted = False, True
        if first:
            print(
                f"scara-lab: refused a connection from {address}: {self.per_address} are open "
                "from that address (further ones are counted)",
                file=sys.stderr,
                flush=True,
            )
        return admitted


LIMIT = AddressLimit()


class GuardedH11Protocol(H11Protocol):
    """uvicorn's HTTP/1.1 protocol with a header timeout and a per-address limit."""

    _header_timer: asyncio.TimerHandle | None = None
    _timed_cycle: Any = None

    def connection_made(self, transport: asyncio.Transport) -> None:  # type: ignore[override]
        super().connection_made(transport)
        address = self.client[0] if self.client else ""
        if not LIMIT.admit(address, transport):
            # A refused connection must not count against uvicorn's concurrency limit while
            # it closes: with a burst of them, honest requests would get uvicorn's 503.
            self.connections.discard(self)
            transport.abort()
            return
        self._start_header_timer()

    def _start_header_timer(self) -> None:
        self._cancel_header_timer()
        self._timed_cycle = self.cycle
        self._header_timer = self.loop.call_later(HEADER_TIMEOUT_S, self._headers_too_slow)

    def _cancel_header_timer(self) -> None:
        if self._header_timer is not None:
            self._header_timer.cancel()
            self._header_timer = None

    def _headers_too_slow(self) -> None:
        self._header_timer = None
        if self.cycle is self._timed_cycle and not self.transport.is_closing():
            self.transport.close()

    def data_received(self, data: bytes) -> None:
        super().data_received(data)
        if self.cycle is not self._timed_cycle:  # a request's headers arrived whole
            self._cancel_header_timer()

    def handle_websocket_upgrade(self, event: Any) -> None:
        self._cancel_header_timer()  # the websocket protocol takes the connection over
        super().handle_websocket_upgrade(event)

    def on_response_complete(self) -> None:
        super().on_response_complete()
        if not self.transport.is_closing():
            self._start_header_timer()  # the next request's headers, in time too

    def connection_lost(self, exc: Exception | None) -> None:
        self._cancel_header_timer()
        super().connection_lost(exc)
