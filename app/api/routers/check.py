"""``POST /api/check`` ("Check my answer") and ``GET /api/check/quantities``."""

from __future__ import annotations

from typing import Annotated, Any, Literal

from fastapi import APIRouter, Query, Request
from pydantic import AfterValidator, BaseModel, ConfigDict, Field, StrictStr
from pydantic_core import PydanticCustomError

from app import check
from content import Lang

_QUESTION = Literal["1b", "2a", "2b", "2c", "3a", "3b", "3c"]


router = APIRouter(prefix="/api", tags=["check"])


def _bounded(answer: str | list[list[str]]) -> str | list[list[str]]:
    """An answer of at most ``check.MAX_LENGTH`` characters (all entries of a grid
    together), else a 422 with a sentence."""
    length = sum(len(e) for r in answer for e in r) if isinstance(answer, list) else len(answer)
    if length > check.MAX_LENGTH:
        raise PydanticCustomError(
            "string_too_long",
            "answer: too long ({length} characters); at most {limit} are read. Shorten it, "
            "for example by factoring, or check one term at a time.",
            {"length": length, "limit": check.MAX_LENGTH},
        )
    return answer


_Text = Annotated[str, Field(strict=True, max_length=check.MAX_LENGTH)]
_Row = Annotated[list[_Text], Field(min_length=1, max_length=check.MAX_GRID)]
_Grid = Annotated[list[_Row], Field(min_length=1, max_length=check.MAX_GRID)]


class CheckRequest(BaseModel):
    """A student's answer to one result of the exercise, in the course's plain notation."""

    model_config = ConfigDict(extra="forbid")

    question: _QUESTION = Field(description="the question: 1b, 2a, 2b, 2c, 3a, 3b or 3c")
    quantity: Annotated[str, Field(min_length=1, max_length=40)] = Field(
        description='the result checked, e.g. "A04[0,3]", "A04" (whole), "v_E", "2T3", '
        '"C[0,0]" (see GET /api/check/quantities)'
    )
    answer: Annotated[
        StrictStr | _Grid,
        Field(json_schema_extra={"maxLength": check.MAX_LENGTH}),
        AfterValidator(_bounded),
    ] = Field(
        description=f"the formula in the course's notation, at most {check.MAX_LENGTH} "
        'characters, e.g. "a1*c1 + a2*c12", "2a1 s2 (m2 lG2 + m3 a2)", '
        r'"\frac{1}{2} m_1 l_{G_1}^2 \dot{\theta}_1^2"; for a matrix or a vector checked '
        'whole, its text ("c1, -s1; s1, c1", "\\begin{bmatrix} … \\end{bmatrix}", '
        '"(th1d + th2d + th4d) z0") or an array of rows of entries ([["c1", "-s1"], …])'
    )
    own: dict[Annotated[str, Field(max_length=4)], _Text | _Grid] | None = Field(
        default=None,
        max_length=20,
        description='the student\'s own earlier answers to the factors of a product ("A1", '
        '"A2", "A02"… for ⁰A₂, ⁰A₃, ⁰A₄): a wrong product of them is said consistent',
    )
    lang: Lang = "fr"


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
    kind: str = Field(description="why it could not be read (a key of content/notation.toml)")
    message: str = Field(description="the reason as a sentence (English), HTML-escaped")


class Limits(BaseModel):
    max_length: int = Field(description="longest answer, in characters")
    timeout_s: float = Field(description="time limit of one check, in seconds")
    per_client: int = Field(
        description="most checks one client (address) may have running or waiting at once"
    )


class GridEntry(BaseModel):
    quantity: str = Field(description='the entry\'s quantity id, e.g. "A04[1,2]"')
    label: str
    status: Literal["checked", "invalid", "error"]
    verdict: Literal["right", "wrong"] | None
    hints: list[Hint]
    echo: dict[str, str | None]
    parts: dict[str, str] | None = Field(
        default=None,
        description="a cell of the vector Jacobian: the verdicts of the entries of ⁰J it holds",
    )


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
    grid: list[list[GridEntry]] | None = Field(
        description="for a matrix or vector checked whole: each entry's verdict, row by row"
    )
    consistent: bool = Field(
        description="a wrong product equal to the product of the student's own factors"
    )
    elapsed_ms: float
    limits: Limits


@router.post("/check", response_model=CheckResponse)
def check_answer(request: CheckRequest, http: Request) -> Any:
    """Right or wrong, with a hint when the mistake is recognised, and the answer typeset.

    One check is limited to ``limits.timeout_s`` seconds (the worker running it is killed
    past that, ``status`` is then "timeout"). Each remote address has at most
    ``limits.per_client`` checks running or waiting; one more gets ``status`` "busy" at
    once. An unreadable formula gives ``status`` "invalid" with the reason; an unknown
    quantity, or one of another question, gives 422.
    """
    address = http.client.host if http.client else "unknown"
    return check.check_answer(
        request.question,
        request.quantity,
        request.answer,
        request.lang,
        client=f"api:{address}",
        **({"own": request.own} if request.own else {}),
    )


@router.get("/check/quantities")
def check_quantities(lang: Annotated[Lang, Query()] = "fr") -> dict[str, Any]:
    """The checkable quantities of each question, with their labels, and the notation's help."""
    return check.quantities(lang)
