"""What a viser client's connection says of the tab: did it come through the relay, from
which address, with the instructor's cookie? The relay (:mod:`app.server.relay`) writes these
headers on its upstream connection; the GUI reads them back here.
"""

from __future__ import annotations

import asyncio
import hmac
from dataclasses import dataclass

import viser

from app.viser_internals import event_loop, live_connection

#: Headers of the relay's upstream connection (written by the relay, read by :func:`facts_of`).
RELAY_HEADER = "X-Scara-Relay"
PEER_HEADER = "X-Scara-Peer"
INSTRUCTOR_HEADER = "X-Scara-Instructor"
#: The cookie the private instructor link sets (HttpOnly: the page cannot read it).


@dataclass(frozen=True)
class Facts:
    """What the relay said of a viser client's connection."""

    relayed: bool
    peer: str = ""
    instructor: bool = False


def facts_of(server: viser.ViserServer, client_id: int, secret: str | None) -> Facts:
    """The relay's headers on ``client_id``'s connection (viser keeps the websockets
    connection of each live client; its handshake request carries them)."""
    if secret is None:  # no relay in front (tests that build viser alone)
        return Facts(relayed=True)
    connection = live_connection(server, client_id)
    request = getattr(connection, "request", None)
    if request is None:
        return Facts(relayed=False)
    given = str(request.headers.get(RELAY_HEADER, ""))
    if not hmac.compare_digest(given.encode(), secret.encode()):
        return Facts(relayed=False)
    return Facts(
        relayed=True,
        peer=str(request.headers.get(PEER_HEADER, ""))[:64],
        instructor=request.headers.get(INSTRUCTOR_HEADER) == "1",
    )


def close_connection(server: viser.ViserServer, client_id: int) -> None:
    """Close a viser client's websocket (a connection that did not come through the relay)."""
    connection = live_connection(server, client_id)
    loop = event_loop(server)
    if connection is not None and loop is not None:
        asyncio.run_coroutine_threadsafe(connection.close(1008, "not through the relay"), loop)
