""" "Run my model" (3c): a student's τ₁…τ₄ become a forward model, run in free motion with
g = 0 beside the true model; the answer is the energy T + V of both (true H) and its drift.

:func:`run_model` and :func:`submit_run_model` (``POST /api/check/run-model`` and the GUI,
without waiting), each given a :class:`~app.check.request.AnswerToCheck` for
:data:`QUANTITY`, send the job to the checker's pool (:mod:`app.check.pool`): one worker
process, the check's CPU limit (:data:`app.check.pool.TIMEOUT_S`) and the student's fair
share. The model is built and run by :mod:`models.answers.student_model`; this module only
words its answer. Every sentence is HTML-escaped (a reader fragment may come from the
student's text).
"""

from __future__ import annotations

import html
import math
import time
from collections.abc import Callable, Mapping, Sequence
from typing import Any

from app.check import texts
from app.check.pool import CLIENT_LIMIT, TIMEOUT_S, pool
from app.check.request import AnswerToCheck
from app.check.run_model_job import JOB
from app.i18n import table
from content import require_lang
from models.answers.notation import MAX_LENGTH
from models.answers.notation_errors import NotationError
from models.answers.notation_matrix import MAX_COLUMNS, MAX_ROWS
from models.answers.student_model import DURATION_S
from models.errors import FieldError

#: The question and the pseudo-quantity through which the GUI process asks for a run (the
#: same pipe as its checks).
QUESTION = "3c"
QUANTITY = "run_model"
#: Largest |q_i|, |q̇_i| accepted (rad, m, per s).
MAX_VALUE = 1e4


def vector_or_error(value: Any, name: str, default: Sequence[float] | None) -> list[float] | None:
    """4 finite numbers (``default`` for None), else ValueError naming ``name``."""
    if value is None:
        return None if default is None else list(default)
    if not isinstance(value, (list, tuple)) or len(value) != 4:
        raise FieldError(name, f"{name}: expected 4 numbers [θ1, θ2, d3, θ4] (rad, rad, m, rad)")
    out = []
    for i, x in enumerate(value):
        if isinstance(x, bool) or not isinstance(x, (int, float)) or not math.isfinite(x):
            raise FieldError(f"{name}.{i}", f"{name}.{i}: expected a finite number")
        if abs(x) > MAX_VALUE:
            raise FieldError(f"{name}.{i}", f"{name}.{i}: at most {MAX_VALUE:g} in size")
        out.append(float(x))
    return out


def texts_or_error(tau: Any) -> list[str]:
    """The four τ texts, else ValueError naming ``tau``."""
    if not isinstance(tau, (list, tuple)) or len(tau) != 4:
        raise FieldError("tau", "tau: expected 4 texts τ1 … τ4")
    for i, text in enumerate(tau):
        if not isinstance(text, str):
            raise FieldError(f"tau.{i}", f"tau.{i}: expected a text")
        if len(text) > MAX_LENGTH:
            raise FieldError(f"tau.{i}", f"tau.{i}: at most {MAX_LENGTH} characters")
    return list(tau)


def matrix_or_error(value: Any, name: str) -> str | list[list[str]]:
    """One of B and C as the checker takes a whole (a text, or rows of texts), else
    FieldError naming ``name`` (its size is the worker's to judge, with a sentence)."""
    if isinstance(value, str):
        if len(value) > MAX_LENGTH:
            raise FieldError(name, f"{name}: at most {MAX_LENGTH} characters")
        return value
    if not isinstance(value, (list, tuple)) or not 0 < len(value) <= MAX_ROWS:
        raise FieldError(name, f"{name}: expected a text or 1 to {MAX_ROWS} rows of texts")
    rows = []
    for i, row in enumerate(value):
        where = f"{name}.{i}"
        if not isinstance(row, (list, tuple)) or not 0 < len(row) <= MAX_COLUMNS:
            raise FieldError(where, f"{where}: expected a row of 1 to {MAX_COLUMNS} texts")
        ok = [e for e in row if isinstance(e, str) and len(e) <= MAX_LENGTH]
        if len(ok) != len(row):
            raise FieldError(where, f"{where}: expected texts of at most {MAX_LENGTH} characters")
        rows.append(list(row))
    return rows


def given_or_error(tau: Any, coefficients: Mapping[str, Any] | None) -> Any:
    """Exactly one of the two forms: the four τ texts, or ``{"B": …, "C": …}`` (and
    optionally ``"H"``: an empty or absent H is the true one); else FieldError naming the
    field."""
    given = {k: v for k, v in (coefficients or {}).items() if v is not None and v != ""}
    if tau is not None and given:
        raise FieldError("tau", "tau: give either tau (τ1 … τ4) or B and C, not both")
    if tau is not None:
        return texts_or_error(tau)
    if not given:
        raise FieldError("tau", "tau: give tau (τ1 … τ4), or B and C")
    for name in ("B", "C"):
        if name not in given:
            raise FieldError(name, f"{name}: B and C go together (b = B [q̇²] + C [q̇q̇])")
    return {name: matrix_or_error(given[name], name) for name in ("B", "C", "H") if name in given}


