"""The check of one answer: read it, decide right or wrong exactly, and find the hints.

:func:`check` decides equality **exactly** (:mod:`models.answers.answer_check.exact`); the numeric
probes decide alone only where the exact test cannot conclude, and say so. A wrong answer
gets its hints from :func:`models.answers.answer_check.diagnosis.diagnose`.
"""

from __future__ import annotations

import unicodedata
from collections.abc import Mapping
from dataclasses import dataclass, replace
from typing import Any, Literal

import sympy as sp

from models.answers import notation
from models.answers.answer_check.catalogue import Quantity, catalogue, tau_row_names
from models.answers.answer_check.diagnosis import MAX_EXPANDED_TERMS, Issue, diagnose, expanded_size
from models.answers.answer_check.exact import exact_zero
from models.answers.answer_check.probing import (
    JOINT_SYMBOLS,
    Probe,
    clearly_different,
    close,
    depends_on,
)
from models.answers.notation import NotationError, Reading
from models.answers.notation_tokens import tokenize

Verdict = Literal["right", "wrong"]


@dataclass(frozen=True)
class CheckResult:
    """The verdict on one answer; ``issues`` in order of importance (may be empty).

    ``exact`` is False when the verdict rests on the numeric probes alone (the exact
    test could not conclude: roots, absolute values, an answer too large to expand).
    """

    quantity: str
    verdict: Verdict
    issues: tuple[Issue, ...] = ()
    exact: bool = True

    @property
    def hint(self) -> str | None:
        """The first hint code, or None."""
        return self.issues[0].code if self.issues else None

    @property
    def data(self) -> Mapping[str, Any]:
        """The first hint's data (empty without a hint)."""
        return self.issues[0].data if self.issues else {}

    @property
    def codes(self) -> tuple[str, ...]:
        return tuple(i.code for i in self.issues)


def _entry(quantity: str | Quantity) -> Quantity:
    return catalogue()[quantity] if isinstance(quantity, str) else quantity


def read_answer(quantity: str | Quantity, text: str) -> Reading:
    """The student's text read by :func:`models.answers.notation.read`, with the names the question
    allows (τ: ``H11``, ``B12``, ``C112``, ``G3``…). Raises
    :class:`models.answers.notation.NotationError`, also for a vector where a scalar is expected."""
    q = _entry(quantity)
    reading = notation.read(text, q.names)
    if isinstance(reading.value, sp.MatrixBase) or not isinstance(reading.value, sp.Expr):
        raise NotationError("vector")
    return reading


def parse_answer(quantity: str | Quantity, text: str) -> sp.Expr:
    """The student's text as a sympy expression (:func:`read_answer`'s value)."""
    return read_answer(quantity, text).value  # type: ignore[no-any-return]


def check(quantity: str | Quantity, expr: sp.Expr) -> CheckResult:
    """Compare a parsed answer with the derived result: a verdict and the hints found.

    ``quantity`` is an id of :func:`catalogue` (or the :class:`Quantity` itself).

    >>> from models.answers.notation import parse
    >>> check("A04[0,3]", parse("a1*c1 + a2*c12")).verdict
    'right'
    >>> r = check("A04[0,3]", parse("a1*c1 - a2*c12"))
    >>> r.verdict, r.hint, r.data["terms"]
    ('wrong', 'sign_terms', [-a_2*cos(theta_1 + theta_2)])
    """
    q = _entry(quantity)
    expected = q.expr
    if not isinstance(expr, sp.Expr):  # never sympify: a string would go through eval
        raise TypeError("expected a sympy expression (parse text with parse_answer)")
    answer = expr
    probe = Probe()
    va, ve = probe(answer), probe(expected)
    diff = answer - expected
    small = expanded_size(answer) + expanded_size(expected) <= MAX_EXPANDED_TERMS
    # Too large to expand: the numeric probes decide alone (and say so). Where only
    # simplify could decide, a clear numeric difference (a witness) spares the effort.
    exact = exact_zero(diff, simplify=not clearly_different(va, ve)) if small else None
    if exact:
        issues: list[Issue] = []
        if q.simplest and sp.count_ops(answer) > 1.5 * sp.count_ops(expected) + 2:
            issues.append(Issue("simplify_further", {"simplest": expected}))
        return CheckResult(q.id, "right", tuple(issues))
    if exact is None and close(va, ve):
        # Equal at every probe, but the exact test did not conclude (Abs, sqrt…).
        return CheckResult(q.id, "right", (Issue("numerically_equal"),), exact=False)
    if exact is False and close(va, ve):
        # Equal but for a tiny amount (1e-9, a rounded decimal): no mistake of the
        # course explains it, so no other hint is given.
        return CheckResult(q.id, "wrong", (Issue("tiny_difference", {"difference": _shown(diff)}),))
    if q.up_to_constant and not any(depends_on(probe, diff, x) for x in JOINT_SYMBOLS):
        constant = sp.factor(diff) if expanded_size(diff) <= 40 else diff
        return CheckResult(q.id, "right", (Issue("up_to_constant", {"constant": constant}),))
    return CheckResult(
        q.id, "wrong", tuple(diagnose(q, answer, probe, small)), exact=exact is False
    )


