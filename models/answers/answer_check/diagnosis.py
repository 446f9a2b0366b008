"""Diagnosis: what is wrong with an answer, as hint codes with their data.

Numeric probes (:mod:`models.answers.answer_check.probing`) compare the answer with the result,
whole then term by term (grouped by product of joint velocities for ω, V_E, 2T, τ), and
name what they find: a known mix-up (det ⁰J for det ²J), the whole answer negated or
scaled, a power too many or too few, a term missing, extra, with the wrong sign or factor,
a variable in place of another, sin for cos, equality only on a range or at some
configurations.
"""

from __future__ import annotations

import itertools
import math
from collections.abc import Iterable, Mapping, Sequence
from dataclasses import dataclass, field
from typing import Any

import numpy as np
import sympy as sp

from models.answers.answer_check.catalogue import Quantity, siblings
from models.answers.answer_check.exact import exact_zero
from models.answers.answer_check.probing import (
    ALL_SYMBOLS,
    COUNTERPART,
    PROBES,
    Probe,
    close,
    constant_ratio,
    depends_on,
    equal_ranges,
    is_zero_values,
    power_ratio,
    special_configurations,
)
from models.derivation import symbols as s
from models.derivation.labels import Label

#: Every hint code a check may return (the app has a text for each).
HINT_CODES: tuple[str, ...] = (
    "simplify_further",  # right, but the question asks for a simpler form ({simplest})
    "numerically_equal",  # right at every probe, the exact test could not conclude
    "up_to_constant",  # right up to an additive constant independent of q ({constant}; V)
    "theta3_constant",  # θ̇3 or θ̈3 was read as 0 (θ3 is constant): ḋ3, d̈3 meant?
    "theta3_zero",  # θ3 was read as the constant 0 of the DH table
    "other_frame",  # the answer is the same result in another frame ({label}: det ⁰J, det ²J)
    "other_quantity",  # the answer is another result of the question ({label})
    "should_be_zero",  # the expected result is 0
    "is_not_zero",  # the answer is 0, the expected result is not
    "sign",  # the whole answer has the wrong sign
    "gravity_sign",  # G with the wrong sign: the convention G = ∂V/∂q (3b)
    "tiny_difference",  # equal but for a tiny amount ({difference}: 1e-9, a rounded decimal)
    "wrong_shape",  # a matrix of the wrong size ({label} is {rows}×{cols}; {got_rows}×{got_cols})
    "wrong_size",  # a vector with {got_rows} components instead of {rows}
    "ragged_rows",  # rows of different lengths ({counts})
    "consistent_with_own",  # the product of the student's own {factors}: the error is in {where}
    "entries_wrong",  # {count} entries of a whole are wrong ({where})
    "other_shape",  # the size of another result ({label}: ⁰J for J_vec)
    "wrong_shape_answer",  # a size that is not {rows}×{cols}
    "set_missing",  # a condition missing solutions ({variable} = {values})
    "set_extra",  # a condition with solutions that are not singular
    "wrong_component",  # a vector's component on {axis} is wrong (a cell of J⃗)
    "look_at_q0",  # ⁰A₄ at q = 0 wrong: compare with R4 drawn in the scene at q = 0
    "jacobian_columns",  # how a column of J⃗ is made (revolute: z × OE over z; prismatic)
    "factor",  # the answer is a constant multiple of the expected result ({factor})
    "coefficient_only",  # a B or C entry written with its velocity product ({product})
    "missing_square",  # {variable} to the power {used} where the result has a square
    "wrong_power",  # {variable} to the power {used} instead of {expected}
    "sin_cos",  # sin and cos swapped
    "wrong_variable",  # {used} in place of {expected} (in {term} if given)
    "wrong_variables",  # positions for velocities (or velocities for accelerations…)
    "missing_variable",  # the result depends on {variables}, the answer does not
    "unexpected_variable",  # the answer depends on {variables}, the result does not
    "missing_terms",  # {terms} of the result are missing
    "extra_terms",  # {terms} of the answer are not in the result
    "sign_terms",  # {terms} of the answer have the wrong sign
    "wrong_terms",  # {terms} of the answer are wrong ({count} terms of the result unmatched)
    "factor_terms",  # {terms} of the answer are off by a constant factor ({factor} if one)
    "power_terms",  # {terms} of the answer have a power of a variable too many or too few
    "wrong_coefficient",  # the coefficient of {terms} (velocity products) is wrong
    "equal_on_range",  # equal only on {ranges} of an angle
    "equal_at_some_configurations",  # equal only at {configurations}
    "not_simplified_equal",  # the difference does not simplify to 0 (no specific mistake found)
)

