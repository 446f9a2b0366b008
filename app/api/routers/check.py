"""``POST /api/check`` ("Check my answer") and ``GET /api/check/quantities``."""

from __future__ import annotations

from typing import Annotated, Any, Literal

from fastapi import APIRouter, Query
from pydantic import BaseModel, ConfigDict, Field

from app import check

_QUESTION = Literal["1b", "2a", "2c", "3a", "3b", "3c"]


router = APIRouter(prefix="/api", tags=["check"])


class CheckRequest(BaseModel):
    """A student's answer to one result of the exercise, in the course's plain notation."""

    model_config = ConfigDict(extra="forbid")

    question: _QUESTION = Field(description="the question: 1b, 2a, 2c, 3a, 3b or 3c")
    quantity: Annotated[str, Field(min_length=1, max_length=40)] = Field(
        description='the result checked, e.g. "A04[0,3]", "2T3", "C[0,0]" '
        "(see GET /api/check/quantities)"
    )
    answer: Annotated[str, Field(max_length=check.MAX_LENGTH, strict=True)] = Field(
        description=f'the formula, at most {check.MAX_LENGTH} characters, e.g. "a1*c1 + a2*c12"'
    )
    lang: Literal["fr", "en"] = "fr"


class Hint(BaseModel):
    code: str
    text: str = Field(description="plain text, HTML-escaped")
    html: str = Field(description="the same with its formulas as MathML")


class Echo(BaseModel):
    text: str = Field(description="the answer as typed, HTML-escaped")
    latex: str | None = Field(description="the answer as understood (None if not read)")
    mathml: str | None


class Label(BaseModel):
    text: str
    latex: str
    mathml: str


class CheckError(BaseModel):
    kind: str
    message: str = Field(description="the parser's message (English), HTML-escaped")


class Limits(BaseModel):
    max_length: int = Field(description="longest answer, in characters")
    timeout_s: float = Field(description="time limit of one check, in seconds")


class CheckResponse(BaseModel):
    question: str
    quantity: str
    label: Label
    lang: str
    status: Literal["checked", "invalid", "timeout", "busy", "error"]
    verdict: Literal["right", "wrong"] | None
    message: str
    hint: str | None = Field(description="the first hint's code")
    hints: list[Hint]
    echo: Echo
    error: CheckError | None
    elapsed_ms: float
    limits: Limits


@router.post("/check", response_model=CheckResponse)
def check_answer(request: CheckRequest) -> Any:
    """Right or wrong, with a hint when the mistake is recognised, and the answer typeset.

    One check is limited to ``limits.timeout_s`` seconds (the worker running it is killed
    past that, ``status`` is then "timeout"). An unreadable formula gives ``status``
    "invalid" with the reason; an unknown quantity, or one of another question, gives 422.
    """
    return check.check_answer(request.question, request.quantity, request.answer, request.lang)


@router.get("/check/quantities")
def check_quantities(lang: Annotated[Literal["fr", "en"], Query()] = "fr") -> dict[str, Any]:
    """The checkable quantities of each question, with their labels, and the notation's help."""
    return check.quantities(lang)
