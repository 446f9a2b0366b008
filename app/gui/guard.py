"""Values that arrive from a tab's GUI controls, checked on the server.

A browser (or a script speaking viser's protocol) can send any value for any control
of its own tab: NaN, 1e308, a string for a slider. viser casts it to the control's type
and stores it without a range check. Every callback reads its controls through
:func:`clamp`, so a bad value is replaced (by the nearest limit, or by the last good
value when it is not a number at all) and the tab is told, never broken.
"""

from __future__ import annotations

import math
from dataclasses import dataclass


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