#: Above this estimated number of terms once expanded, no term-by-term analysis (too costly).
MAX_EXPANDED_TERMS = 2000


@dataclass(frozen=True)
class Issue:
    """One thing wrong (or worth saying) about an answer: a code of :data:`HINT_CODES` and data.

    Data values are sympy expressions (``terms``: a list of them; ``used``,
    ``expected``, ``term``, ``variable``: symbols, terms or integers; ``variables``: a list
    of symbols; ``factor``: a Rational; ``configurations``: a list of configurations, each
    a list of (symbol, value) conditions; ``ranges``: a list of (angle, low, high);
    ``label``: a :class:`models.derivation.labels.Label`; ``count``: an int).
    """

    code: str
    data: Mapping[str, Any] = field(default_factory=dict)


# --------------------------------------------------------------------------------------------
# Terms


def expanded_size(e: sp.Basic) -> int:
    """An upper estimate of the number of terms of ``expand(e)``, without expanding."""
    if isinstance(e, sp.Add):
        return sum(expanded_size(a) for a in e.args)
    if isinstance(e, sp.Mul):
        total = 1
        for a in e.args:
            total *= expanded_size(a)
            if total > 10**9:
                return total
        return total
    if isinstance(e, sp.Pow) and e.exp.is_Integer and int(e.exp) > 1:
        k, n = expanded_size(e.base), int(e.exp)
        return math.comb(n + k - 1, k - 1) if k < 10**6 else 10**9
    return 1


_VELOCITIES: tuple[sp.Symbol, ...] = (*s.qd, *s.qdd)


def _by_velocity_product(e: sp.Expr) -> dict[sp.Expr, list[sp.Expr]] | None:
    """The terms of ``expand(e)`` grouped by product of joint velocities and accelerations.

    ``{monomial: [coefficient terms]}``, or None if ``e`` is not a polynomial in them.
    """
    groups: dict[sp.Expr, list[sp.Expr]] = {}
    for term in sp.Add.make_args(sp.expand(e)):
        if term == 0:
            continue
        coeff, monomial = term.as_independent(*_VELOCITIES, as_Add=False)
        if monomial != 1:
            for factor in sp.Mul.make_args(monomial):
                base, exp = factor.as_base_exp()
                if base not in _VELOCITIES or not (exp.is_Integer and exp > 0):
                    return None
        groups.setdefault(monomial, []).append(coeff)
    return groups


def _sin_cos_swapped(e: sp.Expr) -> sp.Expr:
    return e.replace(
        lambda x: isinstance(x, (sp.sin, sp.cos)),
        lambda x: sp.cos(x.args[0]) if isinstance(x, sp.sin) else sp.sin(x.args[0]),
    )


def _substitutions(answer: sp.Expr, expected: sp.Expr) -> Iterable[tuple[sp.Symbol, sp.Symbol]]:
    """Candidate (used, meant) symbol swaps: a symbol of the answer for one of the result."""
    fa, fe = answer.free_symbols, expected.free_symbols
    seen = set()
    for x in sorted(fa, key=str):
        candidates = sorted(fe - fa, key=str)
        if x in COUNTERPART:
            candidates.append(COUNTERPART[x])
        for y in candidates:
            if y != x and (x, y) not in seen:
                seen.add((x, y))
                yield x, y


def _times(coefficient: sp.Expr, monomial: sp.Expr) -> sp.Expr:
    """A term to show: its coefficient (factored if a sum) times its velocity product."""
    if isinstance(coefficient, sp.Add) and expanded_size(coefficient) <= 40:
        coefficient = sp.factor(coefficient)
    if monomial == 1:
        return coefficient
    if isinstance(coefficient, sp.Add):
        return sp.Mul(coefficient, monomial, evaluate=False)
    return coefficient * monomial


