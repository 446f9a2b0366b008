"""A bound on request bodies: anything larger is refused with 413 before it is read whole."""

from __future__ import annotations

import json
from typing import Any

from app.server.memory import ReturnFreedMemory

#: The largest body accepted (bytes). A full 10,000-state batch is about 1.5 MB.
MAX_BODY_BYTES = 8 * 1024 * 1024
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
    """ASGI middleware: 413 for a declared or streamed body over ``limit`` bytes."""

    def __init__(self, app: Any, limit: int = MAX_BODY_BYTES) -> None:
        self.app = app
        self.limit = limit

    async def __call__(self, scope: dict[str, Any], receive: Any, send: Any) -> None:
        if scope["type"] != "http":
            await self.app(scope, receive, send)
            return
        declared = dict(scope.get("headers") or []).get(b"content-length")
        if declared is not None and declared.isdigit() and int(declared) > self.limit:
            await self._refuse(send)
            return
        seen = 0
        refused = False

        async def counted_receive() -> Any:
            nonlocal seen, refused
            message = await receive()
            if message["type"] == "http.request":
                seen += len(message.get("body", b""))
                if seen > self.limit:
                    refused = True
                    return {"type": "http.disconnect"}
            return message

        started = False

        async def guarded_send(message: Any) -> None:
            nonlocal started
            if refused and not started:
                started = True
                await self._refuse(send)
                return
            if refused:
                return
            started = started or message["type"] == "http.response.start"
            await send(message)

        await self.app(scope, counted_receive, guarded_send)
        if refused and not started:
            await self._refuse(send)
        if seen > LARGE_BYTES:
            give_memory_back()

    async def _refuse(self, send: Any) -> None:
        body = json.dumps(
            {
                "detail": [
                    {
                        "loc": ["body"],
                        "msg": f"body: larger than {self.limit // (1024 * 1024)} MiB",
                        "type": "too_large",
                    }
                ]
            }
        ).encode()
        await send(
            {
                "type": "http.response.start",
                "status": 413,
                "headers": [
                    (b"content-type", b"application/json"),
                    (b"content-length", str(len(body)).encode()),
                ],
            }
        )
        await send({"type": "http.response.body", "body": body})
