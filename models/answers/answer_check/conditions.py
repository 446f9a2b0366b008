"""Answers that are not formulas: a size (``2x4``) and the singular set of 2(c), a condition
on θ2 compared as a set of solutions, not as text.

The singular set is typed the way students write it: ``θ2 = 0 [π]``, ``θ2 = 0 mod π``,
``θ2 = kπ``, ``sin θ2 = 0``, ``θ2 = 0 ou θ2 = π`` (``or``), ``θ2 ∈ {0, π}``. Each side of
``=`` is read by :mod:`models.answers.notation` (never ``eval``); the condition becomes the
set of its solutions θ2 modulo 2π (an angle), and that set is compared with the zeros of
det J over all real q (the derivation's ``singular_theta2``, taken modulo 2π).
"""

from __future__ import annotations

import re
from collections.abc import Iterable

import sympy as sp

from models.answers import notation
from models.answers.answer_check.catalogue import Quantity
from models.answers.answer_check.diagnosis import Issue
from models.answers.answer_check.verdict import CheckResult
from models.answers.notation_errors import NotationError
from models.derivation import symbols as s

_SHAPE = re.compile(r"\s*\(?\s*(\d{1,2})\s*(?:x|X|×|\*|,|by|par)\s*(\d{1,2})\s*\)?\s*")
_TWO_PI = 2 * sp.pi
#: Most solutions of a condition kept (θ2 = 0 [π/6] has 12 modulo 2π).
MAX_SOLUTIONS = 24
_K = sp.Symbol("k", integer=True)
_OR = re.compile(r"\s+(?:ou|or|OR|OU)\s+|∪|\|\|")


def check_shape(q: Quantity, text: str) -> tuple[tuple[int, int], CheckResult]:
    """A size ``r×c`` against ``q.expr`` (a Tuple of two integers)."""
    if not isinstance(text, str):
        raise NotationError("not_text")
    m = _SHAPE.fullmatch(text)
    if m is None:
        raise NotationError("shape_format", fragment=text.strip()[:20])
    got = (int(m[1]), int(m[2]))
    rows, cols = (int(x) for x in q.expr)
    if got == (rows, cols):
        return got, CheckResult(q.id, "right")
    other = q.confusions[0] if q.confusions else None
    if other is not None and got == tuple(int(x) for x in other.expr):
        return got, CheckResult(q.id, "wrong", (Issue(other.code, {"label": other.label}),))
    return got, CheckResult(q.id, "wrong", (Issue("wrong_shape_answer", {"label": q.label}),))


def _angle(value: sp.Expr) -> sp.Expr:
    """``value`` modulo 2π, in [0, 2π)."""
    return sp.Mod(value, _TWO_PI)


def _progression(value: sp.Expr, period: sp.Expr) -> set[sp.Expr]:
    """``value + k·period`` modulo 2π, for a period that divides 2π a whole number of times."""
    if period == 0 or not period.is_number:
        raise NotationError("condition_period")
    n = sp.nsimplify(_TWO_PI / abs(period))
    if not (n.is_Integer and 0 < n <= MAX_SOLUTIONS):
        raise NotationError("condition_period")
    return {_angle(value + k * abs(period)) for k in range(int(n))}


def _solutions(expr: sp.Expr) -> set[sp.Expr]:
    """The θ2 in [0, 2π) where ``expr`` (of θ2, and parameters taken positive) vanishes."""
    others = expr.free_symbols - {s.theta2}
    if others & (set(s.q) | set(s.qd) | set(s.qdd)):
        raise NotationError("condition_variable")
    positive = {x: sp.Symbol(x.name, positive=True) for x in others}
    e = sp.factor(expr.xreplace(positive))
    found = sp.solveset(e, s.theta2, sp.Interval.Ropen(0, _TWO_PI))
    if found is sp.S.EmptySet:
        return set()
    if not isinstance(found, sp.FiniteSet) or len(found) > MAX_SOLUTIONS:
        raise NotationError("condition_unsolved")
    return {_angle(v) for v in found}