def _subset_with_sum(values: Sequence[np.ndarray], target: np.ndarray) -> set[int] | None:
    """Indices of a proper, non-empty subset of ``values`` summing to ``target`` (≤ 12 values)."""
    n = len(values)
    if n < 2 or n > 12:
        return None
    matrix = np.array(values)
    for size in range(1, n):
        for combo in itertools.combinations(range(n), size):
            if close(matrix[list(combo)].sum(axis=0), target):
                return set(combo)
    return None


class _Analysis:
    def __init__(self, probe: Probe) -> None:
        self.p = probe
        self.missing: list[sp.Expr] = []
        self.extra: list[sp.Expr] = []
        self.sign: list[sp.Expr] = []
        self.wrong: list[sp.Expr] = []
        self.unmatched_expected = 0
        self.answer_terms = 0
        self.wrong_coefficient: list[sp.Expr] = []
        self.factor: list[sp.Expr] = []
        self.factors: set[sp.Rational] = set()
        self.power: list[sp.Expr] = []
        self.variables: list[Issue] = []
        self.sin_cos = False

    @property
    def term_level(self) -> bool:
        return bool(self.missing or self.extra or self.sign or self.factor or self.power)

    def group(self, monomial: sp.Expr, ta: list[sp.Expr], te: list[sp.Expr]) -> None:
        """Compare the coefficients of one velocity product (``ta`` answer, ``te`` expected)."""
        p = self.p
        ca = p(sp.Add(*ta)) if ta else np.zeros(PROBES, dtype=complex)
        ce = p(sp.Add(*te)) if te else np.zeros(PROBES, dtype=complex)
        if close(ca, ce):
            return
        if not ta or is_zero_values(ca):
            self.missing.append(_times(sp.Add(*te), monomial))
            return
        if not te or is_zero_values(ce):
            self.extra.append(_times(sp.Add(*ta), monomial))
            return
        if close(ca, -ce):
            self.sign.append(_times(sp.Add(*ta), monomial))
            return
        if monomial != 1 and constant_ratio(ca, ce) is not None:
            self.wrong_coefficient.append(monomial)
            return
        self.terms(monomial, ta, te)

    def _match(
        self,
        ra: list[sp.Expr],
        re_: list[sp.Expr],
        test: Any,
    ) -> list[tuple[sp.Expr, Any]]:
        """Pair terms of the answer with terms of the result for which ``test`` holds."""
        p = self.p
        pairs = []
        for e in list(re_):
            ve = p(e)
            for a in ra:
                found = test(p(a), ve)
                if found is not None and found is not False:
                    ra.remove(a)
                    re_.remove(e)
                    pairs.append((a, found))
                    break
        return pairs

    def terms(self, monomial: sp.Expr, ta: list[sp.Expr], te: list[sp.Expr]) -> None:
        """Match single terms (equal, opposite, scaled, off by a power), then explain the rest."""
        p = self.p
        self.answer_terms += len(ta)
        ra, re_ = list(ta), list(te)
        self._match(ra, re_, lambda x, y: close(x, y) or None)
        for a, _ in self._match(ra, re_, lambda x, y: close(x, -y) or None):
            self.sign.append(_times(a, monomial))
        for a, ratio in self._match(ra, re_, constant_ratio):
            self.factor.append(_times(a, monomial))
            self.factors.add(sp.Rational(ratio.numerator, ratio.denominator))
        for a, _ in self._match(ra, re_, lambda x, y: power_ratio(p, x, y)):
            self.power.append(_times(a, monomial))
        sa = p(sp.Add(*ra)) if ra else np.zeros(PROBES, dtype=complex)
        se = p(sp.Add(*re_)) if re_ else np.zeros(PROBES, dtype=complex)
        if close(sa, se):
            return  # the rest only groups terms differently
        if not ra:
            self.missing.extend(_times(e, monomial) for e in re_)
            return
        if not re_:
            self.extra.extend(_times(a, monomial) for a in ra)
            return
        subset = _subset_with_sum([p(e) for e in re_], sa)
        if subset is not None:
            self.missing.extend(_times(e, monomial) for k, e in enumerate(re_) if k not in subset)
            return
        subset = _subset_with_sum([p(a) for a in ra], se)
        if subset is not None:
            self.extra.extend(_times(a, monomial) for k, a in enumerate(ra) if k not in subset)
            return
        # A term with sin for cos, or a wrong variable?
        explained: set[int] = set()
        for ia, a in enumerate(ra[:8]):
            for e in re_[:8]:
                swapped = _sin_cos_swapped(a)
                if close(p(swapped), p(e)) and explains(swapped, e, True):
                    self.sin_cos = True
                    explained.add(ia)
                    break
                hit = next(
                    (
                        (x, y)
                        for x, y in _substitutions(a, e)
                        if close(p(a.xreplace({x: y})), p(e))
                        and explains(a.xreplace({x: y}), e, True)
                    ),
                    None,
                )
                if hit is not None:
                    self.variables.append(
                        Issue(
                            "wrong_variable",
                            {"used": hit[0], "expected": hit[1], "term": _times(a, monomial)},
                        )
                    )
                    explained.add(ia)
                    break
        if len(explained) == len(ra) and len(ra) == len(re_):
            return
        self.wrong.extend(_times(a, monomial) for k, a in enumerate(ra) if k not in explained)
        self.unmatched_expected += len(re_) - len(explained)


