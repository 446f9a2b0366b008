"""A check worker process: load the catalogue, then run jobs from a pipe until it closes.

The jobs: ``check`` (read, compare, render: plain data only, it crosses a pipe),
``dh_table`` (a DH table of 1(a), :mod:`app.check.dh_job`), ``run_model`` (a student's τ run
as a model, :mod:`app.check.run_model_job`), ``simulate`` and
``panels_batch`` (:mod:`app.check.jobs`), and for
the tests of the pool ``spin`` (a comparison that never ends and ignores SIGTERM),
``sleep`` (a slow check that ends) and ``ping``.

A job is registered by its name in :data:`JOBS`: a function of plain, picklable arguments
that returns plain data (it crosses a pipe), or ``(status, spool.spooled(data))`` for a
large answer that the main process streams without holding it (:mod:`app.check.spool`).
The pool runs one by its name: ``pool().call(name, args, cpu_s, client)``.
"""

from __future__ import annotations

import os
import signal
import time
from collections.abc import Callable
from multiprocessing.connection import Connection
from typing import Any

import sympy as sp

from app.check import jobs, render, run_model_job, spool
from app.check.dh_job import job_dh_table
from models.answers import answer_check as ac
from models.answers import dh_table, notation, student_model
from models.answers.answer_check import conditions
from models.answers.notation import NotationError

#: Memory a worker may allocate beyond what it holds when it starts, in bytes.
WORKER_MEMORY_BYTES = 1 << 30


def own_values(own_texts: dict[str, str] | None) -> dict[str, Any]:
    """A sheet's own answers to the τ names (``{"H11": text, "G3": text}``), read as the
    answers to their quantities (``H[0,0]``, ``G[2]``); a name whose text cannot be read
    keeps its derived value."""
    out: dict[str, Any] = {}
    for name, text in (own_texts or {}).items():
        quantity = ac.name_quantity(str(name))
        if quantity is None or not isinstance(text, str):
            continue
        try:
            out[name] = ac.parse_answer(quantity, text)
        except NotationError:
            continue
    return out


def _invalid(exc: NotationError) -> dict[str, Any]:
    data = {key: str(value) for key, value in exc.data.items()}
    return {
        "status": "invalid",
        "error": {"kind": exc.kind, "data": data, "message": exc.message("en")},
    }


#: What reading or comparing an answer may raise: an answer the notation refuses, or one too
#: large to work out (memory, depth, a number beyond floats).
UNREADABLE = (NotationError, MemoryError, RecursionError, OverflowError)


def _refused(exc: BaseException) -> dict[str, Any]:
    """The worker's answer to an answer that could not be read or compared.

    Parameters
    ----------
    exc : one of :data:`UNREADABLE`.

    Returns
    -------
    dict
        ``status`` ``"invalid"``: the notation's error, or ``too_complex``.
    """
    if isinstance(exc, NotationError):
        return _invalid(exc)
    return {
        "status": "invalid",
        "error": {"kind": "too_complex", "data": {}, "message": type(exc).__name__},
    }


def _issues(issues: Any) -> list[dict[str, Any]]:
    out = []
    for issue in issues:
        try:
            out.append(render.render_issue(issue))
        except Exception:  # a hint that cannot be printed is still named
            out.append({"code": issue.code, "template": issue.code, "values": {}})
    return out


def job_check_whole(
    quantity: str, answer: Any, own: dict[str, Any] | None = None
) -> dict[str, Any]:
    """Read, check, render a whole matrix or vector: a grid of entries' verdicts."""
    try:
        result = ac.check_whole(quantity, answer, own or None)
    except UNREADABLE as exc:
        return _refused(exc)
    grid = []
    for row in result.grid:
        cells = []
        for e in row:
            extra: dict[str, Any] = {}
            if e.label is not None:
                extra["label"] = e.label.text
            if e.parts is not None:
                extra["parts"] = dict(e.parts)
            if e.result is None:
                assert e.error is not None
                cells.append({"quantity": e.quantity, **extra, **_invalid(e.error)})
                continue
            cells.append(
                {
                    "quantity": e.quantity,
                    **extra,
                    "status": "checked",
                    "verdict": e.result.verdict,
                    "issues": _issues(e.result.issues),
                    "echo": render.echo(e.expr),
                }
            )
        grid.append(cells)
    return {
        "status": "checked",
        "verdict": result.verdict,
        "exact": True,
        "issues": _issues(result.issues),
        "grid": grid,
        "consistent": result.consistent,
        "echo": {"latex": None, "mathml": None},
    }


def job_check_condition(entry: ac.Quantity, text: Any) -> dict[str, Any]:
    """A size (``2x4``) or a condition (``θ2 = 0 [π]``), read and compared."""
    try:
        if entry.kind == "shape":
            got, result = conditions.check_shape(entry, text)
            shown: Any = sp.Symbol(f"{got[0]} \\times {got[1]}")
        else:
            shown, result = conditions.check_set(entry, text)
    except UNREADABLE as exc:
        return _refused(exc)
    return {
        "status": "checked",
        "verdict": result.verdict,
        "exact": True,
        "issues": _issues(result.issues),
        "echo": render.echo(shown),
    }


def job_check(quantity: str, text: Any, own_texts: dict[str, Any] | None = None) -> dict[str, Any]:
    """Read, check, render one answer (a τ with a sheet's own H and G answers, if given;
    a matrix or vector whole, with the student's own factors)."""
    entry = ac.catalogue()[quantity]
    if entry.shape is not None:
        return job_check_whole(quantity, text, own_texts)
    if entry.kind in ("shape", "set"):
        return job_check_condition(entry, text)
    try:
        expr, result = ac.check_text(quantity, text, own_values(own_texts))
    except UNREADABLE as exc:
        return _refused(exc)
    return {
        "status": "checked",
        "verdict": result.verdict,
        "exact": result.exact,
        "issues": _issues(result.issues),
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
    run_model_job.JOB: run_model_job.job_run_model,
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
    student_model.warm_up()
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
            spool.send(conn, result)
        except (OSError, ValueError):
            return
