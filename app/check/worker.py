"""A check worker process: load the catalogue, then run jobs from a pipe until it closes.

The jobs: ``check`` (read, compare, render: plain data only, it crosses a pipe),
``dh_table`` (a DH table of 1(a), :mod:`app.check.dh_job`), ``simulate`` and
``panels_batch`` (:mod:`app.check.jobs`), and for
the tests of the pool ``spin`` (a comparison that never ends and ignores SIGTERM),
``sleep`` (a slow check that ends) and ``ping``.
"""

from __future__ import annotations

import os
import signal
import time
from collections.abc import Callable
from multiprocessing.connection import Connection
from typing import Any

from app.check import jobs, render
from app.check.dh_job import job_dh_table
from models.answers import answer_check as ac
from models.answers import dh_table, notation
from models.answers.notation import NotationError

#: Memory a worker may allocate beyond what it holds when it starts, in bytes.
WORKER_MEMORY_BYTES = 1 << 30


def job_check(quantity: str, text: str) -> dict[str, Any]:
    """Read, check, render one answer."""
    try:
        expr, result = ac.check_text(quantity, text)
    except NotationError as exc:
        data = {key: str(value) for key, value in exc.data.items()}
        return {
            "status": "invalid",
            "error": {"kind": exc.kind, "data": data, "message": exc.message("en")},
        }
    except (MemoryError, RecursionError, OverflowError) as exc:
        return {
            "status": "invalid",
            "error": {"kind": "too_complex", "data": {}, "message": type(exc).__name__},
        }
    issues = []
    for issue in result.issues:
        try:
            issues.append(render.render_issue(issue))
        except Exception:  # a hint that cannot be printed is still named
            issues.append({"code": issue.code, "template": issue.code, "values": {}})
    return {
        "status": "checked",
        "verdict": result.verdict,
        "exact": result.exact,
        "issues": issues,
        "echo": render.echo(_as_written(quantity, text, expr)),
    }


def _as_written(quantity: str, text: str, expr: Any) -> Any:
    """The answer to show: with the course's names kept (H₁₁, C₁,₁₂…) where it used them."""
    if not ac.catalogue()[quantity].names:
        return expr
    try:
        return notation.read(text, ac.course_name_symbols()).value
    except NotationError:  # pragma: no cover - it was read once already
        return expr


def job_spin(*_args: Any) -> dict[str, Any]:
    """A comparison that never ends (for the tests of the time limit): busy, ignores signals."""
    signal.signal(signal.SIGTERM, signal.SIG_IGN)
    x = 0
    while True:
        x = (x + 1) % 1_000_003


def job_sleep(seconds: float = 0.5, *_args: Any) -> dict[str, Any]:
    """A slow check that ends (for the tests of fairness): sleeps, then answers."""
    time.sleep(min(float(seconds), 5.0))
    return {"status": "slept", "pid": os.getpid()}


def job_ping(*_args: Any) -> dict[str, Any]:
    return {"status": "pong", "pid": os.getpid()}


#: The job :func:`app.check.answer.check_answer` runs (tests swap in ``"spin"``, a job that never
#: ends).
CHECK_JOB = "check"

JOBS: dict[str, Callable[..., Any]] = {
    CHECK_JOB: job_check,
    "dh_table": job_dh_table,
    "simulate": jobs.job_simulate,
    "panels_batch": jobs.job_panels_batch,
    "spin": job_spin,
    "sleep": job_sleep,
    "ping": job_ping,
}


def _limit_memory() -> None:
    try:
        import resource

        with open("/proc/self/statm") as f:
            pages = int(f.read().split()[0])
        current = pages * os.sysconf("SC_PAGE_SIZE")
        _soft, hard = resource.getrlimit(resource.RLIMIT_AS)
        limit = current + WORKER_MEMORY_BYTES
        if hard != resource.RLIM_INFINITY:
            limit = min(limit, hard)
        resource.setrlimit(resource.RLIMIT_AS, (limit, hard))
    except (ImportError, OSError, ValueError):  # not Linux: the time limit still holds
        pass


def worker_main(conn: Connection, catalogue: dict[str, ac.Quantity]) -> None:
    """A worker: load the catalogue, say "ready", then run jobs until the pipe closes."""
    signal.signal(signal.SIGINT, signal.SIG_IGN)  # Ctrl-C is the server's business
    ac.install(catalogue)  # derived once, in the server
    dh_table.warm_up()
    _limit_memory()
    conn.send("ready")
    while True:
        try:
            job, args = conn.recv()
        except (EOFError, OSError):
            return
        try:
            result = JOBS[job](*args)
        except MemoryError:
            result = {
                "status": "invalid",
                "error": {"kind": "too_complex", "data": {}, "message": "memory"},
            }
        except Exception as exc:
            result = {
                "status": "error",
                "error": {"kind": "internal", "data": {}, "message": type(exc).__name__},
            }
        try:
            conn.send(result)
        except (OSError, ValueError):
            return
