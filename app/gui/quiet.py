"""Writes by the server that a control's own callback must not take for a user's move.

viser runs a handle's ``on_update`` callbacks when Python sets its ``value``; a panel that
writes its own controls wraps the writes in ``with quiet():`` and its callbacks return at
once while ``quiet`` is true. Nested writes keep it true until the outermost one ends, and
an exception inside still ends it.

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
from collections.abc import Iterator


class Quiet:
    """True while the server writes its own controls (see the module's docstring)."""

    __slots__ = ("_depth",)

    def __init__(self) -> None:
        self._depth = 0

    def __bool__(self) -> bool:
        return self._depth > 0

    @contextlib.contextmanager
    def __call__(self) -> Iterator[None]:
        self._depth += 1
        try:
            yield
        finally:
            self._depth -= 1
