"""``POST /api/check`` ("Check my answer") and ``GET /api/check/quantities``."""

from __future__ import annotations

import asyncio
from typing import Annotated, Any, Literal

from fastapi import APIRouter, Query, Request
from fastapi.responses import JSONResponse
from pydantic import AfterValidator, BaseModel, ConfigDict, Field
from pydantic_core import PydanticCustomError
from starlette.concurrency import run_in_threadpool

from app import check
from app.api import heavy
from app.api.bodies import BoundedJSONRoute
from app.check import dh
from content import Lang
from models.answers.questions import QUESTION_IDS, QuestionId
from models.errors import FieldError

router = APIRouter(prefix="/api", tags=["check"], route_class=BoundedJSONRoute)


def _bounded(answer: str | list[Any]) -> str | list[Any]:
    """An answer of at most ``check.MAX_LENGTH`` characters, else a 422 with a sentence (a
    grid, a whole matrix or a DH table, is judged by its check: "invalid", too long)."""
    length = len(answer) if isinstance(answer, str) else 0  # a grid: its check says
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

    question: QuestionId = Field(description=f"the question: {', '.join(QUESTION_IDS)}")
    quantity: Annotated[str, Field(min_length=1, max_length=40)] = Field(
        description='the result checked, e.g. "A04[0,3]", "A04" (whole), "v_E", "2T3", '
        '"C[0,0]", "dh_table" (see GET /api/check/quantities)'
    )
    answer: Annotated[
        str | list[Any],
        Field(json_schema_extra={"maxLength": check.MAX_LENGTH}),
        AfterValidator(_bounded),
    ] = Field(
        description=f"the formula in the course's notation, at most {check.MAX_LENGTH} "
        'characters, e.g. "a1*c1 + a2*c12", "2a1 s2 (m2 lG2 + m3 a2)", '
        r'"\frac{1}{2} m_1 l_{G_1}^2 \dot{\theta}_1^2"; for a matrix or a vector checked '
        'whole, its text ("c1, -s1; s1, c1", "\\begin{bmatrix} … \\end{bmatrix}", '
        '"(th1d + th2d + th4d) z0") or an array of rows of entries ([["c1", "-s1"], …]); '
        'for "dh_table" (question 1a), the table: 4 rows of 4 strings α, a, θ, d (lengths '
        'in mm), e.g. [["0", "a1", "θ1", "0"], ["π", "a2", "θ2", "0"], ["π", "0", "0", "d3"], '
        '["π", "0", "θ4", "d4"]]'
    )
    own: dict[Annotated[str, Field(max_length=4)], _Text | _Grid] | None = Field(
        default=None,
        max_length=20,
        description='the student\'s own earlier answers to the factors of a product ("A1", '
        '"A2", "A02"… for ⁰A₂, ⁰A₃, ⁰A₄): a wrong product of them is said consistent',
    )
    lang: Lang = "fr"
    q: list[float] | None = Field(
        default=None,
        description='for "dh_table": the joint values [θ1, θ2, d3, θ4] (rad, rad, m, rad) '
        "at which the student's frames are given (default 0)",
    )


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
    message: str = Field(
        description="the reason as a sentence in the request's language (plain text: escape "
        "it before putting it into a page)"
    )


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


class DHProblem(BaseModel):
    row: int = Field(description="1 to 4")
    column: Literal["alpha", "a", "theta", "d"] | None
    rule: str = Field(description="the rule broken (a key of [rule.*] in content/dh_table.toml)")
    message: str = Field(description="the sentence, HTML-escaped")


class DHChoice(BaseModel):
    code: str = Field(description="the free choice (a key of [choice.*] in content/dh_table.toml)")
    message: str = Field(description="the sentence, HTML-escaped")


class DHError(BaseModel):
    kind: str
    row: int | None
    column: Literal["alpha", "a", "theta", "d"] | None
    message: str = Field(description="the reason as a sentence (English), HTML-escaped")


class DHEcho(BaseModel):
    cells: list[list[str]] | None = Field(description="the cells as typed, HTML-escaped")


class DHCheckResponse(BaseModel):
    """The check of a DH table (quantity "dh_table" of question 1a)."""

    question: Literal["1a"]
    quantity: Literal["dh_table"]
    label: Label
    lang: str
    status: Literal["checked", "invalid", "timeout", "busy", "error"]
    verdict: Literal["right", "wrong"] | None
    convention: Literal["figure", "other"] | None = Field(
        description='"figure": the figure\'s variables; "other": a valid DH table whose '
        "variables differ (the message says how); None when wrong or not checked"
    )
    choices: list[DHChoice]
    problems: list[DHProblem]
    frames: list[list[list[float]]] | None = Field(
        description="the student's frames R1′…R4′ in R0 at q, 4×4 each (m)"
    )
    q: list[float]
    message: str
    hint: str | None
    hints: list[Hint]
    echo: DHEcho
    error: DHError | None
    elapsed_ms: float
    limits: Limits


@router.post("/check", response_model=DHCheckResponse | CheckResponse, responses=heavy.RESPONSES)
async def check_answer(request: CheckRequest, http: Request) -> Any:
    """Right or wrong, with a hint when the mistake is recognised, and the answer typeset.

    One check is limited to ``limits.timeout_s`` seconds (the worker running it is killed
    past that, ``status`` is then "timeout"). Each client (address, or the instructor's
    cookie) has at most ``limits.per_client`` jobs (checks, simulations, batches) running or
    waiting; one more gets ``status`` "busy" at once, with HTTP 429 and ``Retry-After``
    (503 when the server's queue is full). An unreadable formula gives ``status`` "invalid"
    with the reason; an unknown quantity, or one of another question, gives 422.

    The quantity "dh_table" (question 1a) takes a table, 4 rows of 4 strings, and answers
    ``convention``, ``choices``, ``problems`` and the student's ``frames`` at ``q``; a row
    that is not 4 strings, or a cell that cannot be read, gets ``status`` "invalid" with a
    sentence naming the row and the column.
    """
    client = heavy.client_of(http)
    if request.quantity == dh.QUANTITY or request.question == dh.QUESTION:
        if (request.question, request.quantity) != (dh.QUESTION, dh.QUANTITY):
            raise FieldError(
                "quantity", f'quantity: question {dh.QUESTION} has one quantity, "{dh.QUANTITY}"'
            )
        return await run_in_threadpool(
            dh.check_dh_table, request.answer, request.lang, request.q, client
        )
    loop = asyncio.get_running_loop()
    done: asyncio.Future[dict[str, Any]] = loop.create_future()

    def answered(response: dict[str, Any]) -> None:
        loop.call_soon_threadsafe(heavy.settle, done, response)

    # The body as the check layer's value (the same fields, and who asks).
    asked = check.AnswerToCheck(
        request.question, request.quantity, request.answer, request.lang, client, request.own
    )
    check.submit_check(asked, answered)
    body = await done
    who = body.pop("busy", None)
    if who is not None:  # the same body, with the status and Retry-After of app.api.heavy
        return JSONResponse(
            CheckResponse.model_validate(body).model_dump(mode="json"),
            status_code=429 if who == "client" else 503,
            headers={"Retry-After": str(check.RETRY_AFTER_S)},
        )
    return body


@router.get("/check/quantities")
def check_quantities(lang: Annotated[Lang, Query()] = "fr") -> dict[str, Any]:
    """The checkable quantities of each question, with their labels, and the notation's help."""
    return check.quantities(lang)
