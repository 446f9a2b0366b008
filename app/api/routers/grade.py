"""``POST /api/grade``: an answer sheet checked and marked (see :mod:`app.instructor.grading`)."""

from __future__ import annotations

import html
import threading
from collections.abc import Callable
from functools import partial
from typing import Any

from fastapi import APIRouter, Request
from pydantic import BaseModel, Field
from starlette.concurrency import run_in_threadpool

from app import check
from app.api import heavy, progress
from app.api.bodies import BoundedJSONRoute
from app.instructor.grading import CheckCache, Incomplete, grade
from app.instructor.marking import load_marking_rule, mark
from app.instructor.sheet import Sheet, Verdict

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


_BUSY_SHEET = "busy: a sheet is being graded; try again when it is done"
_INCOMPLETE = "busy: the sheet could not be checked completely now"


def _escaped(graded: dict[str, Any]) -> dict[str, Any]:
    for name in ("student", "student_id"):  # escaped as each answer is
        if graded[name] is not None:
            graded[name] = html.escape(graded[name], quote=True)
    return graded


def _cache(client: str, gone: threading.Event | None = None) -> CheckCache:
    """The checks of one sheet, within ``client``'s share; they stop with the server, or
    when the client that asked for a progress stream leaves."""
    checker = partial(check.check_answer, client=client)
    return CheckCache(
        checker,
        parallel=check.CLIENT_LIMIT,
        stopping=lambda: check.pool().closed or (gone is not None and gone.is_set()),
    )


@router.post(
    "/grade",
    response_model=GradeResponse,
    responses={
        **heavy.RESPONSES,
        200: {
            "content": {
                progress.NDJSON: {
                    "schema": {"type": "string"},
                    "example": '{"progress":{"done":0,"total":60}}\n…\n{"result":{…}}\n',
                }
            },
            "description": "the marks; with `Accept: application/x-ndjson`, the progress as "
            "JSON lines, then the marks (`result`) or an `error`",
        },
    },
)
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
    checker.

    With ``Accept: application/x-ndjson`` the answer is a stream of JSON lines:
    ``{"progress": {"done": n, "total": N}}`` as the answers are checked (``N``: the sheet's
    answers), then ``{"result": …}`` (the marks, as above) or ``{"error": {"status": 503,
    "detail": …}}``. A client that leaves stops its grading."""
    client = heavy.client_of(http)
    who = _GRADING.admit(client)
    if who is not None:
        return heavy.busy(who, _BUSY_SHEET)
    if progress.wants_progress(http):
        try:
            mark([], dict(sheet.by_hand), load_marking_rule())  # a 422 before any 200
        except ValueError:
            _GRADING.leave(client)
            raise
        gone = threading.Event()

        def work(step: Callable[[], None]) -> dict[str, Any]:
            try:
                graded = grade(sheet, None, None, _cache(client, gone), step)
            except Incomplete:
                detail = [{"loc": [], "msg": _INCOMPLETE, "type": "busy"}]
                return {"error": {"status": 503, "detail": detail}}
            finally:
                _GRADING.leave(client)
            return {"result": GradeResponse.model_validate(_escaped(graded)).model_dump()}

        return progress.progress_response(work, len(sheet.answers), gone)
    try:
        graded = await run_in_threadpool(grade, sheet, None, None, _cache(client))
    except Incomplete:
        return heavy.busy("server", _INCOMPLETE)
    finally:
        _GRADING.leave(client)
    return _escaped(graded)
