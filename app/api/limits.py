"""Bounds on request bodies: anything larger is refused with 413 before it is read whole,
and a body that has not arrived whole within :data:`BODY_TIMEOUT_S` of its headers is
answered 408 and its connection closed (a client trickling a body holds no more than a
socket, and that for a bounded time; the body is read in the event loop, no worker waits
for it)."""

from __future__ import annotations

import asyncio
import json
from typing import Any

from starlette.requests import ClientDisconnect

from app.server.memory import ReturnFreedMemory

#: The largest body accepted (bytes). A full 10,000-state batch is about 1.5 MB.
MAX_BODY_BYTES = 8 * 1024 * 1024
#: Seconds for a request's body to arrive whole, from the app's first read of it (its
#: headers are complete by then: :mod:`app.server.connections`). The largest body in that
#: time is 420 KB/s: a classroom network's worst is well above it.
BODY_TIMEOUT_S = 20.0
#: After a request or a response of this many bytes, the memory freed is given back to the
#: system (a moment later: :mod:`app.server.memory`), as after a tab closes.
LARGE_BYTES = 1024 * 1024

_returner: ReturnFreedMemory | None = None


def give_memory_back() -> None:
    """Soon collect and trim this process's freed memory (bursts share one trim)."""
    global _returner
    if _returner is None:
        _returner = ReturnFreedMemory()
    _returner.poke()


class BodySizeLimit:
    """ASGI middleware: 413 for a declared or streamed body over ``limit`` bytes; 408 (and
    the connection closed) for a body not whole within ``timeout_s``."""

    def __init__(
        self, app: Any, limit: int = MAX_BODY_BYTES, timeout_s: float = BODY_TIMEOUT_S
    ) -> None:
        self.app = app
        self.limit = limit
        self.timeout_s = timeout_s

    async def __call__(self, scope: dict[str, Any], receive: Any, send: Any) -> None:
        if scope["type"] != "http":
            await self.app(scope, receive, send)
            return
        declared = dict(scope.get("headers") or []).get(b"content-length")
        if declared is not None and declared.isdigit() and int(declared) > self.limit:
            await self._refuse(send, 413)
            return
        seen = 0
        refused: int | None = None  # the status answered instead of the app's
        deadline: float | None = None
        whole = False
        gone = False  # the client left before its body was whole

        async def counted_receive() -> Any:
            nonlocal seen, refused, deadline, whole, gone
            if whole:  # after the body, only a disconnect can come: no deadline
                return await receive()
            loop = asyncio.get_running_loop()
            deadline = deadline or loop.time() + self.timeout_s
            try:
                message = await asyncio.wait_for(receive(), max(0.0, deadline - loop.time()))
            except TimeoutError:
                refused = 408
                return {"type": "http.disconnect"}
            gone = gone or message["type"] == "http.disconnect"
            if message["type"] == "http.request":
                seen += len(message.get("body", b""))
                whole = not message.get("more_body", False)
                if seen > self.limit:
                    refused = 413
                    return {"type": "http.disconnect"}
            return message

        started = False

        async def guarded_send(message: Any) -> None:
            nonlocal started
            if refused is not None and not started:
                started = True
                await self._refuse(send, refused)
                return
            if refused is not None:
                return
            started = started or message["type"] == "http.response.start"
            await send(message)

        try:
            await self.app(scope, counted_receive, guarded_send)
        except ClientDisconnect:
            if refused is None and not gone:
                raise
            # The body ended early: refused here, or the client left (nobody to answer).
        if refused is not None and not started:
            await self._refuse(send, refused)
        if seen > LARGE_BYTES:
            give_memory_back()

    async def _refuse(self, send: Any, status: int) -> None:
        if status == 408:
            msg, kind = f"body: not whole within {self.timeout_s:g} s", "too_slow"
        else:
            msg, kind = f"body: larger than {self.limit // (1024 * 1024)} MiB", "too_large"
        body = json.dumps({"detail": [{"loc": ["body"], "msg": msg, "type": kind}]}).encode()
        headers = [
            (b"content-type", b"application/json"),
            (b"content-length", str(len(body)).encode()),
        ]
        if status == 408:  # the rest of the body may still come: the connection ends
            headers.append((b"connection", b"close"))
        await send({"type": "http.response.start", "status": status, "headers": headers})
        await send({"type": "http.response.body", "body": body})
