"""A tab's own move sends its panels before its scene, in a websocket frame of their own
(``app.gui.panels_first``): viser's client applies a frame of GUI messages at once, and
holds a frame with a scene message for the next 3-D frame.

Unit tests of the order with a stand-in client, then the real server: a raw websocket tab
moves θ1 and the frame with the new readout holds GUI messages only, the arm's new pose
coming in a later frame.
"""

from __future__ import annotations

import asyncio
import contextlib
from collections.abc import Iterator
from typing import Any

import pytest

from app.gui import panels_first
from app.gui.panels_first import panels_then_scene
from tests.support.classroom_client import (
    LabServer,
    open_tab,
    run_in_thread,
    running_server,
)


class Buffer:
    """viser 1.1.1's outgoing buffer, as far as the module reads it."""

    def __init__(self, client_id: int) -> None:
        self.message_counter = 0
        self.generator_cursors: dict[int, int] = {client_id: -1}


class Connection:
    def __init__(self, buffer: Buffer) -> None:
        self.buffer = buffer

    def get_message_buffer(self) -> Buffer:
        return self.buffer


class Client:
    """Records atomic blocks, flushes and what was written, in order."""

    client_id = 7

    def __init__(self, readable: bool = True, sender_lag: int = 0) -> None:
        self.log: list[str] = []
        self.buffer = Buffer(self.client_id)
        if readable:
            self._websock_connection = Connection(self.buffer)
        #: How many polls the sender needs before it takes the queued messages.
        self.sender_lag = sender_lag

    @contextlib.contextmanager
    def atomic(self) -> Iterator[None]:
        self.log.append("atomic")
        yield
        self.log.append("end")

    def flush(self) -> None:
        self.log.append("flush")

    def write(self, what: str) -> None:
        self.log.append(what)
        self.buffer.message_counter += 1


def test_the_panels_are_sent_then_the_scene(monkeypatch: pytest.MonkeyPatch) -> None:
    client = Client(sender_lag=3)
    polls = []

    def sleep(_s: float) -> None:  # the sender takes the panels after three polls
        polls.append(1)
        if len(polls) >= client.sender_lag:
            client.buffer.generator_cursors[client.client_id] = client.buffer.message_counter - 1

    monkeypatch.setattr(panels_first.time, "sleep", sleep)
    panels_then_scene(client, lambda: client.write("panels"), lambda: client.write("scene"))
    assert client.log == ["atomic", "panels", "end", "flush", "atomic", "scene", "end", "flush"]
    assert len(polls) == 3  # it waited for the sender, and no longer


def test_nothing_new_to_send_means_no_wait(monkeypatch: pytest.MonkeyPatch) -> None:
    client = Client()
    monkeypatch.setattr(panels_first.time, "sleep", lambda _s: pytest.fail("waited"))
    panels_then_scene(client, lambda: None, lambda: client.write("scene"))
    assert client.log == ["atomic", "end", "flush", "atomic", "scene", "end", "flush"]


def test_an_unreadable_buffer_waits_the_longest_wait_then_sends(
    monkeypatch: pytest.MonkeyPatch,
) -> None:
    client = Client(readable=False)
    slept: list[float] = []
    clock = [0.0]

    def sleep(s: float) -> None:
        slept.append(s)
        clock[0] += s

    monkeypatch.setattr(panels_first.time, "sleep", sleep)
    monkeypatch.setattr(panels_first.time, "monotonic", lambda: clock[0])
    panels_then_scene(client, lambda: client.write("panels"), lambda: client.write("scene"))
    assert client.log[-4:] == ["atomic", "scene", "end", "flush"]
    assert sum(slept) == pytest.approx(panels_first.WAIT_S, abs=panels_first._POLL_S)


# ---- the real server ---------------------------------------------------------------------------
GUI_ONLY = {"GuiUpdateMessage", "GuiRemoveMessage", "NotificationShowMessage"}


@pytest.fixture(scope="module")
def lab() -> Iterator[LabServer]:
    with running_server("ci-panels-first-key-9q2w") as server:
        yield server


def test_a_slider_move_sends_the_readout_before_the_arm(lab: LabServer) -> None:
    async def scenario() -> None:
        tab = await open_tab(lab.ws, "mover")
        try:
            frames: list[list[dict[str, Any]]] = []
            tab.on_frame = lambda _t, messages: frames.append(messages)
            for k, theta1 in enumerate((10.0, 20.5, 31.0)):
                frames.clear()
                await tab.move("θ1 (°)", theta1)
                assert await tab.wait_until(lambda v=theta1: tab.theta1() == v)
                assert await tab.wait_until(lambda: any(_moves_r1(f) for f in frames))
                readout = next(i for i, f in enumerate(frames) if _readout(f))
                arm = next(i for i, f in enumerate(frames) if _moves_r1(f))
                types = {m["type"] for m in frames[readout]}
                assert types <= GUI_ONLY, (k, types)
                assert arm > readout, (k, readout, arm)
        finally:
            await tab.close()

    run_in_thread(lambda: asyncio.wait_for(scenario(), 60.0), 70.0, name="panels-first")


def _readout(messages: list[dict[str, Any]]) -> bool:
    return any(
        'data-testid="readout-q"' in str(m.get("updates", {}).get("content", "")) for m in messages
    )


def _moves_r1(messages: list[dict[str, Any]]) -> bool:
    return any(m.get("name") == "/R0/R1" for m in messages)
