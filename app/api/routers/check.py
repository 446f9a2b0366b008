"""``POST /api/check`` ("Check my answer") and ``GET /api/check/quantities``."""

from __future__ import annotations

import asyncio
from typing import Annotated, Any, Literal

from fastapi import APIRouter, Query, Request
from fastapi.responses import JSONResponse
from pydantic import AfterValidator, BaseModel, ConfigDict, Field
from pydantic_core import PydanticCustomError

from app import check
from app.api import heavy
from app.api.bodies import BoundedJSONRoute

_QUESTION = Literal["1b", "2a", "2c", "3a", "3b", "3c"]


router = APIRouter(prefix="/api", tags=["check"], route_class=BoundedJSONRoute)


def _bounded(answer: str) -> str:
    """An answer of at most ``check.MAX_LENGTH`` characters, else a 422 with a sentence."""
    if len(answer) > check.MAX_LENGTH:
        raise PydanticCustomError(
            "string_too_long",
            "answer: too long ({length} characters); at most {limit} are read. Shorten it, "
            "for example by factoring, or check one term at a time.",
            {"length": len(answer), "limit": check.MAX_LENGTH},
        )
    return answer


class CheckRequest(BaseModel):
    """A student's answer to one result of the exercise, in the course's plain notation."""

    model_config = ConfigDict(extra="forbid")

    question: _QUESTION = Field(description="the question: 1b, 2a, 2c, 3a, 3b or 3c")
    quantity: Annotated[str, Field(min_length=1, max_length=40)] = Field(
        description='the result checked, e.g. "A04[0,3]", "2T3", "C[0,0]" '
        "(see GET /api/check/quantities)"
    )
    answer: Annotated[
        str,
        Field(strict=True, json_schema_extra={"maxLength": check.MAX_LENGTH}),
        AfterValidator(_bounded),
    ] = Field(
        description=f"the formula in the course's notation, at most {check.MAX_LENGTH} "
        'characters, e.g. "a1*c1 + a2*c12", "2a1 s2 (m2 lG2 + m3 a2)", '
        r'"\frac{1}{2} m_1 l_{G_1}^2 \dot{\theta}_1^2"'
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
    kind: str = Field(description="why it could not be read (a key of content/notation.toml)")
    message: str = Field(description="the reason as a sentence (English), HTML-escaped")


class Limits(BaseModel):
    max_length: int = Field(description="longest answer, in characters")
    timeout_s: float = Field(description="time limit of one check, in seconds")
    per_client: int = Field(
        description="most checks one client (address) may have running or waiting at once"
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
    elapsed_ms: float
    limits: Limits


@router.post("/check", response_model=CheckResponse, responses=heavy.RESPONSES)
async def check_answer(request: CheckRequest, http: Request) -> Any:
    """Right or wrong, with a hint when the mistake is recognised, and the answer typeset.

    One check is limited to ``limits.timeout_s`` seconds (the worker running it is killed
    past that, ``status`` is then "timeout"). Each remote address has at most
    ``limits.per_client`` jobs (checks, simulations, batches) running or waiting; one more
    gets ``status`` "busy" at once, with HTTP 429 and ``Retry-After`` (503 when the server's
    queue is full). An unreadable formula gives ``status`` "invalid" with the reason; an unknown
    quantity, or one of another question, gives 422.
    """
    loop = asyncio.get_running_loop()
    done: asyncio.Future[dict[str, Any]] = loop.create_future()

    def answered(response: dict[str, Any]) -> None:
        loop.call_soon_threadsafe(heavy.settle, done, response)

    check.submit_check(
        request.question,
        request.quantity,
        request.answer,
        request.lang,
        heavy.client_of(http),
        answered,
    )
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
def check_quantities(lang: Annotated[Literal["fr", "en"], Query()] = "fr") -> dict[str, Any]:
    """The checkable quantities of each question, with their labels, and the notation's help."""
    return check.quantities(lang)