# --------------------------------------------------------------------------------------------
# The diagnosis


def _degree(e: sp.Expr, x: sp.Symbol) -> int | None:
    try:
        return int(sp.degree(e, x))
    except (sp.PolynomialError, TypeError, ValueError):
        return None


def _power_issue(q: Quantity, answer: sp.Expr, probe: Probe) -> Issue | None:
    found = power_ratio(probe, probe(answer), probe(q.expr))
    if found is None:
        return None
    x, k = found
    expected = _degree(q.expr, x)
    if expected is None or expected + k < 0:
        return None
    used = expected + k
    code = "missing_square" if (expected, used) == (2, 1) else "wrong_power"
    return Issue(code, {"variable": x, "used": sp.Integer(used), "expected": sp.Integer(expected)})


def _other_quantity(
    q: Quantity, answer: sp.Expr, va: np.ndarray, probe: Probe, small: bool
) -> Issue | None:
    for other in siblings(q):
        if close(va, probe(other.expr)) and explains(answer, other.expr, small):
            return Issue("other_quantity", {"label": Label(other.label, other.latex)})
    return None


def explains(candidate: sp.Expr, expected: sp.Expr, small: bool) -> bool:
    """Whether ``candidate`` (the answer with a mistake undone) equals ``expected``
    **exactly**, as the verdict decides: a hint found by the probes is given only when it
    explains the whole difference (a difference of 1e-9 is no sine for a cosine). Where the
    exact test cannot tell (roots, too large to expand), the probes stand."""
    if not small:
        return True
    return exact_zero(candidate - expected, simplify=False) is not False


def _whole(q: Quantity, answer: sp.Expr, probe: Probe, small: bool = True) -> Issue | None:
    """One mistake of the whole answer, if there is one (each confirmed exactly)."""
    expected = q.expr
    va, ve = probe(answer), probe(expected)
    if close(va, -ve) and explains(-answer, expected, small):
        return Issue(q.sign_code)
    ratio = constant_ratio(va, ve)
    if ratio is not None:
        factor = sp.Rational(ratio.numerator, ratio.denominator)
        if explains(answer / factor, expected, small):
            return Issue("factor", {"factor": factor})
    if (
        q.velocity_product is not None
        and close(va, probe(expected * q.velocity_product))
        and explains(answer, expected * q.velocity_product, small)
    ):
        return Issue("coefficient_only", {"product": q.velocity_product})
    power = _power_issue(q, answer, probe)
    if power is not None:
        x, k = power.data["variable"], power.data["used"] - power.data["expected"]
        if explains(answer, expected * x**k, small):
            return power
    swapped = _sin_cos_swapped(answer)
    if swapped != answer and close(probe(swapped), ve) and explains(swapped, expected, small):
        return Issue("sin_cos")
    for x, y in _substitutions(answer, expected):
        moved = answer.xreplace({x: y})
        if close(probe(moved), ve) and explains(moved, expected, small):
            return Issue("wrong_variable", {"used": x, "expected": y})
    for shift in _SHIFTS:
        used = sorted(answer.free_symbols & set(shift), key=str)
        moved = answer.xreplace(shift)
        if len(used) > 1 and close(probe(moved), ve) and explains(moved, expected, small):
            return Issue("wrong_variables", {"used": used, "expected": [shift[x] for x in used]})
    return None


