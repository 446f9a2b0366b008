"""The websocket relay between a browser tab and the private viser server, and its guards.

FastAPI serves the public address; viser listens on a private loopback port. Every
tab's websocket comes in here and is relayed to viser, so this is where a hostile
message is stopped before viser sees it:

* **Origin.** A browser always sends the page's origin with a websocket. Only the
  app's own origins (the addresses it listens on) and those the instructor adds
  with ``--allow-origin`` are accepted, so a foreign web page a student has open
  cannot join the class as a tab. A client that sends no Origin is not a browser
  page (a script can forge any header anyway) and is let through.
* **Message types.** The page sends a handful of viser message types (the camera,
  GUI values, the gizmo). Anything else — viser's ``ShareUrlRequest`` first of all,
  which would open a public tunnel — is dropped and counted. So is a text frame, a
  frame that is not msgpack, and a GUI update that touches anything but ``value``.
* **Facts for the app.** The relay tells viser, in headers of its own upstream
  connection, who the tab is: the client's address, whether its handshake carried a
  valid instructor cookie, and a per-process secret that proves the connection came
  through the relay. :func:`facts_of` reads them back for a viser client.
"""

from __future__ import annotations

import asyncio
import contextlib
import math
import secrets
import sys
import threading
from collections import Counter
from collections.abc import Callable, Iterable
from dataclasses import dataclass, field
from typing import Any

import msgspec
import viser
import websockets
from fastapi import FastAPI, WebSocket, WebSocketDisconnect
from websockets.asyncio.client import ClientConnection

from app.gui.connection import INSTRUCTOR_HEADER, PEER_HEADER, RELAY_HEADER
from app.viser_internals import (
    CameraMessage,
    GizmoUpdate,
    GuiUpdate,
    decode_head,
    decode_page,
    message_type_names,
    unregister_handlers,
)

#: What viser's own page (viser/client/src) sends in SCARA Lab: the camera (the first
#: one makes viser build the tab), GUI values and button clicks, the gizmo at E.
ALLOWED_MESSAGES: frozenset[str] = frozenset(
    {
        "ViewerCameraMessage",
        "GuiUpdateMessage",
        "TransformControlsUpdateMessage",
        "TransformControlsDragStartMessage",
        "TransformControlsDragEndMessage",
    }
)

INSTRUCTOR_COOKIE = "scara_lab_instructor"


def _scalar_or_vector(value: Any) -> bool:
    if isinstance(value, bool | int | float | str) or value is None:
        return True
    return (
        isinstance(value, list)
        and len(value) <= 16
        and all(isinstance(v, bool | int | float) for v in value)
    )


def _finite(*values: float) -> bool:
    return all(math.isfinite(v) for v in values)


#: Deepest nesting of maps and arrays a page's message may have (the camera: 2).
MAX_DEPTH = 8


def _too_deep(data: bytes) -> bool:
    """True if the msgpack ``data`` nests maps or arrays deeper than :data:`MAX_DEPTH`
    (read without decoding: a map nested 2,000 deep would exhaust the decoder's recursion).
    A frame that is not well-formed msgpack is left to the decoder to refuse."""
    pending = [1]  # items still to read at each open level
    i, n = 0, len(data)
    while i < n and pending:
        b = data[i]
        i += 1
        pending[-1] -= 1
        size = 0
        container = 0
        if b <= 0x7F or b >= 0xE0 or b in (0xC0, 0xC2, 0xC3):
            pass
        elif 0x80 <= b <= 0x8F:
            container = 2 * (b & 0x0F)
        elif 0x90 <= b <= 0x9F:
            container = b & 0x0F
        elif 0xA0 <= b <= 0xBF:
            size = b & 0x1F
        elif b in (0xCC, 0xD0):
            size = 1
        elif b in (0xCD, 0xD1):
            size = 2
        elif b in (0xCA, 0xCE, 0xD2):
            size = 4
        elif b in (0xCB, 0xCF, 0xD3):
            size = 8
        elif b in (0xD4, 0xD5, 0xD6, 0xD7, 0xD8):
            size = 1 + (1, 2, 4, 8, 16)[b - 0xD4]
        elif b in (0xC4, 0xD9):
            size = 1 + (data[i] if i < n else 0)
        elif b in (0xC5, 0xDA):
            size = 2 + int.from_bytes(data[i : i + 2], "big")
        elif b in (0xC6, 0xDB):
            size = 4 + int.from_bytes(data[i : i + 4], "big")
        elif b in (0xC7, 0xC8, 0xC9):
            width = {0xC7: 1, 0xC8: 2, 0xC9: 4}[b]
            size = width + 1 + int.from_bytes(data[i : i + width], "big")
        elif b in (0xDC, 0xDE):
            count = int.from_bytes(data[i : i + 2], "big")
            i += 2
            container = count * (2 if b == 0xDE else 1)
        elif b in (0xDD, 0xDF):
            count = int.from_bytes(data[i : i + 4], "big")
            i += 4
            container = count * (2 if b == 0xDF else 1)
        else:
            return False
        i += size
        if container:
            pending.append(container)
            if len(pending) > MAX_DEPTH + 1:
                return True
        while pending and pending[-1] == 0:
            pending.pop()
    return False


