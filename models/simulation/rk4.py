"""The classical Runge–Kutta method of order 4: one step, and its region of stability.

One :func:`rk4_step` serves the dynamic integrator and the resolved-rate scenario.
:func:`step_count` gives both the same steps: ``duration`` cut into equal steps no longer
than the one asked for.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Iterable, Sequence

#: ``f(t, y) -> ẏ`` on plain lists of floats.
RightHandSide = Callable[[float, Sequence[float]], list[float]]

#: Two instants closer than this (s) are one: a sample at a step's end, a breakpoint.
TIME_TOLERANCE = 1e-12
#: A duration within this fraction of a whole number of steps takes that number.
STEP_ROUNDING = 1e-9
#: |R(hλ)| up to 1 + this counts as stable (the rounding of R on the boundary).
STABILITY_ROUNDING = 1e-12

#: RK4 is stable for a real negative ``h λ`` down to this value (``|R(hλ)| ≤ 1``).
REAL_STABILITY_LIMIT = 2.785293563405282


def rk4_step(f: RightHandSide, t: float, y: Sequence[float], h: float) -> list[float]:
    """``y(t + h)`` by one classical RK4 step."""
    k1 = f(t, y)
    k2 = f(t + h / 2, [a + h / 2 * b for a, b in zip(y, k1, strict=True)])
    k3 = f(t + h / 2, [a + h / 2 * b for a, b in zip(y, k2, strict=True)])
    k4 = f(t + h, [a + h * b for a, b in zip(y, k3, strict=True)])
    return [
        a + h / 6 * (b + 2 * c + 2 * d + e) for a, b, c, d, e in zip(y, k1, k2, k3, k4, strict=True)
    ]


def step_count(duration: float, step: float) -> tuple[int, float]:
    """(number of steps, step actually taken): equal steps no longer than ``step``."""
    n = max(1, math.ceil(duration / step - STEP_ROUNDING))
    return n, duration / n


def amplification(z: complex) -> float:
    """``|R(z)|``, ``R(z) = 1 + z + z²/2 + z³/6 + z⁴/24``: the growth of one RK4 step on
    ``ẏ = λ y`` with ``z = h λ``."""
    return abs(1 + z + z * z / 2 + z**3 / 6 + z**4 / 24)


def stable_step(rates: Iterable[complex]) -> float:
    """The longest step for which RK4 is stable on every mode ``ẏ = λ y`` of ``rates``
    (``Re λ ≤ 0``; ``math.inf`` when there is none that limits it)."""
    best = math.inf
    for lam in rates:
        size = abs(lam)
        if size == 0 or lam.real > 0:
            continue
        direction = lam / size
        # |R| ≤ 1 holds on [0, ρ] along the ray; ρ ≤ 2√2 (the imaginary axis), ≥ 2.78 (real).
        lo, hi = 0.0, 3.0
        for _ in range(60):
            mid = (lo + hi) / 2
            if amplification(mid * direction) <= 1.0 + STABILITY_ROUNDING:
                lo = mid
            else:
                hi = mid
        best = min(best, lo / size)
    return best


def dominant(rates: Iterable[complex]) -> complex:
    """The mode of largest modulus (0 for none)."""
    return max(rates, key=abs, default=0j)
