"""uvicorn for SCARA Lab: its configuration, a quiet start and a clean, bounded stop.

The server listens at once (the app's lifespan starts the warm-up in the background),
says it is running only once the warm-up is done, and stops on the first Ctrl-C or
SIGTERM within :data:`STOP_S`, whatever a thread is doing.
"""

from __future__ import annotations

import asyncio
import contextlib
import os
import signal
import socket
import sys
import time
from collections.abc import Iterator

import uvicorn
from fastapi import FastAPI

from app.server import readiness
from app.server.connections import (
    KEEP_ALIVE_S,
    GuardedH11Protocol,
    concurrency_limit,
    raise_open_files_limit,
)
from app.threads import start_daemon

__all__ = ["GRACEFUL_S", "STOP_S", "QuietServer", "uvicorn_config"]

#: Seconds a stop waits for open requests; a stop takes at most :data:`STOP_S` in all.
GRACEFUL_S = 2
STOP_S = 5.0


def stop_work() -> None:
    """At the first Ctrl-C or SIGTERM: answer every heavy job now (the worker pool closes,
    its workers are killed), and make sure the process is gone within :data:`STOP_S`,
    whatever a thread is doing (exit code 0: the stop was asked for)."""
    from app import check

    def watchdog() -> None:
        time.sleep(STOP_S - 0.5)
        print("SCARA Lab stopped (work still running was abandoned).", flush=True)
        sys.stderr.flush()
        os._exit(0)

    start_daemon(watchdog, "scara-stop-watchdog")
    start_daemon(check.pool().close, "scara-stop-pool")


class QuietServer(uvicorn.Server):
    """uvicorn's server, stopping cleanly on SIGINT/SIGTERM without re-raising them, and
    saying it is ready only once it listens *and* ``warm_up`` is done (``/api/health`` is
    200 from then on).

    It listens at once (the app's lifespan starts the warm-up in the background), so that a
    probe gets 503 "starting" rather than a refused connection, and a page opened early is
    served and built as soon as the derivation is there."""

    #: How often (s) the warm-up is looked at before the "running" line is printed.
    POLL_S = 0.02

    def __init__(
        self, config: uvicorn.Config, ready_message: str, warm_up: readiness.WarmUp
    ) -> None:
        super().__init__(config)
        self.ready_message = ready_message
        self.warm_up = warm_up
        self._announcer: asyncio.Task[None] | None = None
        self._capturing = False

    async def startup(self, sockets: list[socket.socket] | None = None) -> None:
        await super().startup(sockets)
        if self.started:
            self._announcer = asyncio.get_running_loop().create_task(self._announce())

    async def _announce(self) -> None:
        while not self.warm_up.ready:
            if self.should_exit:
                return
            await asyncio.sleep(self.POLL_S)
        print(self.ready_message, flush=True)

    @contextlib.contextmanager
    def capture_signals(self) -> Iterator[None]:
        if self._capturing:  # already (serve() holds them through its cleanup)
            yield
            return

        def handle(signum: int, _frame: object) -> None:
            if self.should_exit:
                self.force_exit = True
            else:
                stop_work()
            self.should_exit = True

        previous = {s: signal.signal(s, handle) for s in (signal.SIGINT, signal.SIGTERM)}
        self._capturing = True
        try:
            yield
        finally:
            self._capturing = False
            for s, h in previous.items():
                signal.signal(s, h)


def _has_sansio() -> bool:
    try:
        import uvicorn.protocols.websockets.websockets_sansio_impl  # noqa: F401
    except ImportError:
        return False
    return True


def uvicorn_config(api: FastAPI, host: str, port: int) -> uvicorn.Config:
    """The server's configuration: bounded connections, messages and stop.

    Parameters
    ----------
    api : FastAPI
        The application (the API, the page and its websocket's relay).
    host, port : str, int
        Where it listens.

    Returns
    -------
    uvicorn.Config
        Within the process's open files, keep-alive and websocket message size bounded.
    """
    concurrency = concurrency_limit(raise_open_files_limit())
    return uvicorn.Config(
        api,
        host=host,
        port=port,
        log_level="warning",
        lifespan="on",
        ws_max_size=1 << 20,  # the page's messages are small; 1 MiB is plenty
        ws="websockets-sansio" if _has_sansio() else "auto",
        # A stop waits this long for the open requests (the heavy ones were answered at
        # the signal: the worker pool closed), then closes the rest.
        timeout_graceful_shutdown=GRACEFUL_S,
        # No client holds the sockets (app/server/connections.py).
        http=GuardedH11Protocol,
        timeout_keep_alive=KEEP_ALIVE_S,
        limit_concurrency=concurrency,
        # asyncio accepts up to a backlog's worth of connections before any of them can be
        # refused: within the open files too.
        backlog=min(2048, concurrency // 2),
    )
