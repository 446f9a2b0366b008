"""Security headers on every HTTP answer, and a Content-Security-Policy on the two pages.

* ``X-Content-Type-Options: nosniff`` everywhere: a JSON answer that echoes a student's text
  is never read as HTML or a script;
* ``X-Frame-Options: DENY`` and ``frame-ancestors 'none'``: no other site can show the app
  or the key in a frame (and trick a click);
* ``Referrer-Policy: no-referrer``: the address (the tab's state, the instructor link) is
  never sent to another site;
* a Content-Security-Policy on ``/key`` (:data:`KEY_CSP`: nothing but its own inline style,
  its inline fitting script and its embedded font) and on ``/`` (:data:`PAGE_CSP`: viser's
  page is one self-contained file whose bundle is inline, unpacks itself with ``eval`` and
  runs its websocket in a ``blob:`` worker, so scripts may be inline, ``eval`` and ``blob:``;
  but nothing may be loaded from, or sent to, any other origin than the app's own).
"""

from __future__ import annotations

from typing import Any

#: ``/key``: a self-contained page: its inline style and script, its font as data.
KEY_CSP = (
    "default-src 'none'; style-src 'unsafe-inline'; script-src 'unsafe-inline'; "
    "font-src data:; img-src data:; base-uri 'none'; form-action 'none'; "
    "frame-ancestors 'none'"
)
#: ``/``: viser's page (see the module's docstring for why each source is there).
PAGE_CSP = (
    "default-src 'self'; script-src 'self' 'unsafe-inline' 'unsafe-eval' blob:; "
    "worker-src 'self' blob:; style-src 'self' 'unsafe-inline'; "
    "img-src 'self' data: blob:; font-src 'self' data:; connect-src 'self' data: blob:; "
    "media-src 'self' data: blob:; object-src 'none'; base-uri 'none'; form-action 'none'; "
    "frame-ancestors 'none'"
)
_COMMON = (
    (b"x-content-type-options", b"nosniff"),
    (b"x-frame-options", b"DENY"),
    (b"referrer-policy", b"no-referrer"),
)
_CSP = {"/": PAGE_CSP.encode(), "/key": KEY_CSP.encode()}


class SecurityHeaders:
    """ASGI middleware: the headers above on every HTTP response."""

    def __init__(self, app: Any) -> None:
        self.app = app

    async def __call__(self, scope: dict[str, Any], receive: Any, send: Any) -> None:
        if scope["type"] != "http":
            await self.app(scope, receive, send)
            return
        csp = _CSP.get(scope.get("path", ""))

        async def with_headers(message: Any) -> None:
            if message["type"] == "http.response.start":
                names = {k.lower() for k, _v in message.get("headers", [])}
                extra = [(k, v) for k, v in _COMMON if k not in names]
                if csp is not None and b"content-security-policy" not in names:
                    extra.append((b"content-security-policy", csp))
                message = {**message, "headers": [*message.get("headers", []), *extra]}
            await send(message)

        await self.app(scope, receive, with_headers)
