"""``POST /api/grade``: an answer sheet checked and marked (see :mod:`app.instructor.grading`)."""

from __future__ import annotations

from typing import Any

from fastapi import APIRouter
from pydantic import BaseModel, Field

from app.instructor.grading import Sheet, Verdict, grade

router = APIRouter(prefix="/api", tags=["grade"])


class GradedItem(BaseModel):
    question: str
    quantity: str
    label: str
    answer: str = Field(description="the answer as sent, HTML-escaped")
    verdict: Verdict
    status: str = Field(description="the checker's status: checked, invalid, timeout…")
    message: str
    hint: str | None = Field(description="the first hint's code")
    hints: list[str] = Field(description="the hints, plain text")
    counted: bool = Field(description="False when a later answer to the same result replaces it")
    marked: bool = Field(description="the marking rule gives points for this result")
    points: float


class GradeResponse(BaseModel):
    student: str | None
    student_id: str | None
    lang: str
    items: list[GradedItem]
    points: dict[str, float] = Field(description="points by question, by hand included")
    by_hand: dict[str, float]
    total: float
    out_of: float
    counts: dict[str, int] = Field(description="items by verdict")
    marking_rule: str


@router.post("/grade", response_model=GradeResponse)
def grade_sheet(sheet: Sheet) -> Any:
    """Check every answer of a sheet ("check my answer", the same time limit per check) and
    mark it by the marking rule of ``content/marking.toml``: ``items`` in the order sent,
    each with its verdict (right, wrong, invalid when it cannot be read, unknown for a result
    that does not exist, unchecked when the check timed out), ``points`` by question,
    ``total`` and ``out_of`` (16). Unknown or unreadable answers are reported, never
    refused; points by hand above the rule's are a 422."""
    return grade(sheet)