def _prepare(request: AnswerToCheck) -> tuple[Any, list[float], Any]:
    """The run's model texts, q and q̇ from ``request``'s answer (``{"tau": [4 texts], "q",
    "qd"}``, or ``"B"`` and ``"C"`` (and ``"H"``) for τ), else FieldError naming the field."""
    run = request.answer
    if not isinstance(run, Mapping):
        raise FieldError("answer", 'answer: a run is {"tau" (or "B" and "C"), "q", "qd"}')
    require_lang(request.lang)
    given = given_or_error(run.get("tau"), {k: run.get(k) for k in "BCH"})
    q_ok = vector_or_error(run.get("q"), "q", (0.0, 0.0, 0.0, 0.0))
    assert q_ok is not None
    return given, q_ok, vector_or_error(run.get("qd"), "qd", None)


def run_model(request: AnswerToCheck) -> dict[str, Any]:
    """Run the student's τ₁…τ₄ (four texts), or their B and C (each a whole matrix's text or
    rows of texts, with the true H), from (q, q̇) beside the true model, in a worker for
    the request's client's share; the answer as :func:`response` says. ValueError (naming
    the field) for a request that is not exactly one of the two forms, or a q or q̇ that is
    not 4 finite numbers."""
    given, q_, qd_ = _prepare(request)
    started = time.perf_counter()
    outcome = pool().call(JOB, (given, q_, qd_), TIMEOUT_S, request.client)
    return response(outcome, request.lang, started)


def submit_run_model(request: AnswerToCheck, on_done: Callable[[dict[str, Any]], None]) -> None:
    """:func:`run_model` without waiting: ``on_done(answer)`` from a pool thread. Raises
    ValueError at once, as :func:`run_model` does."""
    given, q_, qd_ = _prepare(request)
    started = time.perf_counter()
    pool().submit(
        JOB,
        (given, q_, qd_),
        TIMEOUT_S,
        request.client,
        on_done=lambda outcome: on_done(response(outcome, request.lang, started)),
    )


def _escaped(text: str) -> str:
    return html.escape(text, quote=True)


def _own(text: str) -> str:
    """Escape the app's own sentence (no user text in it): its apostrophes stay as typed."""
    return html.escape(text, quote=False)


def _finite(values: Sequence[Any]) -> list[float | None]:
    return [float(v) if v is not None and math.isfinite(v) else None for v in values]


def _number(x: float) -> str:
    return f"{x:.3g}"


def response(outcome: tuple[str, Any], lang: str, started: float) -> dict[str, Any]:
    """The answer of a run.

    ``status``: "ran", "invalid" (a τ that cannot make a model: ``error`` names it, ``kind``,
    ``field`` such as ``tau.2``, ``message``), "timeout", "busy" or "error"; ``message``:
    the sentence to show (escaped); ``conserves`` (whether the student's model keeps
    T + V as the true one does); ``notes`` (each ``code`` and escaped ``text``: the default
    q̇, a joint the model does not drive, θ̈₃ read as 0, a run that stopped early); ``t``
    (s), ``energy`` (``student``, ``true``: T + V in J with the true H, V = 0), ``work``
    (J), ``drift`` (``student``, ``true``: the largest |E(t) − E(0)|, J; ``relative``: the
    student's over the start energy), ``q0``, ``qd0``, ``default_qd``, ``held``,
    ``elapsed_ms`` and ``limits``.
    """
    w = table("run_model", lang)
    out: dict[str, Any] = {
        "status": "error",
        "message": "",
        "conserves": None,
        "notes": [],
        "error": None,
        "t": None,
        "energy": None,
        "work": None,
        "drift": None,
        "q0": None,
        "qd0": None,
        "default_qd": None,
        "held": None,
        "elapsed_ms": round((time.perf_counter() - started) * 1000, 1),
        "limits": {"timeout_s": TIMEOUT_S, "per_client": CLIENT_LIMIT, "duration_s": DURATION_S},
    }
    kind, result = outcome
    if kind != "ok" or not isinstance(result, dict):
        status = {"timeout": "timeout", "busy": "busy", "limit": "busy"}.get(kind, "error")
        out["status"] = status
        if status == "timeout":
            out["message"] = _escaped(w["timeout"].format(seconds=f"{TIMEOUT_S:g}"))
        else:
            key = "busy_client" if kind == "limit" else status
            out["message"] = texts.status_message(key, lang, TIMEOUT_S)
        if status == "busy":
            out["busy"] = "client" if kind == "limit" else "server"
        return out
    if result.get("status") == "invalid":
        return _invalid(out, result.get("error") or {}, lang)
    if result.get("status") != "ran":
        out["message"] = texts.status_message("error", lang, TIMEOUT_S)
        return out
    run = result["run"]
    e_student, e_true = run["energy"]["student"], run["energy"]["true"]
    drift_s, drift_t = run["drift"]["student"], run["drift"]["true"]
    relative, conserves = run["drift"]["relative"], bool(run["conserves"])
    values = {
        "seconds": f"{DURATION_S:g}",
        "student": _number(drift_s) if math.isfinite(drift_s) else "∞",
        "true": _number(drift_t) if math.isfinite(drift_t) else "∞",
        "percent": _number(100 * relative) if relative is not None else "∞",
    }
    out.update(
        status="ran",
        message=_escaped(w["conserves" if conserves else "drifts"].format(**values)),
        conserves=conserves,
        notes=_notes(run, w),
        t=_finite(run["t"]),
        energy={"student": _finite(e_student), "true": _finite(e_true)},
        work=_finite(run["work"]),
        drift={
            "student": drift_s if math.isfinite(drift_s) else None,
            "true": drift_t if math.isfinite(drift_t) else None,
            "relative": relative,
        },
        q0=run["q0"],
        qd0=run["qd0"],
        default_qd=run["default_qd"],
        held=run["held"],
    )
    return out


