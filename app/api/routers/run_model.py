"""``POST /api/check/run-model``: a student's τ₁…τ₄ (3c) run as a forward model beside the
true one ("Run my model")."""

from __future__ import annotations

import asyncio
from typing import Annotated, Any, Literal

from fastapi import APIRouter, Request
from fastapi.responses import JSONResponse
from pydantic import BaseModel, ConfigDict, Field

from app import check
from app.api import heavy
from app.api.bodies import BoundedJSONRoute
from app.check import run_model
from app.requests import Rates4, Vector4
from content import Lang
from models.answers.student_model import DEFAULT_QD

router = APIRouter(prefix="/api", tags=["check"], route_class=BoundedJSONRoute)

_Text = Annotated[str, Field(strict=True, max_length=check.MAX_LENGTH)]
_Row = Annotated[list[_Text], Field(min_length=1, max_length=check.MAX_GRID)]
_Grid = Annotated[list[_Row], Field(min_length=1, max_length=check.MAX_GRID)]


class RunModelRequest(BaseModel):
    """The student's τ₁…τ₄, or their B and C, and the state the run starts from."""

    model_config = ConfigDict(extra="forbid")

    tau: Annotated[list[_Text], Field(min_length=4, max_length=4)] | None = Field(
        default=None,
        description="τ1 … τ4 in the course's notation (the names H11 … H44 and G1 … G4 "
        'allowed, as in "check my answer"), e.g. "H11*th1dd + H12*th2dd + H14*th4dd '
        '- a1*s2*(m2*lG2 + m3*a2)*(th2d^2 + 2*th1d*th2d)"; or give B and C instead',
    )
    B: _Text | _Grid | None = Field(
        default=None,
        description="instead of tau, with C: the course's B (4×4, τ_i's coefficients of "
        'θ̇1², θ̇2², ḋ3², θ̇4²), as a whole matrix is checked ("0 & -k & 0 & 0; …", '
        "a bmatrix, or rows of texts); b = B [q̇²] + C [q̇q̇] and H is the true H of 3(a)",
    )
    C: _Text | _Grid | None = Field(
        default=None,
        description="with B: the course's C (4×6, τ_i's coefficients of θ̇1θ̇2, θ̇1ḋ3, "
        "θ̇1θ̇4, θ̇2ḋ3, θ̇2θ̇4, ḋ3θ̇4; C[0,0] is C₁₁₂)",
    )
    H: _Text | _Grid | None = Field(
        default=None,
        description="optional, with B and C: the student's H (4×4, as 3(a)); absent or "
        '"": the true H',
    )
    q: Vector4 | None = Field(
        default=None, description="the start pose [θ1, θ2, d3, θ4] (rad, rad, m, rad; default 0)"
    )
    qd: Rates4 | None = Field(
        default=None,
        description="the start velocity (rad/s, m/s); zero or absent: "
        f"{list(DEFAULT_QD)}, so that there is motion",
    )
    lang: Lang = "fr"


class RunNote(BaseModel):
    code: Literal["default_qd", "held", "theta3", "stopped"]
    text: str = Field(description="the sentence, HTML-escaped")


class RunError(BaseModel):
    kind: Literal[
        "unreadable",
        "vector",
        "not_affine",
        "singular",
        "too_complex",
        "wrong_shape",
        "acceleration",
    ]
    field: str = Field(
        description='the τ that cannot be read ("tau.0" is τ1), or "tau"; for B and C, '
        '"B" (the whole: its size) or "C.0.0" (an entry, 0-based row and column)'
    )
    message: str = Field(description="the reason as a sentence (plain text)")


class RunEnergy(BaseModel):
    student: list[float | None]
    true: list[float | None]


class RunDrift(BaseModel):
    student: float | None = Field(description="largest |E(t) − E(0)| of the student's run (J)")
    true: float | None = Field(description="the same for the true model (J)")
    relative: float | None = Field(description="the student's drift over E(0)")


class RunLimits(BaseModel):
    timeout_s: float
    per_client: int
    duration_s: float


class RunModelResponse(BaseModel):
    status: Literal["ran", "invalid", "timeout", "busy", "error"]
    message: str = Field(description="the sentence to show, HTML-escaped")
    conserves: bool | None = Field(description="the student's model keeps T + V as the true one")
    notes: list[RunNote]
    error: RunError | None
    t: list[float | None] | None = Field(description="s")
    energy: RunEnergy | None = Field(description="T + V (J) with the true H, V = 0 (g = 0)")
    work: list[float | None] | None = Field(
        description="work of the efforts that make the arm follow the student's model (J)"
    )
    drift: RunDrift | None
    q0: list[float] | None
    qd0: list[float] | None
    default_qd: bool | None
    held: list[int] | None = Field(description="joints (0-based) the student's τ does not drive")
    elapsed_ms: float
    limits: RunLimits


@router.post("/check/run-model", response_model=RunModelResponse, responses=heavy.RESPONSES)
async def run_my_model(request: RunModelRequest, http: Request) -> Any:
    """Run the student's τ₁…τ₄ as a model, ``q̈ = H⁻¹(τ − b)`` (H: the coefficients of q̈;
    b: the rest at q̈ = 0), or their B and C (``b = B [q̇²] + C [q̇q̇]``, H the true one:
    exactly one of ``tau`` and ``B`` with ``C``), in free motion with g = 0 for
    ``limits.duration_s`` from ``q``, beside the true model; answer the energy T + V of both
    (with the true H) and its drift.

    Limited like a check (``limits.timeout_s`` of CPU in a worker, the client's share: 429
    or 503 with ``Retry-After`` when busy). A τ that cannot make a model gives ``status``
    "invalid" and ``error.field``; a body that does not validate, 422 naming the field.
    """
    loop = asyncio.get_running_loop()
    done: asyncio.Future[dict[str, Any]] = loop.create_future()

    def answered(response: dict[str, Any]) -> None:
        loop.call_soon_threadsafe(heavy.settle, done, response)

    run = request.model_dump(exclude={"lang"})  # the model (tau, or B and C) and q, q̇
    asked = check.AnswerToCheck(
        run_model.QUESTION, run_model.QUANTITY, run, request.lang, heavy.client_of(http)
    )
    run_model.submit_run_model(asked, answered)
    body = await done
    who = body.pop("busy", None)
    if who is not None:
        return JSONResponse(
            RunModelResponse.model_validate(body).model_dump(mode="json"),
            status_code=429 if who == "client" else 503,
            headers={"Retry-After": str(check.RETRY_AFTER_S)},
        )
    return body
