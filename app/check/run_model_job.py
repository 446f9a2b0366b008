""" "Run my model" as a check worker runs it: read the student's τ₁…τ₄ into a model and
integrate it beside the true one (:mod:`models.answers.student_model`), answering plain data
(it crosses a pipe)."""

from __future__ import annotations

from typing import Any

from models.answers import student_coefficients, student_model
from models.answers.answer_check.catalogue import catalogue
from models.answers.student_model import ModelError

#: The job's name in :data:`app.check.worker.JOBS`.
JOB = "run_model"
#: CPU seconds the two runs may use (the worker's limit is the check's 1 s: the reading,
#: the model's compilation and the answer's serialising take the rest).
RUN_CPU_S = 0.7


def _error(exc: ModelError) -> dict[str, Any]:
    inner = exc.notation_error
    return {
        "kind": exc.kind,
        "row": exc.row,
        "matrix": exc.matrix,
        "entry": None if exc.entry is None else list(exc.entry),
        "shape": None if exc.shape is None else list(exc.shape),
        "got": None if exc.got is None else [exc.got[0], list(exc.got[1])],
        "label": None
        if exc.entry is None
        else catalogue()[f"{exc.matrix}[{exc.entry[0]},{exc.entry[1]}]"].label,
        "notation": None
        if inner is None
        else {"kind": inner.kind, "data": {str(k): str(v) for k, v in inner.data.items()}},
    }


def job_run_model(
    given: list[str] | dict[str, Any], q: list[float], qd: list[float] | None
) -> dict[str, Any]:
    """Read ``given`` (τ₁…τ₄ as four texts, or ``{"B": …, "C": …}`` and optionally ``"H"``,
    each a whole matrix's text or grid) and run the model from (q, q̇): ``{"status": "ran", "run":
    Comparison.as_dict()}`` or ``{"status": "invalid", "error": …}``."""
    try:
        if isinstance(given, dict):
            model = student_coefficients.read_coefficients(given["B"], given["C"], given.get("H"))
        else:
            model = student_model.read_model(given)
        comparison = student_model.run_beside_true(model, q, qd, cpu_seconds=RUN_CPU_S)
    except ModelError as exc:
        return {"status": "invalid", "error": _error(exc)}
    except (MemoryError, RecursionError, OverflowError):
        return {"status": "invalid", "error": {"kind": "too_complex", "row": None}}
    return {"status": "ran", "run": comparison.as_dict()}
