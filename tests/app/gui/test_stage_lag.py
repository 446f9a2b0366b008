"""The shared arm's stage measures how late the GUI's event loop runs (the classroom's plan
slows down on it): a loop held busy is late by at least as long as it is held."""

from __future__ import annotations

import asyncio
import threading
import time

from app.gui.stage import Stage


def test_a_busy_loop_is_late_by_at_least_the_time_it_is_held() -> None:
    loop = asyncio.new_event_loop()
    thread = threading.Thread(target=loop.run_forever, daemon=True)
    thread.start()
    try:
        stage = Stage(scene=None, geometry_of=lambda _s: None, loop=loop)  # type: ignore[arg-type]
        held = threading.Event()

        def hold() -> None:
            held.set()
            time.sleep(1.0)  # a long callback: everything behind it waits

        loop.call_soon_threadsafe(hold)
        assert held.wait(5)
        assert stage.lag() >= 0.5  # (the test itself may start it up to 0.5 s late)
        assert stage.lag(timeout=5.0) < 5.0  # free again: the callback runs
    finally:
        loop.call_soon_threadsafe(loop.stop)
        thread.join(5)
        loop.close()


def test_without_a_loop_there_is_no_lag() -> None:
    stage = Stage(scene=None, geometry_of=lambda _s: None)  # type: ignore[arg-type]
    assert stage.lag() == 0.0
