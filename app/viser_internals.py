"""Every private part of viser 1.1.1 that SCARA Lab touches, in one place.

viser has no public API for these, and a viser upgrade may rename or remove any of them:
``tests/app/test_viser_internals.py`` checks each against the installed viser, so an
upgrade that breaks one fails a named test instead of a tab in class.

* :func:`live_connection` — ``ViserServer._websock_server._live_connections``: the websockets
  connection of a client (its handshake headers carry the relay's facts).
* :func:`event_loop` — ``ViserServer._event_loop``: viser's asyncio loop (its own thread).
* :func:`unregister_handlers` — ``WebsockServer._incoming_handlers``: the handlers of client
  messages (the share tunnel's are removed).
* :func:`message_type_names` — ``viser.infra._messages.Message``'s subclasses: every message
  type viser knows.
* :func:`sender_has_taken_all` — ``ClientHandle._websock_connection.get_message_buffer()``: the
  outgoing buffer of a tab (``message_counter`` and ``generator_cursors``).
* :class:`CameraMessage`, :class:`GuiUpdate`, :class:`GizmoUpdate`, :class:`GizmoStart`,
  :class:`GizmoEnd` — msgspec mirrors of the ``viser._messages`` dataclasses the page sends.
"""

from __future__ import annotations

import asyncio
import functools
from collections.abc import Callable, Iterable
from typing import Any

import msgspec
import viser


def live_connection(server: viser.ViserServer, client_id: int) -> Any | None:
    """The websockets connection of viser client ``client_id``, or None once it is gone."""
    return server._websock_server._live_connections.get(client_id)  # type: ignore[attr-defined]


def event_loop(server: viser.ViserServer) -> asyncio.AbstractEventLoop | None:
    """viser's asyncio event loop (it runs in viser's own thread)."""
    return server._event_loop  # type: ignore[attr-defined, no-any-return]


def unregister_handlers(server: viser.ViserServer, message_names: Iterable[str]) -> None:
    """Remove viser's handlers of the client messages named ``message_names``."""
    from viser import _messages

    infra = server._websock_server  # type: ignore[attr-defined]
    for name in message_names:
        message_cls = getattr(_messages, name)
        if message_cls in infra._incoming_handlers:
            infra.unregister_handler(message_cls)


def sender_has_taken_all(client: viser.ClientHandle) -> Callable[[], bool] | None:
    """A test "has viser's sender taken every message queued so far for this tab?", or
    None if this viser's outgoing buffer is not what this module knows (viser 1.1.1:
    ``AsyncMessageBuffer`` with ``message_counter`` and ``generator_cursors``)."""
    connection: Any = getattr(client, "_websock_connection", None)
    get_buffer = getattr(connection, "get_message_buffer", None)
    if get_buffer is None:
        return None
    buffer = get_buffer()
    cursors = getattr(buffer, "generator_cursors", None)
    if not isinstance(cursors, dict) or not hasattr(buffer, "message_counter"):
        return None
    last = int(buffer.message_counter) - 1
    client_id = client.client_id
    return lambda: int(cursors.get(client_id, last)) >= last


# The messages the page sends, field by field as viser's ``_messages.py`` declares them,
# decoded strictly: a missing field, a wrong type or an extra field is not passed on
# (viser's own decoding would raise, and end the tab's connection with a traceback).
class CameraMessage(
    msgspec.Struct, tag_field="type", tag="ViewerCameraMessage", forbid_unknown_fields=True
):
    wxyz: tuple[float, float, float, float]
    position: tuple[float, float, float]
    fov: float
    near: float
    far: float
    image_height: int
    image_width: int
    look_at: tuple[float, float, float]
    up_direction: tuple[float, float, float]


class GuiUpdate(
    msgspec.Struct, tag_field="type", tag="GuiUpdateMessage", forbid_unknown_fields=True
):
    uuid: str
    updates: dict[str, Any]


class GizmoUpdate(
    msgspec.Struct,
    tag_field="type",
    tag="TransformControlsUpdateMessage",
    forbid_unknown_fields=True,
):
    name: str
    wxyz: tuple[float, float, float, float]
    position: tuple[float, float, float]
    owner: str = ""


class GizmoStart(
    msgspec.Struct,
    tag_field="type",
    tag="TransformControlsDragStartMessage",
    forbid_unknown_fields=True,
):
    name: str
    owner: str = ""


class GizmoEnd(
    msgspec.Struct,
    tag_field="type",
    tag="TransformControlsDragEndMessage",
    forbid_unknown_fields=True,
):
    name: str
    owner: str = ""


class Head(msgspec.Struct):
    """Just the type of a client message (other fields are skipped)."""

    type: str = ""


PageMessage = CameraMessage | GuiUpdate | GizmoUpdate | GizmoStart | GizmoEnd
decode_head = msgspec.msgpack.Decoder(Head).decode
decode_page = msgspec.msgpack.Decoder(PageMessage).decode


@functools.cache
def message_type_names() -> frozenset[str]:
    """The names of viser's message types (a dropped one is counted under its name)."""
    from viser.infra._messages import Message

    names: set[str] = set()
    stack = [Message]
    while stack:
        cls = stack.pop()
        for sub in cls.__subclasses__():
            names.add(sub.__name__)
            stack.append(sub)
    return frozenset(names)
