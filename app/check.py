""" "Check my answer": a student's formula against one result of the exercise, time-bounded.

:func:`check_answer` is what ``POST /api/check`` calls. The text is parsed by the
safe reader of :mod:`models.notation` (never ``eval``, ``sympify`` or
``parse_expr``) and compared by :mod:`models.answer_check`, **in a worker
process**: reading and comparing a formula can take arbitrarily long
(``expand`` of a large power, ``simplify``…) and a thread cannot be stopped, so
each check runs in one of :data:`POOL_SIZE` worker processes, started from a
``multiprocessing`` *forkserver* (safe in a multi-threaded server, unlike a bare
fork). The parent waits :data:`TIMEOUT_S` for the answer; past that, the worker
is killed (SIGKILL), a fresh one is started in the background, and the student
gets the timeout message. Workers also run under a memory limit.

Everything the worker returns is rendered there too (MathML of the parsed
expression, of the terms of the hints), so slow printing is bounded as well.
Texts come from ``content/check_hints.toml``; every string of the response that
derives from the student's text is HTML-escaped.
"""

from __future__ import annotations

import html
import multiprocessing
import os
import signal
import string
import sys
import threading
import time
import tomllib
from functools import lru_cache
from importlib import resources
from multiprocessing.connection import Connection
from typing import Any

import sympy as sp

from app import typeset
from app.i18n import LANGUAGES
from models import answer_check as ac
from models import notation
from models import symbols as s

#: Longest answer accepted, in characters.
MAX_LENGTH = notation.MAX_LENGTH
#: Time limit of one check (parse, compare, typeset), in seconds, enforced by killing the worker.
TIMEOUT_S = 1.0
#: Number of worker processes: two per core, at most 4 (quick checks still run while slow
#: ones use up their second).
POOL_SIZE = max(2, min(4, 2 * (os.cpu_count() or 1)))
#: Longest wait for a free worker before answering "busy", in seconds.
QUEUE_WAIT_S = 15.0
#: Longest wait for a new worker to be ready, in seconds.
STARTUP_TIMEOUT_S = 120.0
#: Memory a worker may allocate beyond what it holds when it starts, in bytes.
WORKER_MEMORY_BYTES = 1 << 30
#: The worker job :func:`check_answer` runs (tests swap in ``"spin"``, a job that never ends).
CHECK_JOB = "check"


# --------------------------------------------------------------------------------------------
# Texts


@lru_cache(maxsize=1)
def hint_texts() -> dict[str, Any]:
    """``content/check_hints.toml``: the texts of statuses, hints and errors, fr and en."""
    text = resources.files("content").joinpath("check_hints.toml").read_text("utf-8")
    return tomllib.loads(text)


def _template(section: str, key: str, lang: str) -> str:
    return str(hint_texts()[section][key][lang])


def _fill(template: str, values: dict[str, list[dict[str, str]]], lang: str) -> dict[str, str]:
    """``{"text", "html"}`` of a trusted template filled with rendered values.

    Each value is a list of items ``{"text", "mathml"}``; ``text`` items are escaped
    here, the MathML comes from sympy's printer.
    """
    sep = {
        "configurations": _template("join", "or", lang),
    }
    text_parts: list[str] = []
    html_parts: list[str] = []
    for literal, name, _spec, _conv in string.Formatter().parse(template):
        # The template is trusted (only &, <, > escaped); values are escaped fully.
        text_parts.append(html.escape(literal, quote=False))
        html_parts.append(html.escape(literal, quote=False))
        if name is None:
            continue
        items = values.get(name, [])
        joiner = html.escape(sep.get(name, _template("join", "list", lang)), quote=False)
        text_parts.append(joiner.join(html.escape(i["text"], quote=True) for i in items))
        html_parts.append(
            joiner.join(i.get("mathml") or html.escape(i["text"], quote=True) for i in items)
        )
    return {"text": "".join(text_parts), "html": "".join(html_parts)}


def _detail(detail: str, lang: str) -> str:
    """The parser's explanation (English) in ``lang`` when ``[detail]`` has it."""
    if lang == "en":
        return detail
    table = hint_texts().get("detail", {}).get(lang, {})
    if detail in table:
        return str(table[detail])
    for prefix, translated in hint_texts().get("detail_prefix", {}).get(lang, {}).items():
        if detail.startswith(prefix):
            return str(translated) + detail[len(prefix) :]
    return detail


