"""The GUI in a process of its own: viser, every tab's session and the classroom.

One Python process runs Python on one core at a time (the GIL). With a class of 200, the
relay's socket reads and writes, viser's serialising of every tab's frames and the
follow-me broadcast all waited for each other in one process, at one full core. So
:func:`app.server.serve.serve` runs the GUI here, in a child process, and keeps the public
address, the websocket relay and the JSON API in the main process: two cores.

The two talk over one :func:`multiprocessing.Pipe`:

* the child says ``("port", n)`` once viser listens on its private loopback port, and
  ``("ready",)`` once the panels' derivation and the list of checkable results are warm;
* "check my answer" in a tab is sent to the main process, ``("check", id, request)`` (a
  :class:`~app.check.request.AnswerToCheck`), and
  answered ``("checked", id, outcome)``: one pool of worker processes, with one fair
  share per student, serves the GUI and the API alike. Neither side waits for it in a
  thread: the tab's callback returns at once (:meth:`RemoteChecker.submit`) and the main
  process submits it to the pool, which answers through the pipe when it is done;
* ``("stop",)`` (or the pipe closing: the main process is gone) stops the child.

If the child dies, :class:`GuiProcess` starts a new one, always (with a back-off when it
keeps dying); the open pages reconnect by themselves and restore their state from their
address (:mod:`app.values.address`). Meanwhile :meth:`GuiProcess.problem` says why no tab
can connect, and ``/api/health`` answers 503 with it.

The classroom's secrets (the key, the link's token, the relay's secret) reach the child
through the pipe, never its command line.
"""

from __future__ import annotations

import contextlib
import io
import itertools
import multiprocessing
import os
import signal
import sys
import threading
import time
from collections.abc import Callable
from concurrent.futures import Future, ThreadPoolExecutor
from dataclasses import dataclass
from multiprocessing.connection import Connection
from typing import Any

from app.check import AnswerToCheck, Checker
from app.threads import start_daemon
from content import LANGUAGES
from models.answers import answer_check as ac

#: Longest wait for a new GUI process to listen, in seconds.
START_TIMEOUT_S = 120.0
#: A GUI process that dies is restarted at once this many times a minute; after that, each
#: restart waits twice as long as the one before (1, 2, 4… s), at most :data:`MAX_BACKOFF_S`.
RESTARTS_PER_MINUTE = 5
MAX_BACKOFF_S = 30.0
#: Longest a tab waits for the main process's answer to a check, in seconds (the checker
#: itself answers "busy" after 15 s in the queue and "timeout" after 1 s of CPU).
CHECK_REPLY_TIMEOUT_S = 30.0


@dataclass(frozen=True)
class GuiConfig:
    """What the GUI process is started with (sent through the pipe, pickled)."""

    relay_secret: str
    #: The classroom's key and the private link's token (None: no classroom).
    classroom_key: str | None = None
    classroom_token: str = ""


# ---- the child ---------------------------------------------------------------------------------
class RemoteChecker:
    """``check_answer`` for the GUI process: each check is asked of the main process."""

    def __init__(self, conn: Connection, send_lock: threading.Lock) -> None:
        self.conn = conn
        self.send_lock = send_lock
        self.ids = itertools.count()
        self.waiting: dict[int, Future[Any]] = {}
        self.lock = threading.Lock()

    def submit(self, request: AnswerToCheck, on_done: Callable[[dict[str, Any]], None]) -> None:
        """Ask without waiting: ``on_done(result)`` is called from the pipe's thread (or
        "busy" after :data:`CHECK_REPLY_TIMEOUT_S`). An unknown quantity's ValueError is
        shown as an error."""
        job, future = self._new_job()

        def answered(f: Future[Any]) -> None:
            timer.cancel()
            with self.lock:
                self.waiting.pop(job, None)
            kind, value = f.result()
            if kind == "ok":
                on_done(value)
            else:
                on_done(_not_checked("error" if kind != "timeout" else "busy", request.lang))

        def expire() -> None:
            if not future.done():
                future.set_result(("timeout", None))

        timer = threading.Timer(CHECK_REPLY_TIMEOUT_S, expire)
        timer.daemon = True
        future.add_done_callback(answered)
        try:
            self._send(job, request)
        except (OSError, ValueError):
            future.set_result(("timeout", None))
            return
        timer.start()

    def __call__(self, *args: Any, **kwargs: Any) -> dict[str, Any]:
        """Check and wait: called as :func:`app.check.check_answer` is, with the fields of a
        :class:`~app.check.request.AnswerToCheck`."""
        request = AnswerToCheck(*args, **kwargs)
        job, future = self._new_job()
        try:
            self._send(job, request)
            kind, value = future.result(timeout=CHECK_REPLY_TIMEOUT_S)
        except (TimeoutError, OSError, ValueError):  # no answer: the tab says "busy, retry"
            return _not_checked("busy", request.lang)
        finally:
            with self.lock:
                self.waiting.pop(job, None)
        if kind == "value_error":
            raise ValueError(value)
        if kind == "error":
            raise RuntimeError(value)
        result: dict[str, Any] = value
        return result

    def _new_job(self) -> tuple[int, Future[Any]]:
        """A new job's number, and the future its answer will settle."""
        future: Future[Any] = Future()
        with self.lock:
            job = next(self.ids)
            self.waiting[job] = future
        return job, future

    def _send(self, job: int, request: AnswerToCheck) -> None:
        with self.send_lock:
            self.conn.send(("check", job, request))

    def answered(self, job: int, outcome: tuple[str, Any]) -> None:
        with self.lock:
            future = self.waiting.get(job)
        if future is not None and not future.done():
            future.set_result(outcome)


