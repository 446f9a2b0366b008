"""The page's address is applied once. viser runs each GUI callback in a thread of its pool,
so the callback queued for an earlier address can run after a later one, and it reads the
channel's current text. Applied again after the student moved on, that text would undo the
move: this is the interleaving, played in order. In-process, so that the test holds the
Session; the tab is a raw websocket."""

from __future__ import annotations

import math
import weakref
from typing import Any

from tests.support.classroom_client import in_process_server, open_tab, run_in_thread

KEY = "address-order-key-0123456789"
WAIT = 20.0


def test_a_late_callback_for_an_address_already_applied_does_not_undo_a_move(
    sessions_built: list[weakref.ref[Any]],
) -> None:
    with in_process_server(KEY) as (url, _room, _viser):

        async def scenario() -> None:
            tab = await open_tab(url, "student")
            try:
                session = sessions_built[-1]()
                assert session is not None
                session.address_told("q=30,0,0,0")  # the page's address, applied
                assert await tab.wait_until(lambda: tab.theta1() == 30.0, WAIT)
                session.set_pose((math.radians(12), 0.0, 0.0, 0.0))  # the student moves on
                assert await tab.wait_until(lambda: tab.theta1() == 12.0, WAIT)
                session.address_told("q=30,0,0,0")  # a callback queued earlier runs late
                assert session.state.q[0] == math.radians(12)
                assert tab.theta1() == 12.0
                session.address_told("q=45,0,0,0")  # a new address is still applied
                assert await tab.wait_until(lambda: tab.theta1() == 45.0, WAIT)
            finally:
                await tab.close()

        run_in_thread(scenario, 120.0, name="address-order")