def judge(data: bytes | str | None) -> str | None:
    """Judge one websocket frame from a tab.

    Parameters
    ----------
    data : bytes, str or None
        The frame as received (a text frame is a str).

    Returns
    -------
    str or None
        None if the frame may go to viser, else why it is dropped (a counter's name).
    """
    if not isinstance(data, bytes):
        return "text frame"
    if _too_deep(data):
        return "nested too deeply"
    try:
        kind = decode_head(data).type
    except (msgspec.DecodeError, msgspec.ValidationError, RecursionError):
        return "not a viser message"
    if kind not in ALLOWED_MESSAGES:
        return kind if kind in message_type_names() else "unknown message type"
    try:
        message = decode_page(data)
    except (msgspec.DecodeError, msgspec.ValidationError, RecursionError):
        return f"malformed {kind}"
    if isinstance(message, GuiUpdate):
        if set(message.updates) != {"value"}:
            return "GuiUpdateMessage other than a value"
        if not _scalar_or_vector(message.updates["value"]):
            return "GuiUpdateMessage with a structured value"
    elif isinstance(message, CameraMessage):
        numbers = (*message.wxyz, *message.position, *message.look_at, *message.up_direction)
        if not _finite(*numbers, message.fov, message.near, message.far):
            return "ViewerCameraMessage with a value that is not finite"
    elif isinstance(message, GizmoUpdate) and not _finite(*message.wxyz, *message.position):
        return "TransformControlsUpdateMessage with a value that is not finite"
    return None


@dataclass
class RelayPolicy:
    """Who may connect and what is passed on, with counts of what was refused."""

    #: Accepted ``Origin`` values (scheme://host[:port]), compared exactly.
    origins: frozenset[str]
    #: True when ``token`` is a valid instructor token (classroom mode), else False.
    instructor_token_ok: Callable[[str], bool] = lambda _token: False
    secret: str = field(default_factory=lambda: secrets.token_urlsafe(32))
    dropped: Counter[str] = field(default_factory=Counter)
    refused_origins: int = 0
    _lock: threading.Lock = field(default_factory=threading.Lock)

    def origin_ok(self, origin: str | None) -> bool:
        return origin is None or origin.rstrip("/").lower() in self.origins

    def count_drop(self, reason: str, peer: str) -> None:
        """Count a dropped frame; the first of each kind is logged (on standard error)."""
        with self._lock:
            first = reason not in self.dropped
            self.dropped[reason] += 1
        if first:
            print(
                f"scara-lab: dropped a websocket message from {peer or 'unknown'}: {reason} "
                "(not sent by the app's page; further ones are counted)",
                file=sys.stderr,
                flush=True,
            )

    def count_refused_origin(self, origin: str | None, peer: str) -> None:
        """Count a websocket refused for its origin; the first is logged (on standard error)."""
        with self._lock:
            self.refused_origins += 1
            first = self.refused_origins == 1
        if first:
            print(
                f"scara-lab: refused a websocket from a foreign page ({origin!r:.80}, "
                f"{peer}); --allow-origin adds an origin",
                file=sys.stderr,
                flush=True,
            )

    def summary(self) -> str:
        """One line for the log at shutdown: what was refused."""
        with self._lock:
            parts = [f"{n} × {reason}" for reason, n in self.dropped.most_common()]
            origins = self.refused_origins
        dropped = ", ".join(parts) if parts else "none"
        return f"websocket messages dropped: {dropped}; foreign origins refused: {origins}"

    def stats(self) -> dict[str, Any]:
        with self._lock:
            return {"dropped": dict(self.dropped), "refused_origins": self.refused_origins}


