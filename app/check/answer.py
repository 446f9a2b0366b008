"""The app-level check: :func:`check_answer` (what ``POST /api/check`` and the GUI call)
and :func:`quantities` (the catalogue and the notation's help).

The text is read by :mod:`models.answers.notation` (never ``eval``, ``sympify`` or
``parse_expr``) and compared by :mod:`models.answers.answer_check`, **in a worker process** of
:mod:`app.check.pool` (1 s limit, a fair share per client). Every string of the response
that derives from the student's text is HTML-escaped.
"""

from __future__ import annotations

import html
import threading
import time
from collections.abc import Callable
from typing import Any

from app.check import dh, texts
from app.check.pool import CLIENT_LIMIT, TIMEOUT_S, pool
from app.check.worker import CHECK_JOB
from app.html import typeset
from content import require_lang
from models.answers import answer_check as ac
from models.answers import notation

#: Longest answer read, in characters.
MAX_LENGTH = notation.MAX_LENGTH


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


def _limits() -> dict[str, Any]:
    return {"max_length": MAX_LENGTH, "timeout_s": TIMEOUT_S, "per_client": CLIENT_LIMIT}


#: What answers "check my answer": :func:`check_answer`, or its stand-in in the GUI process
#: (:class:`app.server.gui_process.RemoteChecker`), with the same arguments and result.
Checker = Callable[..., dict[str, Any]]


def check_answer(
    question: str, quantity: str, answer: Any, lang: str = "fr", client: str | None = None
) -> dict[str, Any]:
    """Check ``answer`` (the course's notation) against ``quantity`` of ``question``, in ``lang``.

    ``client`` names who asks, for a fair share of the workers (a student's address, or
    "instructor"; None, for trusted callers such as the CLI's grading, has no limit).

    Returns ``status`` ("checked", "invalid", "timeout", "busy" or "error"),
    ``verdict`` ("right"/"wrong", or None unless checked), ``message`` (the verdict
    line), ``hints`` (each ``code``, ``text``, ``html``), ``hint`` (the first code),
    ``echo`` (the answer as understood, ``latex`` and ``mathml``; ``text``, the
    student's text HTML-escaped), ``error`` (for "invalid": ``kind`` and ``message``, the
    sentence in ``lang``, plain text), ``elapsed_ms`` and ``limits``. Raises ValueError for
    an unknown quantity, a question that does not match, or a language that is not "fr" or "en".

    The quantity "dh_table" (question 1a) takes a table, not a formula: it is answered by
    :func:`app.check.dh.check_dh_table` (frames at q = 0).
    """
    if quantity == dh.QUANTITY:  # a table, not a formula (question 1a)
        if question not in (None, dh.QUESTION):
            raise ValueError(f"question: {quantity} belongs to question 1a, not {question!r:.20}")
        return dh.check_dh_table(answer, lang, None, client)
    entry, refused = _prepare(question, quantity, answer, lang)
    started = time.perf_counter()
    outcome = refused or pool().call(CHECK_JOB, (entry.id, answer), TIMEOUT_S, client)
    return _response(entry, answer, lang, outcome, started)


def submit_check(
    question: str,
    quantity: str,
    answer: str,
    lang: str,
    client: str | None,
    on_done: Callable[[dict[str, Any]], None],
) -> None:
    """:func:`check_answer` without waiting: ``on_done(response)`` is called from a pool
    thread once it is answered ("busy" at once when the client is over its share). Raises
    ValueError at once, as :func:`check_answer` does."""
    if quantity == dh.QUANTITY:  # the table's check waits for its worker: in a thread
        if question not in (None, dh.QUESTION):
            raise ValueError(f"question: {quantity} belongs to question 1a, not {question!r:.20}")
        threading.Thread(
            target=lambda: on_done(dh.check_dh_table(answer, lang, None, client)),
            daemon=True,
            name="scara-check-dh",
        ).start()
        return
    entry, refused = _prepare(question, quantity, answer, lang)
    started = time.perf_counter()
    if refused is not None:
        on_done(_response(entry, answer, lang, refused, started))
        return
    pool().submit(
        CHECK_JOB,
        (entry.id, answer),
        TIMEOUT_S,
        client,
        on_done=lambda outcome: on_done(_response(entry, answer, lang, outcome, started)),
    )