def _shown(diff: sp.Expr) -> sp.Expr:
    """A tiny difference to show: expanded, its long fractions as decimals (1e-9)."""
    e = sp.expand(diff) if expanded_size(diff) <= 40 else diff
    return e.xreplace(
        {
            r: sp.Float(r, 3)
            for r in e.atoms(sp.Rational)
            if not r.is_Integer and (abs(r.q) > 1000 or abs(r.p) > 10**6)
        }
    )


def _note_issues(notes: frozenset[str]) -> list[Issue]:
    out = []
    if "theta3_derivative" in notes:
        out.append(Issue("theta3_constant"))
    elif "theta3" in notes:
        out.append(Issue("theta3_zero"))
    return out


def with_own_names(quantity: str | Quantity, own: Mapping[str, sp.Expr]) -> Quantity:
    """``quantity`` (a τᵢ) read with a sheet's own values of the names ``H11``… and ``G1``…

    The names take the sheet's values, and the expected τᵢ changes by the same amounts
    where τᵢ has them (Hᵢⱼ q̈ⱼ, Gᵢ): an error made in 3(a) or 3(b) is counted there, not a
    second time in 3(c), and τᵢ is judged on what 3(c) adds. Names the sheet does not
    answer keep their derived values. Any other quantity is returned unchanged.
    """
    q = _entry(quantity)
    if not q.names or not q.id.startswith("tau"):
        return q
    row = int(q.id[3:]) - 1
    factors = tau_row_names(row)
    names = dict(q.names)
    expr = q.expr
    for name, value in own.items():
        if name not in names:
            continue
        if name in factors:
            expr = expr + (value - names[name]) * factors[name]
        names[name] = value
    return replace(q, expr=expr, names=names)


def _names_used(text: str) -> set[str]:
    """The names a text uses, flattened (``H_{11}`` → ``H11``); empty if it cannot be cut."""
    try:
        tokens = tokenize(unicodedata.normalize("NFC", text))
    except NotationError:
        return set()
    return {t.value for t in tokens if t.kind == "name"}


def check_text(
    quantity: str | Quantity, text: str, own: Mapping[str, sp.Expr] | None = None
) -> tuple[sp.Expr, CheckResult]:
    """Read ``text`` (safely) and check it: ``(parsed expression, result)``.

    θ3 read as a constant is said first for a wrong answer (the exercise's τ₃ writes θ̈3
    where d̈3 is meant), last for a right one. ``own``: a sheet's own values of the τ
    names (see :func:`with_own_names`). Raises
    :class:`models.answers.notation.NotationError` for text that is not a formula.
    """
    q = _entry(quantity)
    if own:
        used = _names_used(text)
        q = with_own_names(q, {k: v for k, v in own.items() if k in used})
    reading = read_answer(q, text)
    result = check(q, reading.value)
    notes = _note_issues(reading.notes)
    if notes:
        issues = (*notes, *result.issues) if result.verdict == "wrong" else (*result.issues, *notes)
        result = CheckResult(result.quantity, result.verdict, tuple(issues), result.exact)
    return reading.value, result
