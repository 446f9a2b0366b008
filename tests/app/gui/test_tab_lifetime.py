"""A closed tab leaves nothing behind: its Session is freed, the class forgets it, and the
server gives the freed memory back (:mod:`app.server.memory`).

In-process: :func:`app.server.serve.build` (viser, the relay, the classroom) served by uvicorn in a
thread, and tabs over raw websockets through the relay as a browser connects. Each Session
is sessions_built through a weak reference.
"""

from __future__ import annotations

import gc
import threading
import time
import weakref
from collections.abc import Awaitable, Callable, Iterator
from typing import Any

import pytest

from app.classroom import Classroom
from app.server.memory import ReturnFreedMemory
from tests.support.classroom_client import in_process_server, open_tab, run_in_thread
from tests.support.waiting import wait_until

CYCLES = 50


@pytest.fixture
def classroom_server() -> Iterator[tuple[str, Classroom, Any]]:
    with in_process_server("tab-lifetime-key-0123456789") as served:
        yield served


def _run(scenario: Callable[[], Awaitable[None]], limit: float = 240.0) -> None:
    run_in_thread(scenario, limit, name="tab-lifetime-scenario")


def test_closed_tabs_leave_no_session_behind(
    classroom_server: tuple[str, Classroom, Any], sessions_built: list[weakref.ref[Any]]
) -> None:
    url, room, viser_server = classroom_server

    async def cycles() -> None:
        for k in range(CYCLES):
            tab = await open_tab(url, f"tab-{k}")
            if k % 2:  # every other one vanishes (TCP reset) instead of closing politely
                tab.abort()
            await tab.close()

    _run(cycles)
    assert len(sessions_built) == CYCLES
    # viser runs the disconnect callbacks as jobs of its own: wait for them.
    assert wait_until(lambda: not viser_server.get_clients() and not room.members, 20.0)

    def alive() -> list[weakref.ref[Any]]:
        gc.collect()
        return [r for r in sessions_built if r() is not None]

    # A callback still running when the last tab left (the class telling its members, a
    # GUI job of a tab that just closed) holds its Session until it returns: wait for the
    # jobs to end. A Session that something keeps is still there after the wait.
    if not wait_until(lambda: not alive(), 20.0):
        kept = [r() for r in alive()]
        holders = sorted({type(h).__name__ for x in kept for h in gc.get_referrers(x)})
        pytest.fail(
            f"{len(kept)} of {CYCLES} closed tabs' Sessions are still referenced, by {holders}"
        )
    assert room.instructors == set() and room.student_count() == 0


def test_an_open_tab_keeps_its_session(
    classroom_server: tuple[str, Classroom, Any], sessions_built: list[weakref.ref[Any]]
) -> None:
    """The check above can see a Session that is kept: an open tab's is."""
    url, room, _ = classroom_server

    async def scenario() -> None:
        tab = await open_tab(url, "staying")
        gc.collect()
        assert len(sessions_built) == 1 and sessions_built[0]() is not None
        assert room.student_count() == 1
        await tab.close()

    _run(scenario)


def test_freed_memory_is_given_back_once_per_burst_of_closes() -> None:
    calls: list[str] = []
    done = threading.Event()

    def trim() -> None:
        calls.append("trim")
        done.set()

    returner = ReturnFreedMemory(delay=0.2, trim=trim, collect=lambda: calls.append("collect"))
    try:
        for _ in range(20):  # twenty tabs closing at once
            returner.poke()
        assert done.wait(10)
        time.sleep(0.4)  # nothing else pending: no second run
        assert calls == ["collect", "trim"]
        assert returner.runs == 1
        done.clear()
        returner.poke()  # a later close: another run
        assert done.wait(10)
        assert calls == ["collect", "trim", "collect", "trim"]
    finally:
        returner.stop()


def test_the_real_trim_runs_on_this_system() -> None:
    """On glibc ``malloc_trim(0)`` is found and answers 0 or 1; elsewhere there is none."""
    from app.server import memory

    trim = memory._glibc_trim()
    if trim is None:
        import platform

        assert platform.libc_ver()[0] != "glibc"
        return
    assert trim() in (0, 1)
