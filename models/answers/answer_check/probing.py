"""Numeric probing: the values of expressions at a few random configurations.

The probes find the hints (a sign, a factor, a term, a variable…); they decide a verdict
alone only when the exact test cannot conclude (roots, absolute values, an answer too
large to expand). The configurations are drawn once, with a fixed seed, so the same
answer always gets the same hints.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Mapping
from fractions import Fraction

import numpy as np
import sympy as sp

from models.answers.answer_check.exact import ANGLES
from models.derivation import symbols as s

#: Number of random configurations of the numeric probes.
PROBES = 8

_RANGES: dict[sp.Symbol, tuple[float, float]] = {
    s.theta1: (-math.pi, math.pi),
    s.theta2: (-math.pi, math.pi),
    s.theta4: (-math.pi, math.pi),
    s.d3: (-0.6, 0.6),
    s.a1: (0.2, 1.5),
    s.a2: (0.2, 1.5),
    s.d4: (-0.8, 0.8),
    s.m1: (0.5, 3.0),
    s.m2: (0.5, 3.0),
    s.m3: (0.5, 3.0),
    s.lG1: (0.2, 1.5),
    s.lG2: (0.2, 1.5),
    s.I4: (0.1, 2.0),
    s.g: (5.0, 15.0),
}
for _x in s.qd:
    _RANGES[_x] = (-2.0, 2.0)
for _x in s.qdd:
    _RANGES[_x] = (-4.0, 4.0)

#: The symbols an answer may contain (every name of the notation).
ALL_SYMBOLS: tuple[sp.Symbol, ...] = tuple(_RANGES)
#: The symbols that vary with time: q, q̇, q̈ (a constant of V may not depend on them).
JOINT_SYMBOLS: tuple[sp.Symbol, ...] = (*s.q, *s.qd, *s.qdd)
#: A symbol and the one a student may write in its place (θ for θ̇, θ̇ for θ̈…).
COUNTERPART = {
    **{q: v for q, v in zip(s.q, s.qd, strict=True)},
    **{v: q for q, v in zip(s.q, s.qd, strict=True)},
    **{v: a for v, a in zip(s.qd, s.qdd, strict=True)},
    **{a: v for v, a in zip(s.qd, s.qdd, strict=True)},
}

_UNARY: dict[type, Callable[[np.ndarray], np.ndarray]] = {
    sp.sin: np.sin,
    sp.cos: np.cos,
    sp.tan: np.tan,
    sp.Abs: np.abs,
    sp.exp: np.exp,
    sp.log: np.log,
}


def _default_env() -> dict[sp.Symbol, np.ndarray]:
    rng = np.random.default_rng(20240517)  # fixed: the same answer always gets the same hints
    return {sym: rng.uniform(lo, hi, PROBES).astype(complex) for sym, (lo, hi) in _RANGES.items()}


class Probe:
    """Values of expressions at :data:`PROBES` random configurations (complex, vectorised)."""

    def __init__(
        self,
        fixed: Mapping[sp.Symbol, float] | None = None,
        env: Mapping[sp.Symbol, np.ndarray] | None = None,
    ) -> None:
        if env is None:
            env = _default_env()
        self.env: dict[sp.Symbol, np.ndarray] = dict(env)
        for sym, value in (fixed or {}).items():
            self.env[sym] = np.full(PROBES, value, dtype=complex)
        self._cache: dict[sp.Basic, np.ndarray] = {}

    def __call__(self, e: sp.Basic) -> np.ndarray:
        cached = self._cache.get(e)
        if cached is not None:
            return cached
        with np.errstate(all="ignore"):
            value = self._eval(e)
        self._cache[e] = value
        return value

    def _eval(self, e: sp.Basic) -> np.ndarray:
        if isinstance(e, sp.Symbol):
            got = self.env.get(e)
            if got is None:  # a symbol of no kind we know: still a consistent random value
                seed = sum(ord(ch) for ch in e.name)
                got = np.random.default_rng(seed).uniform(0.5, 2, PROBES).astype(complex)
                self.env[e] = got
            return got
        if e.is_number:
            return np.full(PROBES, complex(sp.N(e, 17)), dtype=complex)
        if isinstance(e, sp.Add):
            total = np.zeros(PROBES, dtype=complex)
            for arg in e.args:
                total = total + self(arg)
            return total
        if isinstance(e, sp.Mul):
            prod = np.ones(PROBES, dtype=complex)
            for arg in e.args:
                prod = prod * self(arg)
            return prod
        if isinstance(e, sp.Pow):
            base = self(e.base)
            if e.exp.is_Integer:
                return base ** int(e.exp)
            return base ** self(e.exp)
        fn = _UNARY.get(type(e))
        if fn is not None and len(e.args) == 1:
            return fn(self(e.args[0]))
        # Anything else (rare): sympy's own numeric evaluation, point by point.
        out = []
        for k in range(PROBES):
            point = {x: sp.Float(v[k].real, 17) for x, v in self.env.items() if x in e.free_symbols}
            out.append(complex(sp.N(e.xreplace(point), 17)))
        return np.array(out, dtype=complex)


def close(x: np.ndarray, y: np.ndarray, rtol: float = 1e-8) -> bool:
    """Equal at every probe (relative tolerance), and finite."""
    if not (np.all(np.isfinite(x)) and np.all(np.isfinite(y))):
        return False
    scale = 1.0 + np.abs(x) + np.abs(y)
    return bool(np.all(np.abs(x - y) <= rtol * scale))


def clearly_different(x: np.ndarray, y: np.ndarray) -> bool:
    """Far apart at some probe (1e-6 relative): a witness that two expressions differ."""
    if not (np.all(np.isfinite(x)) and np.all(np.isfinite(y))):
        return False
    return bool(np.any(np.abs(x - y) > 1e-6 * (1.0 + np.abs(x) + np.abs(y))))


def is_zero_values(x: np.ndarray) -> bool:
    return close(x, np.zeros_like(x))


def constant_ratio(x: np.ndarray, y: np.ndarray) -> Fraction | None:
    """``r`` if ``x ≈ r·y`` at every probe for a simple rational r ≠ 0, 1, −1."""
    if is_zero_values(y) or not np.all(np.isfinite(x)):
        return None
    mask = np.abs(y) > 1e-9
    ratios = x[mask] / y[mask]
    r = complex(ratios[0])
    if abs(r.imag) > 1e-9 or not np.allclose(ratios, r, rtol=1e-8, atol=1e-12):
        return None
    frac = Fraction(r.real).limit_denominator(12)
    if frac in (0, 1, -1) or abs(frac) > 12 or abs(float(frac) - r.real) > 1e-8 * (1 + abs(r)):
        return None
    return frac


def power_ratio(probe: Probe, x: np.ndarray, y: np.ndarray) -> tuple[sp.Symbol, int] | None:
    """``(v, k)`` if ``x ≈ v^k · y`` at every probe for one symbol v and k = ±1, ±2 (a power
    of a variable too many or too few: ``lG1`` written for ``lG1²``)."""
    if is_zero_values(y) or not np.all(np.isfinite(x)):
        return None
    for v in ALL_SYMBOLS:
        values = probe.env[v]
        for k in (-1, 1, -2, 2):
            if close(x, y * values**k):
                return v, k
    return None


def depends_on(probe: Probe, e: sp.Expr, x: sp.Symbol) -> bool:
    """Whether ``e`` changes when ``x`` moves (numerically; symbolic dependence can cancel)."""
    if x not in e.free_symbols:
        return False
    moved = dict(probe.env)
    moved[x] = np.flip(probe.env[x]) * 0.7 + 0.3
    return not close(probe(e), Probe(env=moved)(e))


# --------------------------------------------------------------------------------------------
# Where two expressions are equal

_SPECIAL_VALUES: tuple[tuple[sp.Expr, float], ...] = (
    (sp.S.Zero, 0.0),
    (sp.pi / 2, math.pi / 2),
    (sp.pi, math.pi),
    (-sp.pi / 2, -math.pi / 2),
)
#: Step of the scan of an angle over [−π, π], in degrees (45° is a multiple).
RANGE_STEP_DEG = 5


def special_configurations(diff: sp.Expr) -> list[list[tuple[sp.Symbol, sp.Expr]]]:
    """Configurations where ``diff`` vanishes though it is not 0: each a list of conditions.

    Single conditions first (θ2 = 0, θ1 = π/2, d3 = 0…, at most four), else q = 0 as a whole.
    """
    found: list[list[tuple[sp.Symbol, sp.Expr]]] = []
    for x in (*ANGLES, s.d3):
        if x not in diff.free_symbols:
            continue
        values = _SPECIAL_VALUES if x != s.d3 else _SPECIAL_VALUES[:1]
        for exact, value in values:
            if is_zero_values(Probe(fixed={x: value})(diff)):
                found.append([(x, exact)])
    if not found and diff.free_symbols & set(s.q):
        if is_zero_values(Probe(fixed={x: 0.0 for x in s.q})(diff)):
            found.append([(x, sp.S.Zero) for x in s.q])
    return found[:4]


def equal_ranges(diff: sp.Expr) -> list[tuple[sp.Symbol, sp.Expr, sp.Expr]]:
    """Ranges of one angle on which ``diff`` vanishes (whatever the other variables), though
    it is not 0 everywhere: ``[(θ2, 0, π)]`` for ``sqrt(1 - cos(θ2)²) − sin(θ2)``.

    The angle is scanned over [−π, π] in steps of :data:`RANGE_STEP_DEG` degrees; a range
    is reported when it covers at least three steps, its ends as multiples of the step.
    """
    found: list[tuple[sp.Symbol, sp.Expr, sp.Expr]] = []
    degrees = list(range(-180, 181, RANGE_STEP_DEG))
    for x in ANGLES:
        if x not in diff.free_symbols:
            continue
        zero = [is_zero_values(Probe(fixed={x: math.radians(d)})(diff)) for d in degrees]
        if all(zero) or sum(zero) < 3:
            continue
        k = 0
        while k < len(zero):
            if not zero[k]:
                k += 1
                continue
            start = k
            while k < len(zero) and zero[k]:
                k += 1
            if k - start >= 3:
                lo, hi = degrees[start], degrees[k - 1]
                found.append((x, sp.pi * sp.Rational(lo, 180), sp.pi * sp.Rational(hi, 180)))
    return found[:3]
