"""Values that arrive from a tab's GUI controls, checked on the server.

A browser (or a script speaking viser's protocol) can send any value for any control
of its own tab: NaN, 1e308, a string for a slider. viser casts it to the control's type
and stores it without a range check. Every callback reads its controls through
:func:`clamp`, so a bad value is replaced (by the nearest limit, or by the last good
value when it is not a number at all) and the tab is told, never broken.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass
from typing import Any


@dataclass(frozen=True)
class Clamped:
    """A control's value after the check: ``value`` is finite and in range."""

    value: float
    changed: bool


def clamp(value: object, lower: float, upper: float, fallback: float) -> Clamped:
    """``value`` as a float in ``[lower, upper]``; ``fallback`` if it is not a finite number.

    >>> clamp(42.0, -105.0, 105.0, 0.0)
    Clamped(value=42.0, changed=False)
    >>> clamp(1e308, -105.0, 105.0, 0.0)
    Clamped(value=105.0, changed=True)
    >>> clamp(float("nan"), -105.0, 105.0, 7.0)
    Clamped(value=7.0, changed=True)
    >>> clamp("12", 0.0, 210.0, 0.0)
    Clamped(value=0.0, changed=True)
    """
    if isinstance(value, bool) or not isinstance(value, int | float):
        return Clamped(fallback, True)
    x = float(value)
    if not math.isfinite(x):
        return Clamped(fallback, True)
    if x < lower:
        return Clamped(lower, True)
    if x > upper:
        return Clamped(upper, True)
    return Clamped(x, False)


def finite(*values: object) -> bool:
    """True when every value is a finite real number (e.g. a gizmo's position)."""
    return all(
        isinstance(v, int | float) and not isinstance(v, bool) and math.isfinite(float(v))
        for v in values
    )


def one_of(value: object, choices: tuple[str, ...], fallback: str) -> str:
    """``value`` if it is one of a dropdown's ``choices``, else ``fallback``."""
    return value if isinstance(value, str) and value in choices else fallback


def fits(current: object, value: object) -> bool:
    """Can ``value`` (from a tab) be a value of a control whose value is ``current``? A
    number for a number, text for text, a list of as many numbers for a vector. viser
    casts with the control's type (``float("abc")`` raises inside viser): what does not fit
    is dropped before that.

    >>> fits(30.0, "abc"), fits(30.0, 12), fits("0", "π/2"), fits((0.0, 1.0), [1, 2])
    (False, True, True, True)
    """
    if isinstance(current, bool):
        return isinstance(value, bool)
    if isinstance(current, int | float):
        return isinstance(value, int | float) and not isinstance(value, bool)
    if isinstance(current, str):
        return isinstance(value, str)
    if isinstance(current, tuple):
        return (
            isinstance(value, list | tuple)
            and len(value) == len(current)
            and all(fits(c, v) for c, v in zip(current, value, strict=True))
        )
    return True


def drop_misfit_values(gui: Any, dropped: Callable[[str], None] | None = None) -> None:
    """Put a check before viser's own handling of a tab's GUI updates (``gui``: the tab's
    ``client.gui``): a value that does not :func:`fits` its control is dropped (and
    ``dropped`` told the control's label), so viser never raises on it."""
    from viser import _messages

    handlers = gui._websock_interface._incoming_handlers.get(_messages.GuiUpdateMessage, [])
    original = gui._handle_gui_updates
    if original not in handlers:
        return

    async def checked(client_id: Any, message: Any) -> None:
        handle = gui._gui_input_handle_from_uuid.get(message.uuid)
        updates = message.updates if isinstance(message.updates, dict) else {}
        if handle is not None and "value" in updates:
            if not fits(handle._impl.value, updates["value"]):
                if dropped is not None:
                    dropped(str(getattr(handle, "label", "")))
                return
        await original(client_id, message)

    handlers[handlers.index(original)] = checked
