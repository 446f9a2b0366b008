"""Each private part of viser that ``app.viser_internals`` touches still exists in the
installed viser, with the shape the app relies on: an upgrade that removes one fails here."""

from __future__ import annotations

import asyncio
import dataclasses
import time
from collections.abc import Iterator

import msgspec
import pytest
import viser
from viser import _messages
from viser.infra._async_message_buffer import AsyncMessageBuffer

from app import viser_internals as vi
from app.server.relay import ALLOWED_MESSAGES
from app.server.viser_server import start_viser


@pytest.fixture(scope="module")
def server() -> Iterator[viser.ViserServer]:
    srv = start_viser()
    yield srv
    srv.stop()


def test_live_connections_is_a_mapping_of_client_ids(server: viser.ViserServer) -> None:
    assert isinstance(server._websock_server._live_connections, dict)  # type: ignore[attr-defined]
    assert vi.live_connection(server, 10**9) is None


def test_the_event_loop_is_viser_s_running_loop(server: viser.ViserServer) -> None:
    loop = vi.event_loop(server)
    assert isinstance(loop, asyncio.AbstractEventLoop)
    deadline = time.monotonic() + 5
    while not loop.is_running() and time.monotonic() < deadline:
        time.sleep(0.01)
    assert loop.is_running()
    assert asyncio.run_coroutine_threadsafe(asyncio.sleep(0, "ran"), loop).result(5) == "ran"


def test_the_share_tunnel_handlers_are_registered_then_removed() -> None:
    srv = start_viser()
    try:
        handlers = srv._websock_server._incoming_handlers  # type: ignore[attr-defined]
        assert _messages.ShareUrlRequest in handlers
        vi.unregister_handlers(srv, ("ShareUrlRequest", "ShareUrlDisconnect"))
        assert _messages.ShareUrlRequest not in handlers
        assert _messages.ShareUrlDisconnect not in handlers
    finally:
        srv.stop()


def test_message_type_names_are_viser_s_message_classes() -> None:
    names = vi.message_type_names()
    assert set(ALLOWED_MESSAGES) <= names
    assert {"ShareUrlRequest", "ShareUrlDisconnect", "GuiUpdateMessage"} <= names
    assert all(hasattr(_messages, name) for name in ALLOWED_MESSAGES)


def test_the_outgoing_buffer_has_a_counter_and_cursors_per_client() -> None:
    fields = {f.name for f in dataclasses.fields(AsyncMessageBuffer)}
    assert {"message_counter", "generator_cursors"} <= fields
    connection_cls = viser.infra.WebsockClientConnection  # type: ignore[attr-defined]
    assert callable(getattr(connection_cls, "get_message_buffer", None))


@pytest.mark.parametrize(
    ("mirror", "name"),
    [
        (vi.CameraMessage, "ViewerCameraMessage"),
        (vi.GuiUpdate, "GuiUpdateMessage"),
        (vi.GizmoUpdate, "TransformControlsUpdateMessage"),
        (vi.GizmoStart, "TransformControlsDragStartMessage"),
        (vi.GizmoEnd, "TransformControlsDragEndMessage"),
    ],
)
def test_each_msgspec_mirror_has_viser_s_fields(mirror: type, name: str) -> None:
    """The mirror decodes exactly the fields viser's dataclass declares, under its tag."""
    viser_fields = [f.name for f in dataclasses.fields(getattr(_messages, name))]
    assert list(mirror.__struct_fields__) == viser_fields
    assert mirror.__struct_config__.tag == name
    message = {"type": name, **dict.fromkeys(viser_fields, None)}
    with pytest.raises(msgspec.ValidationError):  # types are checked: None is not a field's type
        vi.decode_page(msgspec.msgpack.encode(message))