def _plain_value(value: object) -> list[dict[str, str]]:
    return [{"text": str(value)}]


# --------------------------------------------------------------------------------------------
# Rendering, in the worker


def _plain_names() -> dict[sp.Basic, sp.Symbol]:
    names: dict[sp.Basic, sp.Symbol] = {}
    for i, (x, v, a) in enumerate(zip(s.q, s.qd, s.qdd, strict=True)):
        if i == 2:
            names.update({x: sp.Symbol("d3"), v: sp.Symbol("ḋ3"), a: sp.Symbol("d̈3")})
        else:
            k = i + 1
            names.update({x: sp.Symbol(f"θ{k}"), v: sp.Symbol(f"θ̇{k}"), a: sp.Symbol(f"θ̈{k}")})
    for name, sym in s.PARAMETERS.items():
        names[sym] = sp.Symbol(name)
    for digits in ("1", "2", "4", "12", "14", "24", "124"):
        for letter in "cs":
            names[sp.Symbol(f"{letter}_{{{digits}}}", real=True)] = sp.Symbol(f"{letter}{digits}")
    return names


_PLAIN = _plain_names()


def plain(expr: Any) -> str:
    """An expression in the course's plain notation, for text (``a2*c12*θ̇1``)."""
    shown = notation.course_shorthand(expr)
    if hasattr(shown, "xreplace"):
        shown = shown.xreplace(_PLAIN)
    return sp.sstr(shown).replace("**", "^")


def _item(expr: Any) -> dict[str, str]:
    """One formula, rendered: plain text, LaTeX and inline MathML."""
    tex = typeset.latex(expr)
    return {"text": plain(expr), "latex": tex, "mathml": typeset.mathml(tex, display=False)}


def _condition(conditions: list[tuple[sp.Symbol, sp.Expr]]) -> dict[str, str]:
    text = ", ".join(f"{plain(x)} = {plain(v)}" for x, v in conditions)
    tex = r",\ ".join(f"{typeset.latex(x)} = {typeset.latex(v)}" for x, v in conditions)
    return {"text": text, "latex": tex, "mathml": typeset.mathml(tex, display=False)}


def _render_issue(issue: ac.Issue) -> dict[str, Any]:
    values: dict[str, list[dict[str, str]]] = {}
    for key, value in issue.data.items():
        if key == "configurations":
            values[key] = [_condition(c) for c in value]
        elif key == "count":
            values[key] = _plain_value(value)
        elif isinstance(value, (list, tuple)):
            values[key] = [_item(v) for v in value]
        else:
            values[key] = [_item(value)]
    code = issue.code
    if code == "wrong_variable" and "term" in issue.data:
        code = "wrong_variable_term"
    return {"code": issue.code, "template": code, "values": values}


# Messages of models.notation (and models.answer_check) by how they begin, for [error.*];
# then the variable part shown as {detail}: "after" the first ": ", "paren" the last
# parenthesis, "rest" what follows the prefix, "all" the whole message.
_ERROR_KINDS: tuple[tuple[str, str, str], ...] = (
    ("too long", "too_long", "all"),
    ("expected text", "invalid", "all"),
    ("empty formula", "empty", "all"),
    ("unexpected character ", "bad_character", "rest"),
    ("too many parentheses", "too_deep", "paren"),
    ("formula nested too deeply", "too_deep", "paren"),
    ("powers nested too deeply", "too_deep", "after"),
    ("formula too large", "too_large", "paren"),
    ("cannot read the formula", "syntax", "after"),
    ("unknown name ", "unknown_name", "rest"),
    ("not allowed in a formula", "not_allowed", "after"),
    ("operator not allowed", "not_allowed", "after"),
    ("comments", "not_allowed", "all"),
    ("number too large", "number_too_large", "all"),
    ("exponents must be", "exponent", "all"),
    ("exponent too large", "exponent", "after"),
    ("division by zero", "division_by_zero", "all"),
    ("not a real number", "complex", "all"),
    ("expected a single expression", "vector", "all"),
    ("a vector", "vector", "all"),
    ("two vectors", "vector", "all"),
    ("cannot divide by a vector", "vector", "all"),
)


