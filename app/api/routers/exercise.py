"""``GET /api/exercise``: each printed answer, the derived result and the verdict."""

from __future__ import annotations

from typing import Any

from fastapi import APIRouter

from app.panels import exercise_comparisons

router = APIRouter(prefix="/api", tags=["exercise"])


@router.get("/exercise")
def exercise() -> dict[str, Any]:
    """Printed answers (LaTeX as printed, MathML), derived results and comparisons."""
    answers = exercise_comparisons()
    questions: dict[str, list[dict[str, Any]]] = {}
    for a in answers:
        questions.setdefault(a["question"], []).append(a)
    return {
        "questions": [{"id": q, "answers": items} for q, items in questions.items()],
        "errata": [a["id"] for a in answers if not a["matches"]],
    }