def _notes(run: dict[str, Any], w: dict[str, str]) -> list[dict[str, str]]:
    notes = []
    if run["default_qd"]:
        qd = run["qd0"]
        text = w["default_qd"].format(qd1=f"{qd[0]:g}", qd2=f"{qd[1]:g}")
        notes.append({"code": "default_qd", "text": _own(text)})
    for j in run["held"]:
        text = w["held"].format(row=j + 1, acceleration=_ACCELERATIONS[j])
        notes.append({"code": "held", "text": _own(text)})
    if "theta3_derivative" in run["notes"]:
        notes.append({"code": "theta3", "text": _escaped(w["theta3"])})
    # The true model is the reference: a curve of either run cut short must say so.
    for run_name, code in (("student", "stopped"), ("true", "stopped_true")):
        stopped = (run.get("stopped") or {}).get(run_name)
        if stopped:
            reason = w.get(f"stopped_{stopped.get('reason')}", str(stopped.get("message", "")))
            t_end = run["t"][-1] if run["t"] else 0.0
            text = w[code].format(t=f"{t_end:.3g}", reason=reason)
            notes.append({"code": code, "text": _own(text)})
    return notes


#: The joints' accelerations as the course writes them.
_ACCELERATIONS = ("θ̈1", "θ̈2", "d̈3", "θ̈4")


def _invalid(out: dict[str, Any], error: dict[str, Any], lang: str) -> dict[str, Any]:
    w = table("run_model", lang)
    kind = str(error.get("kind", "unreadable"))
    row = error.get("row")
    matrix = error.get("matrix")
    if matrix in ("B", "C", "H"):
        return _invalid_matrix(out, error, str(matrix), w, lang)
    field = "tau" if row is None else f"tau.{int(row)}"
    number = "" if row is None else str(int(row) + 1)
    if kind == "unreadable":
        message, api_message = _unreadable(error, w["unreadable"], {"row": number}, lang)
    else:
        key = kind if kind in ("not_affine", "vector", "singular", "too_complex") else "vector"
        plain = w[key].format(row=number)
        message, api_message = _escaped(plain), plain
    out.update(
        status="invalid",
        message=message,
        error={"kind": kind, "field": field, "message": api_message},
    )
    return out


def _unreadable(
    error: dict[str, Any], template: str, values: dict[str, str], lang: str
) -> tuple[str, str]:
    """The reader's sentence inside ``template`` (its ``{sentence}``): escaped, and plain."""
    inner = error.get("notation") or {}
    inner_kind = str(inner.get("kind", "not_text"))
    if inner_kind not in texts.error_kinds():
        inner_kind = "not_text"
    data = {str(k): str(v) for k, v in (inner.get("data") or {}).items()}
    sentence = texts.error_sentence(inner_kind, data, lang)["text"]  # escaped
    message = _escaped(template.format(**values, sentence="\0")).replace("\0", sentence)
    plain = NotationError(inner_kind, **data).message(lang)
    return message, template.format(**values, sentence=plain)


def _invalid_matrix(
    out: dict[str, Any], error: dict[str, Any], matrix: str, w: dict[str, str], lang: str
) -> dict[str, Any]:
    """A B, C or H that cannot make a model: the field is ``B``, or ``B.i.j`` for an entry."""
    kind = str(error.get("kind", "unreadable"))
    entry = error.get("entry")
    field = matrix if entry is None else f"{matrix}.{int(entry[0])}.{int(entry[1])}"
    label = str(error.get("label") or matrix)
    if kind == "unreadable":
        message, plain = _unreadable(error, w["unreadable_entry"], {"label": label}, lang)
    elif kind == "wrong_shape":
        rows, cols = error.get("shape") or (0, 0)
        got_rows, lengths = error.get("got") or (0, [])
        plain = w["wrong_shape"].format(
            matrix=matrix,
            rows=rows,
            cols=cols,
            products=w[f"products_{matrix}"],
            got_rows=got_rows,
            got_cols=", ".join(str(n) for n in dict.fromkeys(lengths)),
        )
        message = _escaped(plain)
    else:
        key = kind if kind in ("acceleration", "too_complex") else "entry_vector"
        plain = w[key].format(label=label)
        message = _escaped(plain)
    out.update(
        status="invalid",
        message=message,
        error={"kind": kind, "field": field, "message": plain},
    )
    return out