def classify_error(message: str) -> tuple[str, str]:
    """``(kind, detail)`` of a parser message: a key of ``[error.*]`` and the variable part."""
    if "() takes exactly one argument" in message or "() of a vector" in message:
        return ("arguments" if "argument" in message else "vector"), message
    for prefix, kind, part in _ERROR_KINDS:
        if not message.startswith(prefix):
            continue
        detail = message
        if part == "rest":
            detail = message[len(prefix) :]
        elif part == "after" and ": " in message:
            detail = message.split(": ", 1)[1]
        elif part == "paren" and message.endswith(")") and "(" in message:
            detail = message[message.rindex("(") + 1 : -1]
        return kind, detail
    return "invalid", message


_CATALOGUE: dict[str, ac.Quantity] = {}


def _job_check(quantity: str, text: str) -> dict[str, Any]:
    """The worker's job: parse, check, render. Plain data only (it crosses a pipe)."""
    try:
        expr, result = ac.check_text(_CATALOGUE.get(quantity) or quantity, text)
    except notation.NotationError as exc:
        kind, detail = classify_error(str(exc))
        return {"status": "invalid", "error": {"kind": kind, "message": str(exc), "detail": detail}}
    except (MemoryError, RecursionError, OverflowError) as exc:
        message = f"the formula is too large to handle ({type(exc).__name__})"
        return {
            "status": "invalid",
            "error": {"kind": "too_large", "message": message, "detail": message},
        }
    try:
        tex = typeset.latex(expr)
        echo: dict[str, str | None] = {"latex": tex, "mathml": typeset.mathml(tex)}
    except Exception:  # printing can fail on extreme numbers: still give the verdict
        echo = {"latex": None, "mathml": None}
    issues = []
    for issue in result.issues:
        try:
            issues.append(_render_issue(issue))
        except Exception:
            issues.append({"code": issue.code, "template": issue.code, "values": {}})
    return {
        "status": "checked",
        "verdict": result.verdict,
        "exact": result.exact,
        "issues": issues,
        "echo": echo,
    }


def _job_spin(*_args: Any) -> dict[str, Any]:
    """A comparison that never ends (for the tests of the time limit): busy, ignores signals."""
    signal.signal(signal.SIGTERM, signal.SIG_IGN)
    x = 0
    while True:
        x = (x + 1) % 1_000_003


def _job_ping(*_args: Any) -> dict[str, Any]:
    return {"status": "pong", "pid": os.getpid()}


_JOBS = {"check": _job_check, "spin": _job_spin, "ping": _job_ping}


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


def _worker_main(conn: Connection, catalogue: dict[str, ac.Quantity]) -> None:
    """A worker: load the catalogue, say "ready", then run jobs until the pipe closes."""
    signal.signal(signal.SIGINT, signal.SIG_IGN)  # Ctrl-C is the server's business
    _CATALOGUE.update(catalogue)
    _limit_memory()
    conn.send("ready")
    while True:
        try:
            job, args = conn.recv()
        except (EOFError, OSError):
            return
        try:
            result = _JOBS[job](*args)
        except MemoryError:
            result = {"status": "invalid", "error": {"kind": "too_large", "message": "memory"}}
        except Exception as exc:
            result = {
                "status": "error",
                "error": {"kind": "internal", "message": type(exc).__name__},
            }
        try:
            conn.send(result)
        except (OSError, ValueError):
            return


# --------------------------------------------------------------------------------------------
# The pool


def _context() -> Any:
    methods = multiprocessing.get_all_start_methods()
    if "forkserver" in methods:
        ctx = multiprocessing.get_context("forkserver")
        # Workers fork from a server that already imported sympy and this module: they
        # start in milliseconds. (Only takes effect if the forkserver is not running yet.)
        ctx.set_forkserver_preload(["app.check"])
        return ctx
    return multiprocessing.get_context("spawn")


