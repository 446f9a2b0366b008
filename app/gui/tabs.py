"""Every browser tab that connects gets its own :class:`~app.gui.session.Session`."""

from __future__ import annotations

import sys
import threading
import time
import warnings

import viser

from app.check import Checker, check_answer
from app.classroom import Classroom
from app.gui.connection import close_connection, facts_of
from app.gui.guard import drop_misfit_values
from app.gui.scene_cache import scene_of
from app.gui.session import Session
from app.gui.stage import Stage
from app.viser_internals import event_loop

_DROPPED: set[str] = set()


def _dropped_once(label: str) -> None:
    """Log the first value dropped for each control (a hostile tab sends many)."""
    if label not in _DROPPED and len(_DROPPED) < 64:
        _DROPPED.add(label)
        print(f"scara-lab: dropped a GUI value that does not fit {label[:40]!r}", file=sys.stderr)


def install(
    server: viser.ViserServer,
    classroom: Classroom | None = None,
    relay_secret: str | None = None,
    checker: Checker = check_answer,
) -> dict[int, Session]:
    """Give every browser tab that connects its own :class:`Session` (in ``classroom``).

    With ``relay_secret``, a connection that did not come through the relay (someone on
    this machine talking to viser's private port) is closed, and a tab whose handshake
    carried the private instructor link's cookie is the instructor at once.

    viser runs the connect and disconnect callbacks as separate jobs, so a tab that
    closes while its session is being built may be "disconnected" before it has joined:
    it is remembered as gone and never joins."""
    sessions: dict[int, Session] = {}
    gone: set[int] = set()
    # A callback of a tab that is running as the tab closes may still write once (a slider
    # move, a classroom round already under way): viser drops that write and warns. The
    # writes that can be stopped are (Session.closed); the rest are harmless.
    warnings.filterwarnings("ignore", message=r"Queued a \w+ on a closed connection")
    lock = threading.Lock()
    server.gui.configure_theme(show_share_button=False)
    loop = event_loop(server)
    stage = Stage(server.scene, scene_of, loop) if classroom is not None else None
    if classroom is not None and stage is not None:
        classroom.stage = stage
    boot_id = f"{time.time_ns():x}"

    @server.on_client_connect
    def _(client: viser.ClientHandle) -> None:
        facts = facts_of(server, client.client_id, relay_secret)
        if not facts.relayed:
            close_connection(server, client.client_id)
            return
        # A value that cannot be its control's (a string for a slider) never reaches viser.
        drop_misfit_values(client.gui, _dropped_once)
        session = Session(client, classroom, facts, stage, boot_id, checker)
        with lock:
            if client.client_id in gone:
                gone.discard(client.client_id)
                return
            sessions[client.client_id] = session
            if classroom is not None:
                classroom.join(session)
                if facts.instructor:
                    classroom.grant(session)

    @server.on_client_disconnect
    def _(client: viser.ClientHandle) -> None:
        with lock:
            session = sessions.pop(client.client_id, None)
            if session is None:
                gone.add(client.client_id)
            else:
                session.closed = True  # its refreshes, timers and the class stop writing
            if classroom is not None:
                classroom.leave(client.client_id)

    return sessions
