"""In a large class a follower's readout and sliders are written every few poses, in turn
(the class's shared arm shows every pose: :func:`app.classroom.round_plan`), and nothing is
lost by it:

* the pose received meanwhile is the tab's state, and reaches the readout and the sliders
  when the classroom flushes (the instructor paused);
* a student who starts to move while the readout is behind starts from the instructor's
  latest pose, not from the sliders' earlier one, and the sliders they did not touch are
  brought up to it.

In-process (:func:`tests.support.classroom_client.in_process_server`), so that the test holds the
tab's Session; the tab is a raw websocket client, as a browser connects.
"""

from __future__ import annotations

import asyncio
import math
import weakref
from typing import Any

import pytest

from tests.support.classroom_client import GuiClient, in_process_server, open_tab, run_in_thread

THETA1 = "θ1 (°)"
THETA2 = "θ2 (°)"
WAIT = 20.0


def slider(tab: GuiClient, label: str) -> float:
    return float(tab.gui[tab.find(label, "GuiSliderMessage")]["value"])


def throttled_pose(session: Any, q: tuple[float, ...]) -> None:
    """The instructor's pose ``q``, in a round that is not this follower's turn."""
    session.receive_pose(q, (0.0,) * 4, (0.0,) * 4, readout=False, live=False)


def test_a_throttled_pose_is_the_state_and_reaches_the_tab_on_flush(
    sessions_built: list[weakref.ref[Any]], monkeypatch: pytest.MonkeyPatch
) -> None:
    from app.gui.session import Session

    # A change in the classroom writes a pose left behind (the tab is not on the shared
    # arm); the tab's own joining is one. Wait for it, so that it cannot come after the
    # throttled pose, as it could on a busy machine.
    told: set[int] = set()
    original = Session.classroom_changed

    def classroom_changed(self: Any) -> None:
        original(self)
        told.add(id(self))

    monkeypatch.setattr(Session, "classroom_changed", classroom_changed)
    with in_process_server("follower-readout-key-0123") as (url, _room, _viser):

        async def scenario() -> None:
            tab = await open_tab(url, "follower")
            try:
                session = sessions_built[-1]()
                assert session is not None and tab.theta1() == 0.0
                assert await tab.wait_until(lambda: id(session) in told, WAIT)
                throttled_pose(session, (math.radians(25.0), 0.0, 0.0, 0.0))
                assert session.state.q[0] == pytest.approx(math.radians(25.0))
                await asyncio.sleep(0.5)
                assert tab.theta1() == 0.0 and slider(tab, THETA1) == 0.0  # not written yet
                session.flush()  # the instructor paused
                assert await tab.wait_until(lambda: tab.theta1() == 25.0, WAIT)
                assert await tab.wait_until(lambda: slider(tab, THETA1) == 25.0, WAIT)
                assert not session.follow_me.stale
            finally:
                await tab.close()

        run_in_thread(scenario)


def test_a_student_moving_while_behind_starts_from_the_latest_pose(
    sessions_built: list[weakref.ref[Any]],
) -> None:
    with in_process_server("follower-readout-key-4567") as (url, _room, _viser):

        async def scenario() -> None:
            tab = await open_tab(url, "follower")
            try:
                session = sessions_built[-1]()
                assert session is not None
                # A pose the tab shows, then a later one it does not show yet.
                session.receive_pose((math.radians(10.0), 0.0, 0.0, 0.0), (0.0,) * 4, (0.0,) * 4)
                assert await tab.wait_until(lambda: slider(tab, THETA1) == 10.0, WAIT)
                throttled_pose(session, (math.radians(40.0), 0.0, 0.05, 0.0))
                assert slider(tab, THETA1) == 10.0
                # The student moves θ2: θ1 and d3 are the instructor's latest, not 10° and 0.
                await tab.move(THETA2, 30.0)
                assert await tab.wait_until(
                    lambda: session.state.q[1] == pytest.approx(math.radians(30.0)), WAIT
                )
                q = session.state.q
                assert q[0] == pytest.approx(math.radians(40.0))
                assert q[2] == pytest.approx(0.05)
                assert await tab.wait_until(lambda: slider(tab, THETA1) == 40.0, WAIT)
                assert await tab.wait_until(lambda: tab.theta1() == 40.0, WAIT)
                assert slider(tab, THETA2) == 30.0  # the student's own move is kept
            finally:
                await tab.close()

        run_in_thread(scenario)
