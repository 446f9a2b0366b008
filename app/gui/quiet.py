"""Writes by the server that a control's own callback must not take for a user's move.

viser runs a handle's ``on_update`` callbacks when Python sets its ``value``, synchronously,
in the thread that sets it; a panel that writes its own controls wraps the writes in
``with quiet():`` and its callbacks return at once while ``quiet`` is true. It is true in
the writing thread only: a student's move that arrives meanwhile (viser runs the browser's
messages in its own threads) is never taken for the server's write and dropped. Nested
writes keep it true until the outermost one ends, and an exception inside still ends it.

>>> quiet = Quiet()
>>> with quiet():
...     with quiet():
...         pass
...     print(bool(quiet))
True
>>> bool(quiet)
False
"""

from __future__ import annotations

import contextlib
import threading
from collections.abc import Iterator


class Quiet:
    """True while the server writes its own controls (see the module's docstring)."""

    __slots__ = ("_local",)

    def __init__(self) -> None:
        self._local = threading.local()

    def __bool__(self) -> bool:
        return getattr(self._local, "depth", 0) > 0

    @contextlib.contextmanager
    def __call__(self) -> Iterator[None]:
        self._local.depth = getattr(self._local, "depth", 0) + 1
        try:
            yield
        finally:
            self._local.depth -= 1