# Every joint variable one derivative off at once: q for q̇, q̇ for q, q̇ for q̈, q̈ for q̇.
_SHIFTS: tuple[dict[sp.Symbol, sp.Symbol], ...] = (
    dict(zip(s.q, s.qd, strict=True)),
    dict(zip(s.qd, s.q, strict=True)),
    dict(zip(s.qd, s.qdd, strict=True)),
    dict(zip(s.qdd, s.qd, strict=True)),
)


def diagnose(q: Quantity, answer: sp.Expr, probe: Probe, small: bool) -> list[Issue]:
    """The hints for a wrong ``answer`` to ``q``, most important first (never empty).

    ``small``: the answer and the result are small enough to expand term by term.
    """
    expected = q.expr
    va, ve = probe(answer), probe(expected)
    for confusion in q.confusions:
        if close(va, probe(confusion.expr)) and explains(answer, confusion.expr, small):
            return [Issue(confusion.code, {"label": confusion.label})]
    if expected == 0 or (is_zero_values(ve) and not small):
        return [Issue("should_be_zero")]
    if answer == 0 or (is_zero_values(va) and not small):
        return [Issue("is_not_zero")]
    other = _other_quantity(q, answer, va, probe, small)
    whole = _whole(q, answer, probe, small)
    if whole is not None:
        return [whole] + ([other] if other else [])
    issues = _by_terms(q, answer, probe, small)
    return ([other] if other else []) + issues


def _by_terms(q: Quantity, answer: sp.Expr, probe: Probe, small: bool) -> list[Issue]:
    expected = q.expr
    issues: list[Issue] = []
    missing_vars = [x for x in ALL_SYMBOLS if depends_on(probe, expected, x)]
    missing_vars = [x for x in missing_vars if not depends_on(probe, answer, x)]
    extra_vars = [x for x in ALL_SYMBOLS if depends_on(probe, answer, x)]
    extra_vars = [x for x in extra_vars if not depends_on(probe, expected, x)]

    analysis = _Analysis(probe)
    if small:
        ga = _by_velocity_product(answer)
        ge = _by_velocity_product(expected)
        if ga is None or ge is None:
            ga = {sp.S.One: list(sp.Add.make_args(sp.expand(answer)))}
            ge = {sp.S.One: list(sp.Add.make_args(sp.expand(expected)))}
        for monomial in [*ge, *(m for m in ga if m not in ge)]:
            analysis.group(monomial, ga.get(monomial, []), ge.get(monomial, []))

    if analysis.term_level:  # the terms say it better
        missing_vars, extra_vars = [], []
    if analysis.sign:
        issues.append(Issue("sign_terms", {"terms": analysis.sign}))
    if analysis.missing:
        issues.append(Issue("missing_terms", {"terms": analysis.missing}))
    if analysis.extra:
        issues.append(Issue("extra_terms", {"terms": analysis.extra}))
    if analysis.factor:
        data: dict[str, Any] = {"terms": analysis.factor}
        if len(analysis.factors) == 1:
            data["factor"] = next(iter(analysis.factors))
        issues.append(Issue("factor_terms", data))
    if analysis.power:
        issues.append(Issue("power_terms", {"terms": analysis.power}))
    if analysis.wrong_coefficient:
        issues.append(Issue("wrong_coefficient", {"terms": analysis.wrong_coefficient}))
    if analysis.sin_cos:
        issues.append(Issue("sin_cos"))
    issues.extend(analysis.variables)
    if missing_vars:
        issues.append(Issue("missing_variable", {"variables": missing_vars}))
    if extra_vars:
        issues.append(Issue("unexpected_variable", {"variables": extra_vars}))
    if analysis.wrong and len(analysis.wrong) < analysis.answer_terms:
        # (Only when it says more than "your answer is wrong".)
        issues.append(
            Issue("wrong_terms", {"terms": analysis.wrong, "count": analysis.unmatched_expected})
        )
    if not analysis.term_level and not analysis.variables and not analysis.sin_cos:
        diff = answer - expected
        ranges = equal_ranges(diff)
        if ranges:
            issues.append(Issue("equal_on_range", {"ranges": ranges}))
        else:
            configurations = special_configurations(diff)
            if configurations:
                issues.append(
                    Issue("equal_at_some_configurations", {"configurations": configurations})
                )
    if not issues:
        issues.append(Issue("not_simplified_equal"))
    return issues
