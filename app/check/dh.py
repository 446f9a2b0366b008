"""The DH table of question 1(a), checked: :func:`check_dh_table` (``POST /api/check`` with
``"quantity": "dh_table"``, the GUI, grading) and :func:`job_dh_table` (what a worker runs).

The table's shape and cell lengths are checked here, cheaply; reading the cells and
judging the table (:mod:`models.answers.dh_table`) run in a worker process of
:mod:`app.check.pool`, under the same time limit and fair share as every other check.
Every string of the response that derives from the student's text is HTML-escaped.
"""

from __future__ import annotations

import html
import math
import time
from typing import Any

from app.check.dh_job import rebuild_error
from app.check.pool import CLIENT_LIMIT, TIMEOUT_S, pool
from app.check.texts import status_message
from content import require_lang
from models.answers import dh_texts
from models.answers.dh_cells import COLUMNS, MAX_CELL_LENGTH, DHCellError, check_shape
from models.answers.dh_table import Choice, DHVerdict, Problem
from models.answers.questions import DH_TABLE_QUESTION
from models.errors import FieldError

#: The quantity id of the table, and its question.
QUANTITY = "dh_table"
QUESTION = DH_TABLE_QUESTION
#: The worker job (:func:`app.check.dh_job.job_dh_table`).
DH_JOB = "dh_table"
#: Largest |q_i| accepted for the frames (rad or m): the ghost frames are only drawn.
MAX_Q = 1000.0


def _q_or_error(q: Any) -> tuple[float, float, float, float]:
    if q is None:
        return (0.0, 0.0, 0.0, 0.0)
    if not isinstance(q, (list, tuple)) or len(q) != 4:
        raise FieldError("q", "q: expected 4 numbers [θ1, θ2, d3, θ4] (rad, rad, m, rad)")
    out = []
    for i, x in enumerate(q):
        if isinstance(x, bool) or not isinstance(x, (int, float)):
            raise FieldError(f"q.{i}", f"q.{i}: expected a number")
        if not math.isfinite(x) or abs(x) > MAX_Q:
            raise FieldError(f"q.{i}", f"q.{i}: expected a finite number of at most {MAX_Q:g}")
        out.append(float(x))
    return (out[0], out[1], out[2], out[3])


def label(lang: str) -> dict[str, str]:
    """The label of the quantity (the same in every field: it has no formula)."""
    text = str(dh_texts.texts()["label"][lang])
    return {"text": text, "latex": r"\text{DH}", "mathml": "<math><mtext>DH</mtext></math>"}


def _escaped(text: str) -> str:
    return html.escape(text, quote=True)


def _invalid(response: dict[str, Any], error: DHCellError, lang: str) -> dict[str, Any]:
    sentence = _escaped(dh_texts.error_text(error, lang))
    response["status"] = "invalid"
    response["message"] = sentence
    response["error"] = {
        "kind": error.kind,
        "row": error.row,
        "column": error.column,
        "message": _escaped(dh_texts.error_text(error, "en")),
    }
    response["hints"] = [{"code": f"error.{error.kind}", "text": sentence, "html": sentence}]
    response["hint"] = f"error.{error.kind}"
    return response


def _echo(answer: Any) -> list[list[str]] | None:
    try:
        check_shape(answer)
    except DHCellError:
        return None
    return [[_escaped(cell) for cell in row] for row in answer]