def _not_checked(status: str, lang: str) -> dict[str, Any]:
    from app.check import TIMEOUT_S
    from app.check.texts import status_message

    return {
        "status": status,
        "verdict": None,
        "message": status_message(status, lang, TIMEOUT_S),
        "hints": [],
        "echo": {},
    }


def child_main(conn: Connection, config: GuiConfig) -> None:
    """Run the GUI process (viser and the sessions) on ``conn`` until told to stop or orphaned."""
    # Ctrl-C in the terminal reaches the whole process group: the main process decides.
    # So does a service manager's SIGTERM; the main process stops this one through the pipe
    # (and if the main process is killed, the pipe closes and this one stops too).
    signal.signal(signal.SIGINT, signal.SIG_IGN)
    signal.signal(signal.SIGTERM, signal.SIG_IGN)
    from app.check import quantities
    from app.classroom import Classroom
    from app.gui.tabs import install
    from app.server.memory import return_freed_memory_on_disconnect
    from app.server.readiness import warm_panels
    from app.server.relay import disable_share_tunnel
    from app.server.viser_server import start_viser

    room = (
        Classroom(config.classroom_key, token=config.classroom_token)
        if config.classroom_key is not None
        else None
    )
    send_lock = threading.Lock()
    checker = RemoteChecker(conn, send_lock)
    server = start_viser()
    disable_share_tunnel(server)
    install(server, room, relay_secret=config.relay_secret, checker=checker)
    return_freed_memory_on_disconnect(server, freeze_open_tabs=True)
    with send_lock:
        conn.send(("port", server.get_port()))
    warm_panels()
    try:
        while True:
            message = conn.recv()
            if message[0] == "checked":
                checker.answered(message[1], message[2])
            elif message[0] == "catalogue":
                # Derived once, by the main process (seconds of sympy on the cores the
                # main process derives it on): the questions' lists only read it.
                ac.install(message[1])
                for lang in LANGUAGES:
                    quantities(lang)
                with send_lock:
                    conn.send(("ready",))
            elif message[0] == "stop":
                break
    except (EOFError, OSError):
        pass  # the main process is gone
    finally:
        if room is not None:
            room.stop()
        with contextlib.redirect_stdout(io.StringIO()), contextlib.suppress(Exception):
            server.stop()
    os._exit(0)  # viser's and the pool's threads must not hold the exit


# ---- the main process's side ---------------------------------------------------------------------
def backoff(deaths_in_a_minute: int) -> float:
    """Return the wait (s) before the next restart after ``deaths_in_a_minute`` deaths."""
    over = deaths_in_a_minute - RESTARTS_PER_MINUTE
    return 0.0 if over <= 0 else min(MAX_BACKOFF_S, 2.0 ** (over - 1))


