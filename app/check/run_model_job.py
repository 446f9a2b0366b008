""" "Run my model" as a check worker runs it: read the student's τ₁…τ₄ into a model and
integrate it beside the true one (:mod:`models.answers.student_model`), answering plain data
(it crosses a pipe)."""

from __future__ import annotations

from typing import Any

from models.answers import student_model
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
        "notation": None
        if inner is None
        else {"kind": inner.kind, "data": {str(k): str(v) for k, v in inner.data.items()}},
    }


def job_run_model(texts: list[str], q: list[float], qd: list[float] | None) -> dict[str, Any]:
    """Read ``texts`` (τ₁…τ₄) and run the model from (q, q̇): ``{"status": "ran",
    "run": Comparison.as_dict()}`` or ``{"status": "invalid", "error": …}``."""
    try:
        model = student_model.read_model(texts)
        comparison = student_model.run_beside_true(model, q, qd, cpu_seconds=RUN_CPU_S)
    except ModelError as exc:
        return {"status": "invalid", "error": _error(exc)}
    except (MemoryError, RecursionError, OverflowError):
        return {"status": "invalid", "error": {"kind": "too_complex", "row": None}}
    return {"status": "ran", "run": comparison.as_dict()}