def origins_for(hosts: Iterable[str], port: int, extra: Iterable[str] = ()) -> frozenset[str]:
    """Return the origins of the app's own pages.

    Parameters
    ----------
    hosts : iterable of str
        The host names and addresses the app is reached by.
    port : int
        The port it listens on.
    extra : iterable of str
        Origins added with ``--allow-origin``.

    Returns
    -------
    frozenset of str
        ``http://h:port`` and ``https://h:port`` for each host (without the port for 80 and
        443), and ``extra``, lower case.
    """
    out: set[str] = set()
    for host in hosts:
        shown = f"[{host}]" if ":" in host and not host.startswith("[") else host
        for scheme in ("http", "https"):
            out.add(f"{scheme}://{shown}:{port}".lower())
            if (scheme, port) in (("http", 80), ("https", 443)):
                out.add(f"{scheme}://{shown}".lower())
    out.update(o.rstrip("/").lower() for o in extra)
    return frozenset(out)


def _upstream_headers(ws: WebSocket, policy: RelayPolicy, peer: str) -> dict[str, str]:
    """What the relay tells viser of the tab: the secret, its address, an instructor's cookie."""
    token = ws.cookies.get(INSTRUCTOR_COOKIE, "")
    return {
        RELAY_HEADER: policy.secret,
        PEER_HEADER: peer,
        INSTRUCTOR_HEADER: "1" if token and policy.instructor_token_ok(token) else "0",
    }


async def _browser_to_viser(
    ws: WebSocket, upstream: ClientConnection, policy: RelayPolicy, peer: str
) -> None:
    """Pass the tab's frames on, dropping (and counting) those :func:`judge` refuses."""
    while True:
        message = await ws.receive()
        if message["type"] == "websocket.disconnect":
            return
        data = message.get("bytes")
        if data is None:
            data = message.get("text")
        reason = judge(data)
        if reason is not None or not isinstance(data, bytes):
            policy.count_drop(reason or "text frame", peer)
            continue
        await upstream.send(data)


async def _viser_to_browser(ws: WebSocket, upstream: ClientConnection) -> None:
    async for data in upstream:
        if isinstance(data, bytes):
            await ws.send_bytes(data)
        else:
            await ws.send_text(data)


async def _pump(ws: WebSocket, upstream: ClientConnection, policy: RelayPolicy, peer: str) -> None:
    """Relay both ways until either side closes, then close both."""
    tasks = [
        asyncio.create_task(_browser_to_viser(ws, upstream, policy, peer)),
        asyncio.create_task(_viser_to_browser(ws, upstream)),
    ]
    try:
        await asyncio.wait(tasks, return_when=asyncio.FIRST_COMPLETED)
    except (WebSocketDisconnect, websockets.ConnectionClosed):
        pass
    finally:
        for task in tasks:
            task.cancel()
        with contextlib.suppress(Exception):
            await upstream.close()
        with contextlib.suppress(Exception):
            await ws.close()


def attach_relay(api: FastAPI, viser_port: int | Callable[[], int], policy: RelayPolicy) -> None:
    """Relay the websocket at ``/`` to viser, through ``policy``.

    Parameters
    ----------
    api : FastAPI
        The application serving the public address.
    viser_port : int or callable
        viser's loopback port, or a function giving the GUI process's port at the time a
        tab connects (a restarted GUI process listens on a new one; 0 while none listens).
    policy : RelayPolicy
        The origins accepted, the instructor's token and the counts of what was refused.
    """
    upstream_port = viser_port if callable(viser_port) else lambda: viser_port

    @api.websocket("/")
    async def relay(ws: WebSocket) -> None:
        peer = ws.client.host if ws.client else ""
        origin = ws.headers.get("origin")
        if not policy.origin_ok(origin):
            policy.count_refused_origin(origin, peer)
            await ws.close(code=1008)  # before the handshake: the browser gets a 403
            return
        protocols = [p.strip() for p in ws.headers.get("sec-websocket-protocol", "").split(",")]
        protocols = [p for p in protocols if p]
        port = upstream_port()
        try:
            if not port:
                raise OSError("the GUI is starting")
            upstream = await websockets.connect(
                f"ws://127.0.0.1:{port}",
                subprotocols=protocols or None,  # type: ignore[arg-type]
                additional_headers=_upstream_headers(ws, policy, peer),
                proxy=None,  # loopback: never through a proxy from the environment
                max_size=None,
                compression=None,
            )
        except OSError:
            await ws.close(code=1011)
            return
        await ws.accept(subprotocol=upstream.subprotocol)
        await _pump(ws, upstream, policy, peer)


def disable_share_tunnel(server: viser.ViserServer) -> None:
    """Make viser's share tunnel impossible.

    No handler is left for its request messages, and the method that opens it refuses
    (hiding the share button only hides the button).

    Parameters
    ----------
    server : viser.ViserServer
        The GUI's server.
    """
    unregister_handlers(server, ("ShareUrlRequest", "ShareUrlDisconnect"))

    def refuse(*_args: object, **_kwargs: object) -> None:
        return None

    server.request_share_url = refuse  # type: ignore[method-assign]