def _prepare(
    question: str, quantity: str, answer: str, lang: str
) -> tuple[ac.Quantity, tuple[str, Any] | None]:
    """The catalogue entry, and the outcome when the answer is refused before any worker."""
    require_lang(lang)
    entry = quantity_or_error(question, quantity)
    if not isinstance(answer, str):
        raise ValueError("answer: expected text")
    if len(answer) > MAX_LENGTH:  # never sent to a worker
        data = {"length": str(len(answer)), "limit": str(MAX_LENGTH)}
        message = notation.NotationError("too_long", **data).message("en")
        return entry, (
            "ok",
            {"status": "invalid", "error": {"kind": "too_long", "data": data, "message": message}},
        )
    return entry, None


def _response(
    entry: ac.Quantity, answer: str, lang: str, outcome: tuple[str, Any], started: float
) -> dict[str, Any]:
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
        "limits": _limits(),
    }
    kind, result = outcome
    if kind != "ok" or not isinstance(result, dict):
        status = {"timeout": "timeout", "busy": "busy", "limit": "busy"}.get(kind, "error")
        response["status"] = status
        key = "busy_client" if kind == "limit" else status
        response["message"] = texts.status_message(key, lang, TIMEOUT_S)
        if status == "busy":  # who is busy: this client (its share is used) or the server
            response["busy"] = "client" if kind == "limit" else "server"
        return response
    status = str(result.get("status", "error"))
    if status not in ("checked", "invalid"):
        status = "error"
    response["status"] = status
    if status == "checked":
        verdict = result["verdict"]
        response["verdict"] = verdict
        response["message"] = texts.status_message(verdict, lang, TIMEOUT_S)
        response["echo"].update(result.get("echo") or {})
        hints = []
        for issue in result.get("issues", []):
            filled = texts.hint(issue["template"], issue["values"], lang)
            hints.append({"code": issue["code"], **filled})
        response["hints"] = hints
        response["hint"] = hints[0]["code"] if hints else None
    elif status == "invalid":
        error = result.get("error") or {}
        kind_ = str(error.get("kind", "not_text"))
        if kind_ not in texts.error_kinds():
            kind_ = "not_text"
        data = {str(k): str(v) for k, v in (error.get("data") or {}).items()}
        sentence = texts.error_sentence(kind_, data, lang)
        response["message"] = texts.status_message("invalid", lang, TIMEOUT_S)
        # Plain text in the asked language, like every field of the JSON (its reader escapes
        # it for a page); the GUI shows the hint's escaped HTML instead.
        response["error"] = {
            "kind": kind_,
            "message": notation.NotationError(kind_, **data).message(lang),
        }
        response["hints"] = [{"code": f"error.{kind_}", **sentence}]
        response["hint"] = f"error.{kind_}"
    else:
        response["message"] = texts.status_message("error", lang, TIMEOUT_S)
    return response


def quantities(lang: str = "fr") -> dict[str, Any]:
    """The checkable quantities per question, with their labels, and the notation's help."""
    require_lang(lang)
    help_ = texts.notation_help(lang)
    return {
        "lang": lang,
        "notation": help_["summary"],
        "notation_rules": help_["rules"],
        "limits": _limits(),
        "questions": [
            {"id": dh.QUESTION, "quantities": [{"id": dh.QUANTITY, "label": dh.label(lang)}]},
            *(
                {
                    "id": question,
                    "quantities": [{"id": q.id, "label": label(q)} for q in items],
                }
                for question, items in ac.quantities_by_question().items()
            ),
        ],
    }
