"""The GUI process keeps open tabs' objects out of the garbage collector's scans, and still
frees a closed tab's (app.server.memory)."""

from __future__ import annotations

import gc
import threading
import time
import weakref

from app.server.memory import ReturnFreedMemory
from tests.support.waiting import wait_until


def test_a_tab_that_opens_is_frozen_and_one_that_closes_is_collected_first() -> None:
    calls: list[str] = []
    runs = threading.Semaphore(0)

    def freeze() -> None:
        calls.append("freeze")
        runs.release()

    returner = ReturnFreedMemory(
        delay=0.1,
        trim=lambda: calls.append("trim"),
        collect=lambda: calls.append("collect"),
        freeze=freeze,
        unfreeze=lambda: calls.append("unfreeze"),
    )
    try:
        for _ in range(5):  # five tabs opening at once: one freeze
            returner.joined()
        assert runs.acquire(timeout=10)
        assert calls == ["freeze"] and returner.runs == 0
        returner.joined()
        returner.poke()  # one opens and one closes: the closed one's cycles are freed first
        assert runs.acquire(timeout=10)
        assert calls == ["freeze", "unfreeze", "collect", "trim", "freeze"]
        assert returner.runs == 1
    finally:
        returner.stop()


def test_without_freezing_a_tab_that_opens_costs_nothing() -> None:
    calls: list[str] = []
    returner = ReturnFreedMemory(delay=0.05, trim=None, collect=lambda: calls.append("collect"))
    try:
        returner.joined()
        time.sleep(0.3)
        assert calls == [] and returner._thread is None
    finally:
        returner.stop()


class _Cycle:
    """An object in a reference cycle: only the garbage collector frees it."""

    def __init__(self) -> None:
        self.me = self


def test_frozen_objects_are_skipped_by_collections_and_freed_once_their_tab_closes() -> None:
    """With the real ``gc``: a cycle that was alive at the freeze survives collections after
    it becomes garbage (the scans skip it: that is the point), and is freed by the run that
    follows a close."""
    returner = ReturnFreedMemory(delay=0.05, trim=None, freeze=gc.freeze, unfreeze=gc.unfreeze)
    try:
        cycle = _Cycle()
        ref = weakref.ref(cycle)
        before = gc.get_freeze_count()
        returner.joined()
        assert wait_until(lambda: gc.get_freeze_count() > before)
        del cycle  # the tab closed: its objects are cyclic garbage, frozen
        gc.collect()
        assert ref() is not None
        returner.poke()
        assert wait_until(lambda: ref() is None)
        assert wait_until(lambda: returner.runs == 1 and gc.get_freeze_count() > 0)
    finally:
        returner.stop()
        gc.unfreeze()
