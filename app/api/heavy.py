"""The API's side of the fair scheduler (:mod:`app.check.pool`): who a request is, and a
heavy job's outcome as an HTTP response.

A request's *client* is the student behind it: the instructor when it carries the private
link's cookie, else its address. One share per client covers the checks, simulations,
batches and graded sheets it asks for, from the API and from its tabs alike. Over the
share: 429 with ``Retry-After``; the server's queue full: 503 with ``Retry-After``. The
job runs in a worker process and the event loop that relays the class's websockets only
awaits it.
"""

from __future__ import annotations

import asyncio
from collections.abc import AsyncIterator
from typing import Any

from fastapi import Request
from fastapi.responses import JSONResponse, Response, StreamingResponse

from app.api.limits import LARGE_BYTES, give_memory_back
from app.api.schemas import error_body
from app.check import RETRY_AFTER_S, pool
from app.check.fair import Ticket
from app.check.spool import Spooled
from app.server.relay import INSTRUCTOR_COOKIE

#: CPU seconds (in the worker) one simulation or one batch may use.
SIMULATE_CPU_S = 30.0
BATCH_CPU_S = 30.0


#: The answers of a heavy endpoint besides 200, for its OpenAPI description.
RESPONSES: dict[int | str, dict[str, Any]] = {
    422: {"description": "a request that does not validate: the field named in `detail`"},
    429: {"description": "busy: this client's share is in use (see `Retry-After`)"},
    503: {"description": "busy: the server's queue is full, or it is stopping (`Retry-After`)"},
}


def settle(future: asyncio.Future[Any], value: Any) -> None:
    """Set ``future``'s result unless it is done (the request went away meanwhile: a
    spooled answer's file is closed)."""
    if not future.done():
        future.set_result(value)
        return
    answer = value[1][1] if value[0] == "ok" and isinstance(value[1], tuple) else None
    if isinstance(answer, Spooled):
        answer.close()


async def _streamed(answer: Spooled) -> AsyncIterator[bytes]:
    """A spooled answer, chunk by chunk: the main process never holds it whole (a read of
    a file the worker has just written, from the page cache: microseconds)."""
    try:
        for chunk in answer.chunks():
            yield chunk
    finally:
        answer.close()
        if answer.size > LARGE_BYTES:
            give_memory_back()


def client_of(request: Request) -> str:
    """Return who a request counts against.

    Returns
    -------
    str
        ``"instructor"`` (the private link's cookie) or ``"addr:<client address>"``.
    """
    token = request.cookies.get(INSTRUCTOR_COOKIE, "")
    policy = getattr(request.app.state, "relay", None)
    if token and policy is not None and policy.instructor_token_ok(token):
        return "instructor"
    return f"addr:{request.client.host if request.client else 'unknown'}"


def busy(who: str, message: str | None = None) -> JSONResponse:
    """Answer that the checker is busy, with ``Retry-After``.

    Parameters
    ----------
    who : str
        ``"client"``: this client's share is used (429); else the server is full (503).
    message : str or None
        The sentence, when not the default one.

    Returns
    -------
    JSONResponse
        The API's error shape, type ``busy``.
    """
    code = 429 if who == "client" else 503
    text = message or (
        "busy: you already have work running; try again when it is done"
        if who == "client"
        else "busy: the server is full; try again in a moment"
    )
    body = {"detail": [{"loc": [], "msg": text, "type": "busy"}]}
    return JSONResponse(body, status_code=code, headers={"Retry-After": str(RETRY_AFTER_S)})


#: How often (s) a request waiting for its job is polled for a client that left.
DISCONNECT_POLL_S = 0.1


async def _cancel_when_gone(request: Request, ticket: Ticket) -> None:
    """A client that leaves stops its job (its worker is stopped, or its turn given up)."""
    while not ticket.done.is_set():
        if await request.is_disconnected():
            pool().cancel(ticket)
            return
        await asyncio.sleep(DISCONNECT_POLL_S)


async def run_job(request: Request, job: str, args: tuple[Any, ...], cpu_s: float) -> Response:
    """Run a heavy job for the request's client, in the worker processes.

    Parameters
    ----------
    request : Request
        The request (its client, and whether it is still there: a client that leaves
        stops its job).
    job : str
        A job of :mod:`app.check.jobs`.
    args : tuple
        Its arguments.
    cpu_s : float
        Its CPU-time limit (s).

    Returns
    -------
    Response
        The job's JSON; a 422 (``invalid``, a :class:`~models.errors.FieldError` at its
        field, or over its CPU limit); or busy (429, 503).
    """
    loop = asyncio.get_running_loop()
    done: asyncio.Future[tuple[str, Any]] = loop.create_future()

    def answered(outcome: tuple[str, Any]) -> None:
        loop.call_soon_threadsafe(settle, done, outcome)

    ticket = pool().submit(job, args, cpu_s, client_of(request), on_done=answered)
    watcher = asyncio.ensure_future(_cancel_when_gone(request, ticket))
    try:
        status, result = await done
    finally:
        watcher.cancel()
    if status == "limit":
        return busy("client")
    if status in ("busy", "error"):
        return busy("server")
    if status == "timeout":
        return JSONResponse(
            error_body("body", f"body: more than {cpu_s:g} s of computation; ask for less"),
            status_code=422,
        )
    kind, payload = result
    if kind == "ok" and isinstance(payload, Spooled):
        headers = {"Content-Length": str(payload.size)}
        return StreamingResponse(_streamed(payload), media_type="application/json", headers=headers)
    if kind == "ok":
        if len(payload) > LARGE_BYTES:
            give_memory_back()  # once it is sent
        return Response(payload, media_type="application/json")
    if kind == "invalid":
        return JSONResponse({"detail": payload}, status_code=422)
    if kind == "field_error":
        field, message = payload
        return JSONResponse(error_body(str(field), str(message)), status_code=422)
    return JSONResponse(error_body("body", str(payload)), status_code=422)
