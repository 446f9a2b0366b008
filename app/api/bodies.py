"""Request bodies read with bounds: a JSON object of more than
:data:`app.requests.MAX_KEYS` keys is refused while the body is read (a 422 naming the
body), before pydantic would build one error per unknown key (a 4.7 MB body of 400,000
keys once took 8.8 s and 645 MB to answer with a 36 MB error)."""

from __future__ import annotations

from collections.abc import Callable, Coroutine
from typing import Any

from fastapi import Request, Response
from fastapi.routing import APIRoute

from app.requests import loads


class BoundedJSONRequest(Request):
    """A request whose :meth:`json` is :func:`app.requests.loads`."""

    async def json(self) -> Any:
        if not hasattr(self, "_json"):
            self._json = loads(await self.body())
        return self._json


class BoundedJSONRoute(APIRoute):
    """A route whose JSON body is read by :class:`BoundedJSONRequest` (FastAPI's "custom
    Request and APIRoute class")."""

    def get_route_handler(self) -> Callable[[Request], Coroutine[Any, Any, Response]]:
        handler = super().get_route_handler()

        async def bounded(request: Request) -> Response:
            return await handler(BoundedJSONRequest(request.scope, request.receive))

        return bounded
