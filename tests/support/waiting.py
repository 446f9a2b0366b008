"""Waiting, in tests, for something another thread does."""

from __future__ import annotations

import time
from collections.abc import Callable


def wait_until(predicate: Callable[[], object], timeout: float = 10.0, poll: float = 0.02) -> bool:
    """Whether ``predicate()`` became true within ``timeout`` s (asked every ``poll`` s, and
    once more at the end)."""
    deadline = time.monotonic() + timeout
    while time.monotonic() < deadline:
        if predicate():
            return True
        time.sleep(poll)
    return bool(predicate())
