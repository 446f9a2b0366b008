"""What a check worker runs for a DH table: read, judge, the frames at q (plain data only:
it crosses a pipe), and the way back from that data to a :class:`DHCellError`."""

from __future__ import annotations

import math
from typing import Any

import numpy as np

from models.answers.dh_cells import DHCellError, read_table
from models.answers.dh_table import judge, student_frames
from models.answers.notation_errors import NotationError


def error_data(error: DHCellError) -> dict[str, Any]:
    """A :class:`DHCellError` as plain data."""
    data = {str(k): str(v) for k, v in error.data.items()}
    return {
        "kind": error.kind,
        "row": error.row,
        "column": error.column,
        "data": data,
        "notation": None
        if error.notation_error is None
        else {
            "kind": error.notation_error.kind,
            "data": {str(k): str(v) for k, v in error.notation_error.data.items()},
        },
    }


def rebuild_error(data: dict[str, Any]) -> DHCellError:
    """The :class:`DHCellError` of :func:`error_data`'s data."""
    inner = data.get("notation")
    notation_error = None
    if inner:
        try:
            notation_error = NotationError(str(inner["kind"]), **dict(inner["data"]))
        except KeyError:
            notation_error = NotationError("not_text")
    return DHCellError(
        str(data["kind"]),
        data.get("row"),
        data.get("column"),
        notation_error=notation_error,
        **dict(data.get("data") or {}),
    )


def job_dh_table(answer: Any, q: Any) -> dict[str, Any]:
    """Read and judge a table, and the student's frames at ``q`` (plain data: it crosses a
    pipe)."""
    try:
        table = read_table(answer)
    except DHCellError as exc:
        return {"status": "invalid", "error": error_data(exc)}
    verdict = judge(table)
    frames = student_frames(table, q)
    finite = bool(math.isfinite(float(np.abs(frames).max())))
    return {
        "status": "checked",
        "verdict": verdict.verdict,
        "convention": verdict.convention,
        "differences": [dict(d) for d in verdict.differences],
        "choices": [{"code": c.code, "data": dict(c.data)} for c in verdict.choices],
        "problems": [
            {"row": p.row, "column": p.column, "rule": p.rule, "data": dict(p.data)}
            for p in verdict.problems
        ],
        "notes": sorted(verdict.notes),
        "frames": frames.round(12).tolist() if finite else None,
    }
