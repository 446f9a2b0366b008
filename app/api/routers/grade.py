"""``POST /api/grade``: an answer sheet checked and marked (see :mod:`app.instructor.grading`)."""

from __future__ import annotations

import html
import threading
from functools import partial
from typing import Any

from fastapi import APIRouter, Request
from pydantic import BaseModel, Field
from starlette.concurrency import run_in_threadpool

from app import check
from app.api import heavy
from app.api.bodies import BoundedJSONRoute
from app.instructor.grading import CheckCache, Incomplete, Sheet, Verdict, grade

router = APIRouter(prefix="/api", tags=["grade"], route_class=BoundedJSONRoute)

#: Sheets graded at once, all clients together (more: 503 with Retry-After).
MAX_GRADING = 2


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
    student: str | None = Field(description="as sent, HTML-escaped")
    student_id: str | None = Field(description="as sent, HTML-escaped")
    lang: str
    items: list[GradedItem]
    points: dict[str, float] = Field(description="points by question, by hand included")
    by_hand: dict[str, float]
    total: float
    out_of: float
    counts: dict[str, int] = Field(description="items by verdict")
    marking_rule: str


class _Grading:
    """Who is grading now: one sheet per client, :data:`MAX_GRADING` in all."""

    def __init__(self) -> None:
        self.lock = threading.Lock()
        self.clients: set[str] = set()

    def admit(self, client: str) -> str | None:
        """None if admitted, else who is busy ("client" or "server")."""
        with self.lock:
            if client in self.clients:
                return "client"
            if len(self.clients) >= MAX_GRADING:
                return "server"
            self.clients.add(client)
            return None

    def leave(self, client: str) -> None:
        with self.lock:
            self.clients.discard(client)


_GRADING = _Grading()


@router.post("/grade", response_model=GradeResponse, responses=heavy.RESPONSES)
async def grade_sheet(sheet: Sheet, http: Request) -> Any:
    """Check every answer of a sheet ("check my answer", the same CPU-time limit per check)
    and mark it by the marking rule of ``content/marking.toml``: ``items`` in the order sent,
    each with its verdict (right, wrong, invalid when it cannot be read, unknown for a result
    that does not exist, unchecked when the check went over its limit), ``points`` by
    question, ``total`` and ``out_of`` (16). Unknown or unreadable answers are reported,
    never refused; points by hand above the rule's are a 422.

    A sheet is graded completely or not at all: when the server is too busy to check every
    answer, the answer is 503 with ``Retry-After``, never a mark with answers left unchecked.
    One sheet per client at a time (another: 429), within the client's fair share of the
    checker."""
    client = heavy.client_of(http)
    who = _GRADING.admit(client)
    if who is not None:
        return heavy.busy(who, "busy: a sheet is being graded; try again when it is done")
    try:
        checker = partial(check.check_answer, client=client)
        cache = CheckCache(
            checker, parallel=check.CLIENT_LIMIT, stopping=lambda: check.pool().closed
        )
        graded = await run_in_threadpool(grade, sheet, None, None, cache)
    except Incomplete:
        return heavy.busy("server", "busy: the sheet could not be checked completely now")
    finally:
        _GRADING.leave(client)
    for name in ("student", "student_id"):  # escaped as each answer is
        if graded[name] is not None:
            graded[name] = html.escape(graded[name], quote=True)
    return graded
