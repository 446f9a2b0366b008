"""Slider moves merged while a tab refreshes: the latest values win, none waits in a queue.

A browser sends moves faster than a tab can recompute and send its panels on two shared
cores. One thread at a time applies the moves of a tab; a move that arrives meanwhile only
marks its group (q, q̇ or q̈) as changed, and the thread that is applying picks the marked
groups up when it is done, reading the sliders' latest values then.
"""

from __future__ import annotations

import threading
from collections.abc import Callable


class MoveCoalescer:
    """Runs ``apply(groups)`` for the groups moved, one thread at a time, merging moves.

    >>> seen = []
    >>> moves = MoveCoalescer(lambda groups: seen.append(sorted(groups)))
    >>> moves.moved("q"); moves.moved("qd")
    >>> seen
    [['q'], ['qd']]
    """

    def __init__(self, apply: Callable[[set[str]], None]) -> None:
        self._apply = apply
        self._lock = threading.Lock()
        self._running = False
        self._dirty: set[str] = set()

    def moved(self, group: str) -> None:
        """``group`` moved: apply it now, or let the thread already applying pick it up."""
        with self._lock:
            self._dirty.add(group)
            if self._running:
                return
            self._running = True
        try:
            while True:
                with self._lock:
                    dirty, self._dirty = self._dirty, set()
                    if not dirty:
                        self._running = False
                        return
                self._apply(dirty)
        except BaseException:
            with self._lock:
                self._running = False
            raise
