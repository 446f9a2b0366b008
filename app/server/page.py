"""The page people open: viser's client with SCARA Lab's scripts, and the instructor's link.

viser's page is served at ``/`` by FastAPI (with SCARA Lab's scripts and CSS inlined),
its websocket relayed to viser (:mod:`app.server.relay`); ``/instructor?token=…`` is the
private link printed at start.
"""

from __future__ import annotations

import json
from collections.abc import Callable
from importlib import resources
from pathlib import Path

from fastapi import FastAPI, Response
from fastapi.responses import HTMLResponse, PlainTextResponse, RedirectResponse

from app.html.style import page_css
from app.i18n import t
from app.server.relay import INSTRUCTOR_COOKIE, RelayPolicy, attach_relay
from content import LANGUAGES

__all__ = ["PAGE_SCRIPTS", "attach_instructor_link", "attach_viser", "viser_client_html"]

#: SCARA Lab's scripts in the page, run before viser's bundle (which starts at
#: DOMContentLoaded): the 3-D canvas's quality on software WebGL, arrow keys on a slider
#: kept from viser's camera controls, the hidden inputs by which the page tells the server
#: something (``channel.js``, before the two that use it), the address, a number field left
#: with text, names and announcements for a keyboard and a screen reader; and first the
#: connection (an address with a fragment, "reconnecting").
PAGE_SCRIPTS = (
    "static/connection.js",
    "static/render_quality.js",
    "static/slider_keys.js",
    "static/channel.js",
    "static/address.js",
    "static/number_guard.js",
    "static/a11y.js",
)
#: Where ``connection.js`` takes its texts (content/ui.toml, in both languages).
_CONNECTION_TEXTS = "/*SCARA_CONNECTION_TEXTS*/"


def viser_client_html() -> str:
    """viser's self-contained client page (no request leaves the server), with SCARA Lab's
    scripts (:data:`PAGE_SCRIPTS`: ``connection.js``, a URL with a fragment connects and a
    lost connection says "reconnecting"; ``render_quality.js``, a lighter canvas where WebGL is
    software; ``slider_keys.js``, an arrow key on a slider does not turn the camera;
    ``channel.js``, the hidden text inputs that the next two type into;
    ``address.js``, the address follows the tab's state; ``number_guard.js``, a number field
    left with text that is not a number gets its value back, and the tab a notice;
    ``a11y.js``, names, keyboard and screen reader), and SCARA Lab's CSS
    (:func:`app.html.style.page_css`: contrast, focus)."""
    build = Path(str(resources.files("viser"))) / "client" / "build" / "index.html"
    page = build.read_text(encoding="utf-8")
    head = page.find("</head>")
    if head < 0:
        return page
    static = resources.files("app")
    texts = json.dumps({lang: t("connection_reconnecting", lang) for lang in LANGUAGES})
    texts = texts.replace("<", "\\u003c")  # inside a <script>: never a tag
    scripts = "".join(
        "<script>\n"
        + static.joinpath(name).read_text("utf-8").replace(_CONNECTION_TEXTS, texts + " ||")
        + "\n</script>\n"
        for name in PAGE_SCRIPTS
    )
    return page[:head] + f"<style>{page_css()}</style>\n" + scripts + page[head:]


def attach_viser(api: FastAPI, viser_port: int | Callable[[], int], policy: RelayPolicy) -> None:
    """Serve viser's page at ``/``, and relay its websocket there: the parameters are those
    of :func:`~app.server.relay.attach_relay`, which this calls."""
    page = viser_client_html()

    @api.get("/", include_in_schema=False)
    def index() -> HTMLResponse:
        return HTMLResponse(page)

    attach_relay(api, viser_port, policy)


def attach_instructor_link(api: FastAPI, token_ok: Callable[[str], bool]) -> None:
    """Serve ``GET /instructor?token=…``, the private link printed at start.

    With the right token it sets an HttpOnly cookie (this browser only, until it closes)
    and goes to the app, whose tab is then the instructor's; with any other token it is a
    plain 404.

    Parameters
    ----------
    api : FastAPI
        The application.
    token_ok : callable
        True for the link's token (compared in constant time).
    """

    @api.get("/instructor", include_in_schema=False)
    def instructor(token: str = "") -> Response:
        if not token_ok(token):
            return PlainTextResponse("Not found", status_code=404)
        response = RedirectResponse("/", status_code=303)
        response.set_cookie(INSTRUCTOR_COOKIE, token, httponly=True, samesite="strict", path="/")
        response.headers["Cache-Control"] = "no-store"
        response.headers["Referrer-Policy"] = "no-referrer"
        return response