def check_dh_table(
    answer: Any, lang: str = "fr", q: Any = None, client: str | None = None
) -> dict[str, Any]:
    """Check a DH table (4 rows of 4 strings α, a, θ, d) and give the student's frames at ``q``.

    Returns ``status`` ("checked", "invalid", "timeout", "busy" or "error"), ``verdict``
    ("right"/"wrong"), ``convention`` ("figure", "other", None), ``choices`` (each
    ``code``, ``message``), ``problems`` (each ``row``, ``column``, ``rule``, ``message``),
    ``frames`` (R1′…R4′ in R0 at ``q``, or q = 0, as 4×4 lists, SI), ``message``, ``hints``,
    ``hint``, ``echo`` (the cells, escaped), ``error`` (for "invalid": ``kind``, ``row``,
    ``column``, ``message``), ``elapsed_ms``, ``limits``. ValueError for a bad ``lang`` or
    ``q`` (naming the field).
    """
    require_lang(lang)
    q_ = _q_or_error(q)
    started = time.perf_counter()
    response: dict[str, Any] = {
        "question": QUESTION,
        "quantity": QUANTITY,
        "label": label(lang),
        "lang": lang,
        "status": "error",
        "verdict": None,
        "convention": None,
        "choices": [],
        "problems": [],
        "frames": None,
        "q": list(q_),
        "message": "",
        "hint": None,
        "hints": [],
        "echo": {"cells": _echo(answer)},
        "error": None,
        "elapsed_ms": 0.0,
        "limits": {
            "max_length": MAX_CELL_LENGTH,
            "timeout_s": TIMEOUT_S,
            "per_client": CLIENT_LIMIT,
        },
    }
    try:
        check_shape(answer)
    except DHCellError as exc:
        return _finish(_invalid(response, exc, lang), started)
    cells = [[str(c) for c in row] for row in answer]
    kind, result = pool().call(DH_JOB, (cells, q_), TIMEOUT_S, client)
    if kind != "ok" or not isinstance(result, dict):
        status = {"timeout": "timeout", "busy": "busy", "limit": "busy"}.get(kind, "error")
        response["status"] = status
        response["message"] = status_message(
            "busy_client" if kind == "limit" else status, lang, TIMEOUT_S
        )
        return _finish(response, started)
    if result.get("status") == "invalid":
        return _finish(_invalid(response, rebuild_error(result["error"]), lang), started)
    if result.get("status") != "checked":
        response["message"] = status_message("error", lang, TIMEOUT_S)
        return _finish(response, started)
    return _finish(_checked(response, result, lang), started)


def _checked(response: dict[str, Any], result: dict[str, Any], lang: str) -> dict[str, Any]:
    problems = [Problem(p["row"], p["column"], p["rule"], p["data"]) for p in result["problems"]]
    choices = [Choice(c["code"], c["data"]) for c in result["choices"]]
    verdict = DHVerdict(
        verdict=result["verdict"],
        convention=result["convention"],
        signs=(),
        offsets=(),
        differences=tuple(result["differences"]),
        choices=tuple(choices),
        problems=tuple(problems),
        notes=frozenset(result["notes"]),
    )
    response["status"] = "checked"
    response["verdict"] = verdict.verdict
    response["convention"] = verdict.convention
    response["message"] = _escaped(dh_texts.verdict_text(verdict, lang))
    response["problems"] = [
        {
            "row": p.row,
            "column": p.column if p.column in COLUMNS else None,
            "rule": p.rule,
            "message": _escaped(dh_texts.problem_text(p, lang)),
        }
        for p in problems
    ]
    response["choices"] = [
        {"code": c.code, "message": _escaped(dh_texts.choice_text(c, lang))} for c in choices
    ]
    hints = [
        {"code": f"rule.{p['rule']}", "text": p["message"], "html": p["message"]}
        for p in response["problems"]
    ]
    hints += [
        {"code": f"choice.{c['code']}", "text": c["message"], "html": c["message"]}
        for c in response["choices"]
    ]
    for note in verdict.notes:
        text = dh_texts.note_text(note, lang)
        if text:
            hints.append({"code": f"note.{note}", "text": _escaped(text), "html": _escaped(text)})
    response["hints"] = hints
    response["hint"] = hints[0]["code"] if hints else None
    response["frames"] = result["frames"]
    return response


def _finish(response: dict[str, Any], started: float) -> dict[str, Any]:
    response["elapsed_ms"] = round((time.perf_counter() - started) * 1000, 1)
    return response
