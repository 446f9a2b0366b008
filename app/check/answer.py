"""The app-level check: :func:`check_answer` (what ``POST /api/check`` and the GUI call)
and :func:`quantities` (the catalogue and the notation's help).

The text is read by :mod:`models.answers.notation` (never ``eval``, ``sympify`` or
``parse_expr``) and compared by :mod:`models.answers.answer_check`, **in a worker process** of
:mod:`app.check.pool` (1 s limit, a fair share per client). Every string of the response
that derives from the student's text is HTML-escaped.
"""

from __future__ import annotations

import html
import time
from collections.abc import Callable, Mapping
from typing import Any

from app.check import dh, run_model, texts
from app.check.pool import CLIENT_LIMIT, TIMEOUT_S, pool
from app.check.request import Answer, AnswerToCheck
from app.check.worker import CHECK_JOB
from app.html import typeset
from app.threads import start_daemon
from content import require_lang
from models.answers import answer_check as ac
from models.answers import notation
from models.errors import FieldError

#: Longest answer read, in characters.
MAX_LENGTH = notation.MAX_LENGTH


def quantity_or_error(question: str | None, quantity: str) -> ac.Quantity:
    """The catalogue entry of ``quantity`` (checked against ``question``), else ValueError."""
    entry = ac.catalogue().get(quantity)
    if entry is None:
        raise FieldError(
            "quantity",
            f"quantity: unknown {quantity!r:.60}; see GET /api/check/quantities for the list",
        )
    if question is not None and question != entry.question:
        raise FieldError(
            "question",
            f"question: {quantity} belongs to question {entry.question}, not {question!r:.20}",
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


#: Most τ names a check may be given a sheet's own answers for (H11 … H44, G1 … G4).
MAX_OWN_NAMES = 20


#: The wholes whose own answers a check may be given (the factors of ⁰A₂, ⁰A₃, ⁰A₄).
OWN_WHOLES = tuple(sorted({f for chains in ac.CHAINS.values() for c in chains for f in c}))
#: The factors of each product: ``{"A02": ("A1", "A2"), "A03": ("A02", "A1", …)…}``.
FACTORS: dict[str, tuple[str, ...]] = {
    k: tuple(sorted({f for c in chains for f in c})) for k, chains in ac.CHAINS.items()
}
#: Most rows or columns of a matrix answer given as a grid.
MAX_GRID = 8


def answer_length(answer: Any, where: str = "answer") -> int:
    """The characters of an answer (text, or grid of texts); ValueError naming ``where``
    when it is neither, or a grid is larger than :data:`MAX_GRID` rows or columns."""
    if isinstance(answer, str):
        return len(answer)
    if (
        isinstance(answer, list)
        and 0 < len(answer) <= MAX_GRID
        and all(isinstance(r, list) and 0 < len(r) <= MAX_GRID for r in answer)
        and all(isinstance(e, str) for r in answer for e in r)
    ):
        return sum(len(e) for r in answer for e in r)
    raise FieldError(
        where,
        f"{where}: expected a text or an array of at most {MAX_GRID} arrays of at most "
        f"{MAX_GRID} texts",
    )


def _own_names(own: Mapping[str, Any] | None) -> dict[str, Any] | None:
    """``own`` checked: names of τ (``H11``, ``G3``) or factors (``A1``, ``A02``) to texts
    (a factor also to a grid) within the length limit."""
    if not own:
        return None
    if len(own) > MAX_OWN_NAMES:
        raise FieldError("own", f"own: at most {MAX_OWN_NAMES} names")
    out = {}
    for name, text in own.items():
        if not isinstance(name, str) or (ac.name_quantity(name) is None and name not in OWN_WHOLES):
            raise FieldError(
                "own",
                f"own: {name!r:.20} is not a name of τ (H11 … H44, G1 … G4) nor a factor "
                f"({', '.join(OWN_WHOLES)})",
            )
        if name not in OWN_WHOLES and not isinstance(text, str):
            raise FieldError(f"own.{name}", f"own.{name}: expected a text")
        if answer_length(text, f"own.{name}") > MAX_LENGTH:
            raise FieldError(f"own.{name}", f"own.{name}: at most {MAX_LENGTH} characters")
        out[name] = text
    return out


def check_answer(
    question: str,
    quantity: str,
    answer: Answer,
    lang: str = "fr",
    client: str | None = None,
    own: Mapping[str, Any] | None = None,
) -> dict[str, Any]:
    """Check ``answer`` (the course's notation) against ``quantity`` of ``question``, in ``lang``
    (the arguments are the fields of a :class:`~app.check.request.AnswerToCheck`).

    Returns ``status`` ("checked", "invalid", "timeout", "busy" or "error"),
    ``verdict`` ("right"/"wrong", or None unless checked), ``message`` (the verdict
    line), ``hints`` (each ``code``, ``text``, ``html``), ``hint`` (the first code),
    ``echo`` (the answer as understood, ``latex`` and ``mathml``; ``text``, the
    student's text HTML-escaped), ``error`` (for "invalid": ``kind`` and ``message``, the
    sentence in ``lang``, plain text), ``grid`` (a matrix or vector checked whole: each entry's
    ``quantity``, ``label``, ``status``, ``verdict``, ``hints``, ``echo``, row by row; None
    otherwise), ``consistent`` (a wrong product of the student's own factors),
    ``elapsed_ms`` and ``limits``. ``answer`` is a text, or for a whole a grid of texts.
    Raises ValueError for an unknown quantity, a question that does not match, or a
    language that is not "fr" or "en".

    The quantity "dh_table" (question 1a) takes a table, not a formula: it is answered by
    :func:`app.check.dh.check_dh_table` (frames at q = 0). The pseudo-quantity "run_model"
    (3c) takes ``{"tau": [4 texts], "q", "qd"}`` (or ``"B"`` and ``"C"`` for τ) and is answered by
    :func:`app.check.run_model.run_model` (the GUI asks for a run as it asks for a check).
    """
    if quantity == run_model.QUANTITY:
        return run_model.run_model(AnswerToCheck(question, quantity, answer, lang, client))
    if quantity == dh.QUANTITY:  # a table, not a formula (question 1a)
        _dh_question_or_error(question)
        return dh.check_dh_table(answer, lang, None, client)
    entry, args, refused = _prepare(question, quantity, answer, lang, own)
    started = time.perf_counter()
    outcome = refused or pool().call(CHECK_JOB, args, TIMEOUT_S, client)
    return _response(entry, answer, lang, outcome, started)


def submit_check(request: AnswerToCheck, on_done: Callable[[dict[str, Any]], None]) -> None:
    """:func:`check_answer` without waiting: ``on_done(response)`` is called from a pool
    thread once ``request`` is answered ("busy" at once when the client is over its share).
    Raises ValueError at once, as :func:`check_answer` does."""
    r = request
    if r.quantity == run_model.QUANTITY:
        run_model.submit_run_model(r, on_done)
        return
    if r.quantity == dh.QUANTITY:  # the table's check waits for its worker: in a thread
        _dh_question_or_error(r.question)
        start_daemon(
            lambda: on_done(dh.check_dh_table(r.answer, r.lang, None, r.client)), "scara-check-dh"
        )
        return
    entry, args, refused = _prepare(r.question, r.quantity, r.answer, r.lang, r.own)
    started = time.perf_counter()
    if refused is not None:
        on_done(_response(entry, r.answer, r.lang, refused, started))
        return
    pool().submit(
        CHECK_JOB,
        args,
        TIMEOUT_S,
        r.client,
        on_done=lambda outcome: on_done(_response(entry, r.answer, r.lang, outcome, started)),
    )


def _dh_question_or_error(question: str | None) -> None:
    """FieldError unless ``question`` is the DH table's (or None)."""
    if question not in (None, dh.QUESTION):
        raise FieldError(
            "question", f"question: {dh.QUANTITY} belongs to question 1a, not {question!r:.20}"
        )


def _prepare(
    question: str | None, quantity: str, answer: Answer, lang: str, own: Mapping[str, Any] | None
) -> tuple[ac.Quantity, tuple[Any, ...], tuple[str, Any] | None]:
    """The catalogue entry, the worker's arguments, and the outcome when the answer is
    refused before any worker."""
    require_lang(lang)
    entry = quantity_or_error(question, quantity)
    length = answer_length(answer)
    if not isinstance(answer, str) and entry.shape is None:
        raise FieldError("answer", f"answer: {entry.id} is one formula: expected a text")
    own_texts = _own_names(own)
    args = (entry.id, answer) if own_texts is None else (entry.id, answer, own_texts)
    if length > MAX_LENGTH:  # never sent to a worker
        data = {"length": str(length), "limit": str(MAX_LENGTH)}
        message = notation.NotationError("too_long", **data).message("en")
        return (
            entry,
            args,
            (
                "ok",
                {
                    "status": "invalid",
                    "error": {"kind": "too_long", "data": data, "message": message},
                },
            ),
        )
    return entry, args, None


def _response(
    entry: ac.Quantity, answer: Answer, lang: str, outcome: tuple[str, Any], started: float
) -> dict[str, Any]:
    elapsed_ms = (time.perf_counter() - started) * 1000
    text = answer if isinstance(answer, str) else "; ".join(", ".join(r) for r in answer)
    shown = text if len(text) <= MAX_LENGTH else text[:MAX_LENGTH] + "…"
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
        "grid": None,
        "consistent": False,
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
        if "grid" in result:
            response["grid"] = (
                None
                if not result["grid"]
                else [[_cell(c, lang) for c in row] for row in result["grid"]]
            )
            response["consistent"] = bool(result.get("consistent"))
    elif status == "invalid":
        kind_, data = _error_of(result)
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


def _error_of(answer: dict[str, Any]) -> tuple[str, dict[str, str]]:
    """Why a worker did not read an answer (or an entry of a whole).

    Parameters
    ----------
    answer : the worker's ``"invalid"`` answer, with its ``error``.

    Returns
    -------
    kind : str
        The error's kind, one of :func:`app.check.texts.error_kinds` (else ``"not_text"``).
    data : dict
        The error's values, as text.
    """
    error = answer.get("error") or {}
    kind = str(error.get("kind", "not_text"))
    if kind not in texts.error_kinds():
        kind = "not_text"
    return kind, {str(k): str(v) for k, v in (error.get("data") or {}).items()}


def _cell(cell: dict[str, Any], lang: str) -> dict[str, Any]:
    """One entry of a whole's grid: its verdict and hints (or why it was not read)."""
    entry = ac.catalogue().get(str(cell.get("quantity")))
    out: dict[str, Any] = {
        "quantity": entry.id if entry else str(cell.get("quantity", ""))[:40],
        "label": entry.label if entry else str(cell.get("label", ""))[:40],
        "status": "error",
        "verdict": None,
        "hints": [],
        "echo": {"latex": None, "mathml": None},
    }
    if isinstance(cell.get("parts"), dict):
        out["parts"] = {str(k): str(v) for k, v in cell["parts"].items()}
    status = cell.get("status")
    if status == "checked":
        out["status"] = "checked"
        out["verdict"] = "right" if cell.get("verdict") == "right" else "wrong"
        out["hints"] = [
            {"code": i["code"], **texts.hint(i["template"], i["values"], lang)}
            for i in cell.get("issues", [])
        ]
        out["echo"] = {k: (cell.get("echo") or {}).get(k) for k in ("latex", "mathml")}
    elif status == "invalid":
        kind, data = _error_of(cell)
        out["status"] = "invalid"
        out["hints"] = [{"code": f"error.{kind}", **texts.error_sentence(kind, data, lang)}]
    return out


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
                    "quantities": [
                        {
                            "id": q.id,
                            "label": label(q),
                            "kind": q.kind,
                            "shape": list(q.shape) if q.shape else None,
                            "part_of": q.part_of,
                        }
                        for q in items
                    ],
                }
                for question, items in ac.quantities_by_question().items()
            ),
        ],
    }