def _split_period(side: str) -> tuple[str, str | None]:
    """``0 [π]`` → ("0", "π"); ``0 mod π``, ``0 (mod π)``, ``0 modulo π`` alike."""
    t = side.strip()
    if t.endswith("]") and "[" in t:
        k = t.rindex("[")
        return t[:k], t[k + 1 : -1]
    for word in ("(mod", "(modulo"):
        if word in t and t.endswith(")"):
            k = t.index(word)
            return t[:k], t[k + len(word) : -1]
    for word in (" modulo ", " mod "):
        if word in t:
            k = t.index(word)
            return t[:k], t[k + len(word) :]
    return t, None


def _read(text: str, names: dict[str, sp.Expr] | None = None) -> sp.Expr:
    value = notation.read(text, names).value
    if not isinstance(value, sp.Expr):
        raise NotationError("vector")
    return value


def _disjunct(text: str) -> set[sp.Expr]:
    t = text.strip()
    for member in ("∈", " in ", "\\in "):
        if member in t:
            left, right = t.split(member, 1)
            if _read(left) != s.theta2:
                raise NotationError("condition_variable")
            body = right.strip()
            if not (body.startswith("{") and body.endswith("}")) and not (
                body.startswith("\\{") and body.endswith("\\}")
            ):
                raise NotationError("condition_format", fragment=t[:30])
            inner = body.strip("\\{}")
            return {_angle(_read(v)) for v in inner.split(",") if v.strip()}
    relation = "≡" if "≡" in t else "="
    if t.count(relation) != 1:
        raise NotationError("condition_format", fragment=t[:30])
    left, right = t.split(relation)
    right, period_text = _split_period(right)
    lhs = _read(left)
    rhs = _read(right, {"k": _K, "n": _K})
    if period_text is not None:
        period = _read(period_text)
        if lhs != s.theta2:
            raise NotationError("condition_variable")
        return _progression(rhs, period)
    if _K in rhs.free_symbols:
        # θ2 = kπ, θ2 = π/2 + kπ: a progression of the integer k.
        poly = sp.Poly(sp.expand(rhs), _K)
        if poly.degree() != 1 or lhs != s.theta2:
            raise NotationError("condition_format", fragment=t[:30])
        step, start = poly.all_coeffs()
        return _progression(start, step)
    if lhs == s.theta2 and rhs.is_number:
        return {_angle(rhs)}
    return _solutions(lhs - rhs)


def read_condition(text: str) -> set[sp.Expr]:
    """The solutions θ2 modulo 2π of a condition (see the module's docstring)."""
    if not isinstance(text, str):
        raise NotationError("not_text")
    if len(text) > notation.MAX_LENGTH:
        raise NotationError("too_long", length=len(text), limit=notation.MAX_LENGTH)
    parts = [p for p in _OR.split(text) if p.strip()]
    if not parts or len(parts) > MAX_SOLUTIONS:
        raise NotationError("empty")
    out: set[sp.Expr] = set()
    for part in parts:
        out |= _disjunct(part)
    return out


def _sorted(values: Iterable[sp.Expr]) -> list[sp.Expr]:
    return sorted(values, key=lambda v: float(v))


def check_set(q: Quantity, text: str) -> tuple[sp.Expr, CheckResult]:
    """A condition on θ2 against the set ``q.expr`` (values of θ2), both modulo 2π."""
    got = read_condition(text)
    expected = {_angle(v) for v in q.expr}  # type: ignore[attr-defined]
    shown = sp.FiniteSet(*_sorted(got))
    if got == expected:
        return shown, CheckResult(q.id, "right")
    issues = []
    missing, extra = _sorted(expected - got), _sorted(got - expected)
    if missing:
        issues.append(Issue("set_missing", {"values": missing, "variable": s.theta2}))
    if extra:
        issues.append(Issue("set_extra", {"values": extra, "variable": s.theta2}))
    return shown, CheckResult(q.id, "wrong", tuple(issues))