class GuiProcess:
    """Starts the GUI process, answers its checks, restarts it if it dies."""

    def __init__(self, config: GuiConfig, checker: Checker | None = None) -> None:
        self.config = config
        self._checker = checker
        self._ctx = multiprocessing.get_context("spawn")
        self._lock = threading.Lock()
        self._port = 0
        self._ready = threading.Event()
        self._listening = threading.Event()
        self._stopping = False
        self._process: Any = None
        self._conn: Connection | None = None
        self._send_lock = threading.Lock()
        #: Only for a checker given in tests; the app's checks go to the pool without a thread.
        self._checks = ThreadPoolExecutor(max_workers=4, thread_name_prefix="scara-gui-check")
        self._restarts: list[float] = []
        self.restarts = 0
        self._wake = threading.Event()  # a stop during a back-off
        self._down_since: float | None = None
        self._retry_at: float | None = None

    @property
    def port(self) -> int:
        """viser's private port in the current GUI process (0 while none listens)."""
        return self._port

    @property
    def pid(self) -> int | None:
        return self._process.pid if self._process is not None else None

    def start(self) -> None:
        """Start the GUI process and wait until viser listens (RuntimeError if it cannot)."""
        self._spawn()
        if not self._listening.wait(START_TIMEOUT_S):
            raise RuntimeError("the GUI process did not start")

    def wait_ready(self, timeout: float | None = None) -> bool:
        """Wait until the GUI process's panels are warm (the server's warm-up waits)."""
        return self._ready.wait(timeout)

    def problem(self) -> str | None:
        """Why tabs cannot connect now (the GUI process is down or starting), else None."""
        if self._port and self._ready.is_set():
            return None
        retry_at = self._retry_at
        if retry_at is not None:
            left = max(0.0, retry_at - time.monotonic())
            return (
                f"the GUI process stopped {len(self._restarts)} times in a minute; "
                f"restarting it in {left:.0f} s"
            )
        if self._down_since is not None:
            return "the GUI process stopped; restarting it"
        return "the GUI process is starting"

    def stop(self) -> None:
        self._stopping = True
        self._wake.set()
        conn, process = self._conn, self._process
        if conn is not None:
            with self._send_lock, contextlib.suppress(OSError, ValueError):
                conn.send(("stop",))
        if process is not None:
            process.join(2.0)
            if process.is_alive():
                process.kill()
                process.join(2.0)
        self._checks.shutdown(wait=False, cancel_futures=True)

    def _spawn(self) -> None:
        parent, child = self._ctx.Pipe()
        process = self._ctx.Process(
            target=child_main, args=(child, self.config), name="scara-lab-gui", daemon=True
        )
        self._ready.clear()
        self._listening.clear()
        self._port = 0
        process.start()
        child.close()
        with self._lock:
            self._conn, self._process = parent, process
        start_daemon(self._serve, "scara-gui-pipe", parent, process)

    def _send_catalogue(self, conn: Connection) -> None:
        """Send the checker's catalogue (derived once, here) to the GUI process, which says
        "ready" once it has it."""
        while not self._stopping:
            try:
                entries = dict(ac.catalogue())  # waits for the warm-up's derivation if it runs
            except Exception:  # the warm-up reports it and tries again: so does this
                time.sleep(5.0)
                continue
            with self._send_lock, contextlib.suppress(OSError, ValueError):
                conn.send(("catalogue", entries))  # a GUI process gone: its successor gets one
            return

    def _serve(self, conn: Connection, process: Any) -> None:
        start_daemon(self._send_catalogue, "scara-gui-catalogue", conn)
        try:
            while True:
                message = conn.recv()
                if message[0] == "port":
                    self._port = int(message[1])
                    self._listening.set()
                elif message[0] == "ready":
                    self._ready.set()
                    self._down_since = None
                elif message[0] == "check":
                    self._submit(conn, message[1], message[2])
        except (EOFError, OSError):
            pass
        self._port = 0
        self._ready.clear()
        self._down_since = time.monotonic()
        process.join(5.0)
        if self._stopping:
            return
        now = time.monotonic()
        self._restarts = [t for t in self._restarts if now - t < 60.0] + [now]
        delay = backoff(len(self._restarts))
        print(
            f"scara-lab: the GUI process stopped (exit code {process.exitcode}); "
            + (f"starting a new one in {delay:g} s" if delay else "starting a new one")
            + " (open pages reconnect and keep their state)",
            file=sys.stderr,
            flush=True,
        )
        if delay:
            self._retry_at = now + delay
            self._wake.wait(delay)
            self._retry_at = None
            if self._stopping:
                return
        self.restarts += 1
        self._spawn()

    def _submit(self, conn: Connection, job: int, request: AnswerToCheck) -> None:
        """A tab's check: to the worker pool without waiting (the pool's share is the
        student's), or to the given checker in a thread (tests)."""
        if self._checker is not None:
            self._checks.submit(self._check, conn, job, request)
            return
        from app.check import submit_check

        def reply(outcome: tuple[str, Any]) -> None:
            with self._send_lock, contextlib.suppress(OSError, ValueError):
                conn.send(("checked", job, outcome))

        try:
            submit_check(request, lambda result: reply(("ok", result)))
        except ValueError as exc:
            reply(("value_error", str(exc)))
        except Exception as exc:  # the tab shows an error; the server stays up
            reply(("error", f"{type(exc).__name__}: {exc}"))

    def _check(self, conn: Connection, job: int, request: AnswerToCheck) -> None:
        if self._checker is None:
            from app.check import check_answer

            self._checker = check_answer
        outcome: tuple[str, Any]
        try:
            outcome = ("ok", request.ask(self._checker))
        except ValueError as exc:
            outcome = ("value_error", str(exc))
        except Exception as exc:  # the tab shows an error; the server stays up
            outcome = ("error", f"{type(exc).__name__}: {exc}")
        with self._send_lock, contextlib.suppress(OSError, ValueError):
            conn.send(("checked", job, outcome))
