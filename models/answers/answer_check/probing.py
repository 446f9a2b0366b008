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

from models.answers.answer_check.exact import ANGLES, exact_zero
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


def _default_env(seed: int = 20240517) -> dict[sp.Symbol, np.ndarray]:
    rng = np.random.default_rng(seed)  # fixed: the same answer always gets the same hints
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
        #: The number of configurations (PROBES, or more for a scan).
        self.n = len(next(iter(self.env.values())))
        for sym, value in (fixed or {}).items():
            self.env[sym] = np.full(self.n, value, dtype=complex)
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
                got = np.random.default_rng(seed).uniform(0.5, 2, self.n).astype(complex)
                self.env[e] = got
            return got
        if e.is_number:
            return np.full(self.n, complex(sp.N(e, 17)), dtype=complex)
        if isinstance(e, sp.Add):
            total = np.zeros(self.n, dtype=complex)
            for arg in e.args:
                total = total + self(arg)
            return total
        if isinstance(e, sp.Mul):
            prod = np.ones(self.n, dtype=complex)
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
        for k in range(self.n):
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


def _exactly_zero_at(diff: sp.Expr, point: Mapping[sp.Symbol, sp.Expr]) -> bool:
    """Whether ``diff`` vanishes at ``point`` exactly (the probes' tolerance would take a
    difference of 1e-9 for a zero); where the exact test cannot tell, the probes decide."""
    verdict = exact_zero(diff.xreplace(dict(point)), simplify=False)
    if verdict is None:
        return is_zero_values(Probe(fixed={x: float(v) for x, v in point.items()})(diff))
    return verdict


def special_configurations(diff: sp.Expr) -> list[list[tuple[sp.Symbol, sp.Expr]]]:
    """Configurations where ``diff`` vanishes though it is not 0: each a list of conditions.

    Single conditions first (θ2 = 0, θ1 = π/2, d3 = 0…, at most four), else q = 0 as a whole.
    Each is found by the probes and confirmed exactly.
    """
    found: list[list[tuple[sp.Symbol, sp.Expr]]] = []
    for x in (*ANGLES, s.d3):
        if x not in diff.free_symbols:
            continue
        values = _SPECIAL_VALUES if x != s.d3 else _SPECIAL_VALUES[:1]
        for exact, value in values:
            if is_zero_values(Probe(fixed={x: value})(diff)) and _exactly_zero_at(diff, {x: exact}):
                found.append([(x, exact)])
    if not found and diff.free_symbols & set(s.q):
        if is_zero_values(Probe(fixed={x: 0.0 for x in s.q})(diff)) and _exactly_zero_at(
            diff, {x: sp.S.Zero for x in s.q}
        ):
            found.append([(x, sp.S.Zero) for x in s.q])
    return found[:4]


#: The angles, and their sums, a condition may be stated on (θ1, θ2, θ4, θ1 + θ2…): the
#: course's shorthands c12, s124 are of sums.
ANGLE_SUMS: tuple[tuple[sp.Symbol, ...], ...] = (
    (s.theta1,),
    (s.theta2,),
    (s.theta4,),
    (s.theta1, s.theta2),
    (s.theta2, s.theta4),
    (s.theta1, s.theta4),
    (s.theta1, s.theta2, s.theta4),
)
_PHI = sp.Dummy("phi", real=True)
_DEGREES = tuple(range(-180, 181, RANGE_STEP_DEG))


def _zero_degrees(diff: sp.Expr, angles: tuple[sp.Symbol, ...], seed: int) -> list[bool]:
    """For each scanned value φ of the sum of ``angles``: whether ``diff`` vanishes at every
    probe (the other variables random, the first angle set so that the sum is φ)."""
    first, rest = angles[0], angles[1:]
    e = diff.xreplace({first: _PHI - sp.Add(*rest)})
    base = _default_env(seed)
    n = len(_DEGREES)
    env = {x: np.tile(v, n) for x, v in base.items()}
    env[_PHI] = np.repeat(np.radians(np.array(_DEGREES, dtype=float)), PROBES).astype(complex)
    values = Probe(env=env)(e).reshape(n, PROBES)
    return [is_zero_values(row) for row in values]


def _runs(zero: list[bool]) -> list[tuple[int, int]]:
    """The runs of at least three zeros, as (first, last) indices."""
    out, k = [], 0
    while k < len(zero):
        if not zero[k]:
            k += 1
            continue
        start = k
        while k < len(zero) and zero[k]:
            k += 1
        if k - start >= 3:
            out.append((start, k - 1))
    return out


def equal_ranges(diff: sp.Expr) -> list[tuple[sp.Expr, sp.Expr, sp.Expr]]:
    """Ranges of one angle, or of a sum of angles, on which ``diff`` vanishes (whatever the
    other variables), though it is not 0 everywhere: ``[(θ2, 0, π)]`` for
    ``sqrt(1 - cos(θ2)²) − sin(θ2)``, ``[(θ1 + θ2, −π/2, π/2)]`` for
    ``sqrt(1 - sin(θ1 + θ2)²) − cos(θ1 + θ2)``.

    Each sum of :data:`ANGLE_SUMS` is scanned over [−π, π] in steps of
    :data:`RANGE_STEP_DEG` degrees, with two independent draws of the other variables: a
    condition on the wrong angle depends on the draw (a condition on θ1 alone, when the
    truth is on θ1 + θ2, narrows with each random θ2), so a range is kept only when both
    draws give it. The sum whose ranges cover the most is stated, or none.
    """
    best: list[tuple[sp.Expr, sp.Expr, sp.Expr]] = []
    best_cover = 0
    for angles in ANGLE_SUMS:
        if not set(angles) <= diff.free_symbols:
            continue
        zero = _zero_degrees(diff, angles, 20240517)
        if all(zero) or sum(zero) < 3:
            continue
        if _zero_degrees(diff, angles, 20240518) != zero:
            continue
        runs = _runs(zero)
        cover = sum(b - a for a, b in runs)
        if runs and cover > best_cover:
            angle = sp.Add(*angles)
            best_cover = cover
            best = [
                (
                    angle,
                    sp.pi * sp.Rational(_DEGREES[a], 180),
                    sp.pi * sp.Rational(_DEGREES[b], 180),
                )
                for a, b in runs
            ]
    return best[:3]
