"""A move's panels leave before its scene, in a websocket frame of their own.

viser's client (1.1.1, ``MessageHandler``) applies a websocket frame made only of GUI
messages as soon as it arrives, but holds any frame with a scene message, and everything
queued behind it, for the next 3-D frame. In software WebGL a 3-D frame costs tens of
milliseconds, and the DOM change it carries is painted one more frame later. So a tab's
own move sends its panels (readout, live matrices) first, on their own, and its scene
just after: the student reads the new numbers one 3-D frame sooner, and the arm moves in
the frame that paints them.

Separate frames need viser's sender to have taken the panels' messages before the scene's
are queued (inside ``client.atomic()`` it takes nothing, and it would put both in one
window). :func:`panels_then_scene` waits for that, at most :data:`WAIT_S`, reading the
tab's outgoing buffer; where that buffer cannot be read (another viser), it waits
:data:`WAIT_S`. Either way, the worst case is the former behaviour: one frame for both.
"""

from __future__ import annotations

import time
from collections.abc import Callable

import viser

from app.viser_internals import sender_has_taken_all

#: Longest wait (s) for viser's sender to take the panels' messages.
WAIT_S = 0.004
_POLL_S = 0.0002


def panels_then_scene(
    client: viser.ClientHandle,
    write_panels: Callable[[], None],
    write_scene: Callable[[], None],
) -> None:
    """Write the panels and send them, then the scene (see the module's docstring).

    Not for use inside an outer ``client.atomic()`` (nothing leaves until it ends: the
    wait would only be lost); there, write both in that one batch."""
    with client.atomic():
        write_panels()
    client.flush()
    taken = sender_has_taken_all(client)
    deadline = time.monotonic() + WAIT_S
    while time.monotonic() < deadline and not (taken is not None and taken()):
        time.sleep(_POLL_S)
    with client.atomic():
        write_scene()
    client.flush()