class _Worker:
    def __init__(self, ctx: Any, catalogue: dict[str, ac.Quantity], generation: int) -> None:
        self.generation = generation
        self.conn, child = ctx.Pipe(duplex=True)
        self.process = ctx.Process(
            target=_worker_main, args=(child, catalogue), daemon=True, name="scara-check"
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


class CheckPool:
    """Worker processes that run jobs with a hard time limit; safe to call from many threads.

    :meth:`call` takes a free worker (waiting at most :data:`QUEUE_WAIT_S`), sends the
    job, and waits ``timeout`` seconds for the answer; a worker that does not answer
    in time is killed and replaced, in the background, by a fresh one.

    Like every ``multiprocessing`` start method but fork, the workers import the
    ``__main__`` module of the program: a script using this pool must keep its
    top-level code under ``if __name__ == "__main__":`` (uvicorn, pytest, the
    ``scara-lab`` command do).
    """

    #: After a worker failed to start, seconds before trying again (calls fail fast meanwhile).
    RETRY_AFTER_S = 5.0

    def __init__(self, size: int = POOL_SIZE) -> None:
        self.size = size
        self._cond = threading.Condition()
        self._idle: list[_Worker] = []
        self._live = 0  # workers started or starting, of the current generation
        self._generation = 0
        self._ctx: Any = None
        self._failed_at: float | None = None  # last failure to start a worker
        self.restarts = 0  # workers killed (timeouts, crashes)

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
                self._cond.notify()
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
        """Start the forkserver now: it imports sympy and this module (about 1 s) in its own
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
                self._cond.notify()
                return
        worker.kill()

    def _acquire(self, wait: float) -> tuple[str, _Worker | None]:
        deadline = time.monotonic() + wait
        with self._cond:
            while True:
                self._start_locked()
                while self._idle:
                    worker = self._idle.pop()
                    if worker.process.is_alive():
                        return "ok", worker
                    worker.kill()
                    self._live -= 1
                    self.restarts += 1
                    self._start_locked()
                if self._live == 0 and self._failed_at is not None:
                    return "error", None  # no worker can start now: do not make the caller wait
                remaining = deadline - time.monotonic()
                if remaining <= 0:
                    return "busy", None
                self._cond.wait(remaining)

    def call(self, job: str, args: tuple[Any, ...], timeout: float = TIMEOUT_S) -> tuple[str, Any]:
        """Run ``job(*args)`` in a worker: ``("ok", result)``, ``("timeout", None)``,
        ``("busy", None)`` (no worker free in time) or ``("error", None)`` (no worker)."""
        status, worker = self._acquire(QUEUE_WAIT_S)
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
    returning (the server's warm-up, :mod:`app.readiness`); RuntimeError if it fails."""
    _POOL.prepare()
    _catalogue_payload()
    if not _POOL.wait_ready():
        raise RuntimeError("the check workers did not start")
    entry = next(iter(ac.catalogue().values()))
    status, result = _POOL.call(CHECK_JOB, (entry.id, "0"))
    if status != "ok" or not isinstance(result, dict) or result.get("status") != "checked":
        raise RuntimeError(f"a first check did not answer: {status} {result!r:.100}")


# --------------------------------------------------------------------------------------------
# The app-level function


def quantity_or_error(question: str | None, quantity: str) -> ac.Quantity:
    """The catalogue entry of ``quantity`` (checked against ``question``), else ValueError."""
    entry = ac.catalogue().get(quantity)
    if entry is None:
        raise ValueError(
            f"quantity: unknown {quantity!r:.60}; see GET /api/check/quantities for the list"
        )
    if question is not None and question != entry.question:
        raise ValueError(
            f"question: {quantity} belongs to question {entry.question}, not {question!r:.20}"
        )
    return entry


def label(entry: ac.Quantity) -> dict[str, str]:
    """``{"text", "latex", "mathml"}`` of a quantity's label."""
    return {
        "text": entry.label,
        "latex": entry.latex,
        "mathml": typeset.mathml(entry.latex, display=False),
    }


def check_answer(question: str, quantity: str, answer: str, lang: str = "fr") -> dict[str, Any]:
    """Check ``answer`` (plain notation) against ``quantity`` of ``question``, in ``lang``.

    Returns ``status`` ("checked", "invalid", "timeout", "busy" or "error"),
    ``verdict`` ("right"/"wrong", or None unless checked), ``message`` (the verdict
    line), ``hints`` (each ``code``, ``text``, ``html``), ``hint`` (the first code),
    ``echo`` (the answer as understood, ``latex`` and ``mathml``; ``text``, the
    student's text HTML-escaped), ``error`` (for "invalid": ``kind`` and ``message``)
    and ``elapsed_ms``. Raises ValueError for an unknown quantity, a question that
    does not match, or a language that is not "fr" or "en".
    """
    if lang not in LANGUAGES:
        raise ValueError(f"lang: expected one of {', '.join(LANGUAGES)}, got {lang!r:.20}")
    entry = quantity_or_error(question, quantity)
    if not isinstance(answer, str):
        raise ValueError("answer: expected text")
    started = time.perf_counter()
    if len(answer) > MAX_LENGTH:  # never sent to a worker
        outcome: tuple[str, Any] = (
            "ok",
            {
                "status": "invalid",
                "error": {"kind": "too_long", "message": f"too long: {len(answer)} characters"},
            },
        )
    else:
        outcome = _POOL.call(CHECK_JOB, (entry.id, answer), TIMEOUT_S)
    elapsed_ms = (time.perf_counter() - started) * 1000
    shown = answer if len(answer) <= MAX_LENGTH else answer[:MAX_LENGTH] + "…"
    response: dict[str, Any] = {
        "question": entry.question,
        "quantity": entry.id,
        "label": label(entry),
        "lang": lang,
        "status": "error",
        "verdict": None,
        "message": "",
        "hint": None,
        "hints": [],
        "echo": {"text": html.escape(shown, quote=True), "latex": None, "mathml": None},
        "error": None,
        "elapsed_ms": round(elapsed_ms, 1),
        "limits": {"max_length": MAX_LENGTH, "timeout_s": TIMEOUT_S},
    }
    kind, result = outcome
    seconds = [{"text": f"{TIMEOUT_S:g}"}]
    if kind != "ok" or not isinstance(result, dict):
        status = kind if kind in ("timeout", "busy") else "error"
        response["status"] = status
        response["message"] = _fill(_template("status", status, lang), {"seconds": seconds}, lang)[
            "text"
        ]
        return response
    status = str(result.get("status", "error"))
    if status not in ("checked", "invalid"):
        status = "error"
    response["status"] = status
    if status == "checked":
        verdict = result["verdict"]
        response["verdict"] = verdict
        response["message"] = _fill(_template("status", verdict, lang), {}, lang)["text"]
        response["echo"].update(result.get("echo") or {})
        hints = []
        for issue in result.get("issues", []):
            filled = _fill(_template("hint", issue["template"], lang), issue["values"], lang)
            hints.append({"code": issue["code"], **filled})
        response["hints"] = hints
        response["hint"] = hints[0]["code"] if hints else None
    elif status == "invalid":
        error = result.get("error") or {}
        kind_ = str(error.get("kind", "invalid"))
        if kind_ not in hint_texts()["error"]:
            kind_ = "invalid"
        detail = _detail(str(error.get("detail", error.get("message", ""))), lang)
        values = {"detail": [{"text": detail}], "limit": [{"text": str(MAX_LENGTH)}]}
        filled = _fill(_template("error", kind_, lang), values, lang)
        response["message"] = _fill(_template("status", "invalid", lang), {}, lang)["text"]
        response["error"] = {
            "kind": kind_,
            "message": html.escape(str(error.get("message", "")), quote=True),
        }
        response["hints"] = [{"code": f"error.{kind_}", **filled}]
        response["hint"] = f"error.{kind_}"
    else:
        response["message"] = _fill(_template("status", "error", lang), {}, lang)["text"]
    return response


def quantities(lang: str = "fr") -> dict[str, Any]:
    """The checkable quantities per question, with their labels, and the notation's help."""
    if lang not in LANGUAGES:
        raise ValueError(f"lang: expected one of {', '.join(LANGUAGES)}, got {lang!r:.20}")
    return {
        "lang": lang,
        "notation": str(hint_texts()["notation"][lang]),
        "limits": {"max_length": MAX_LENGTH, "timeout_s": TIMEOUT_S},
        "questions": [
            {
                "id": question,
                "quantities": [{"id": q.id, "label": label(q)} for q in items],
            }
            for question, items in ac.quantities_by_question().items()
        ],
    }
