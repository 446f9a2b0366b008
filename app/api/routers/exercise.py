"""``GET /api/exercise``: the exercise question by question, each printed answer with the
derived result and the verdict, the errata explained."""

from __future__ import annotations

from typing import Any

from fastapi import APIRouter

from app.values.exercise import exercise_description
from content import Lang

router = APIRouter(prefix="/api", tags=["exercise"])


@router.get("/exercise")
def exercise(lang: Lang = "fr") -> dict[str, Any]:
    """Each question (text as printed, in French, or in English), its printed answers
    (LaTeX as printed, MathML), the derived results (sympy) and the comparisons; for each
    erratum, the explanation; and the remarks."""
    return exercise_description(lang)
