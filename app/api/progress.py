"""A long request's progress as a stream of JSON lines (``application/x-ndjson``), for a
client that asks for it with ``Accept: application/x-ndjson``.

The lines: ``{"progress": {"done": n, "total": N}}`` first with ``done`` 0, then after each
step; the last is ``{"result": …}`` (what the plain JSON answer would hold) or ``{"error":
{"status": 503, "detail": […]}}`` (what it would have answered instead, once 200 is sent).
The work runs in a thread of its own; a client that leaves sets ``gone``, which the work
reads to stop early.
"""

from __future__ import annotations

import asyncio
import json
import threading
from collections.abc import AsyncIterator, Callable
from typing import Any

from fastapi import Request
from fastapi.responses import StreamingResponse

from app.threads import start_daemon

#: The media type of a progress stream.
NDJSON = "application/x-ndjson"

#: ``work(step)`` calls ``step()`` after each step and returns the final line's object
#: (``{"result": …}`` or ``{"error": …}``).
Work = Callable[[Callable[[], None]], dict[str, Any]]


def wants_progress(request: Request) -> bool:
    """The client asked for a progress stream (``Accept: application/x-ndjson``)."""
    return NDJSON in request.headers.get("accept", "")


def _line(value: dict[str, Any]) -> bytes:
    return json.dumps(value, ensure_ascii=False, separators=(",", ":")).encode() + b"\n"


async def _lines(
    events: asyncio.Queue[dict[str, Any] | None], total: int, gone: threading.Event
) -> AsyncIterator[bytes]:
    done = 0
    try:
        yield _line({"progress": {"done": done, "total": total}})
        while True:
            event = await events.get()
            if event is not None:
                yield _line(event)
                return
            done += 1
            yield _line({"progress": {"done": min(done, total), "total": total}})
    finally:
        gone.set()  # a client that left stops the work; one that got the end changes nothing


def progress_response(work: Work, total: int, gone: threading.Event) -> StreamingResponse:
    """Start ``work`` in a thread (now: it ends, and frees what it holds, even if the stream
    is never read) and answer 200 with the stream of its progress over ``total`` steps."""
    loop = asyncio.get_running_loop()
    events: asyncio.Queue[dict[str, Any] | None] = asyncio.Queue()

    def post(event: dict[str, Any] | None) -> None:
        try:
            loop.call_soon_threadsafe(events.put_nowait, event)
        except RuntimeError:  # the loop closed (the server stopped)
            pass

    def run() -> None:
        try:
            final = work(lambda: post(None))
        except Exception as exc:  # the stream must end with a line, whatever happened
            final = {"error": {"status": 500, "detail": [{"msg": type(exc).__name__}]}}
        post(final)

    start_daemon(run, "scara-progress")
    return StreamingResponse(
        _lines(events, total, gone), media_type=NDJSON, headers={"Cache-Control": "no-store"}
    )
