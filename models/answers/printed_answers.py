"""The exercise's printed answers, compared symbolically with the derivation.

The printed formulas are data in ``content/printed_answers.toml`` (each one as
printed in LaTeX and transcribed in the course's plain notation). This module
parses each transcription with the safe reader of :mod:`models.answers.notation`,
fetches the derived result it claims to be, and compares the two exactly:
a match, or a mismatch with the difference ``printed - derived``. The list of
errata is whatever this comparison finds; nobody types it.
"""

from __future__ import annotations

from dataclasses import dataclass, fields
from functools import lru_cache
from typing import Any

import sympy as sp

from content import load
from models.answers.answer_check.exact import is_identically_zero
from models.answers.notation import parse
from models.derivation import symbols as s
from models.derivation.derive import Derivation, derive


@dataclass(frozen=True)
class PrintedAnswer:
    """One printed result of the exercise, as transcribed in ``content/``."""

    id: str
    question: str
    quantity: str
    label: str
    kind: str
    latex: str
    printed: Any
    extra: dict[str, Any]


@dataclass(frozen=True)
class Comparison:
    """A printed result next to the derived one.

    ``difference`` is ``printed - derived`` simplified (a Matrix for matrices and
    vectors), or None where a difference has no meaning (shapes, sets).
    ``mismatched_entries`` lists the (row, column) of the entries that differ.
    """

    answer: PrintedAnswer
    printed: Any
    derived: Any
    matches: bool
    difference: Any
    mismatched_entries: tuple[tuple[int, int], ...]


@lru_cache(maxsize=1)
def printed_answers() -> tuple[PrintedAnswer, ...]:
    """Every printed answer of ``content/printed_answers.toml``, in the exercise's order."""
    data = load("printed_answers.toml")
    named = [f.name for f in fields(PrintedAnswer) if f.name != "extra"]
    return tuple(
        PrintedAnswer(
            **{name: item[name] for name in named},
            extra={k: v for k, v in item.items() if k not in named},
        )
        for item in data["answer"]
    )


def basis_vectors(d: Derivation) -> dict[str, sp.Matrix]:
    """The unit vectors x_i, y_i, z_i of R0…R4, each a column in R0 (names ``x0``…``z4``)."""
    frames = [sp.eye(4), *d.A0]
    out = {}
    for i, frame in enumerate(frames):
        for k, axis in enumerate("xyz"):
            out[f"{axis}{i}"] = frame[:3, k]
    return out


def derived_quantity(d: Derivation, quantity: str) -> Any:
    """The derived result a printed answer claims to be, by its ``quantity`` name."""
    zero_q = {x: 0 for x in s.q}
    table: dict[str, Any] = {
        "A1": d.A[0],
        "A2": d.A[1],
        "A3": d.A[2],
        "A4": d.A[3],
        "A02": d.A0[1],
        "A03": d.A0[2],
        "A04": d.A04,
        "A04_at_q0": d.A04.subs(zero_q),
        "omega_4": d.omega_4,
        "v_E": d.v_E,
        "J_vector": d.J_R0,
        "J_vector_shape": (d.J_R0.rows // 3, d.J_R0.cols),
        "J_R2": d.J_R2,
        "det_J_R2": d.det_J_R2,
        "det_J_R0": d.det_J_R0,
        "singular_theta2": d.singular_theta2,
        "2T": d.twice_T,
        "H": d.H,
        "V": d.V,
        "G": d.G,
        "B12": d.B[0, 1],
        "B21": d.B[1, 0],
        "C1_12": d.C[0, s.C_PAIRS.index((1, 2))],
    }
    for i in range(4):
        table[f"2T{i + 1}"] = d.twice_T_bodies[i]
        table[f"tau{i + 1}"] = d.tau[i]
    return table[quantity]


def display_form(d: Derivation, quantity: str) -> Any:
    """The derived result as the course would write it, for display next to the print:
    τ_i keep the names H_ij (see :func:`models.derivation.q3_dynamic_model.course_form`)."""
    if quantity.startswith("tau"):
        from models.derivation.q3_dynamic_model import course_form

        return course_form(d.H, d.B, d.C, d.G)[int(quantity[3:]) - 1]
    return derived_quantity(d, quantity)


def _tidy(e: sp.Expr) -> sp.Expr:
    """A difference written term by term in the joint velocities and accelerations."""
    e = sp.expand(sp.expand_trig(e))
    gens = [*s.qd, *s.qdd]
    try:
        poly = sp.Poly(e, *gens)
    except sp.PolynomialError:
        return sp.factor(sp.trigsimp(e))
    terms = []
    for monom, coeff in poly.terms():
        monomial = sp.Mul(*(x**k for x, k in zip(gens, monom, strict=True)))
        terms.append(sp.factor(sp.trigsimp(coeff)) * monomial)
    return sp.Add(*terms)


def _names_for(answer: PrintedAnswer, d: Derivation) -> dict[str, Any]:
    names: dict[str, Any] = dict(basis_vectors(d))
    if answer.quantity.startswith("tau"):
        # The printed τ_i use the names H_ij of the H printed in 3(a).
        printed_h = next(a for a in printed_answers() if a.quantity == "H")
        for i, row in enumerate(printed_h.printed):
            for j, text in enumerate(row):
                names[f"H{i + 1}{j + 1}"] = parse(text)
    return names


def parse_printed(answer: PrintedAnswer, d: Derivation) -> Any:
    """The printed transcription as a sympy object (expr, Matrix, tuple or Set)."""
    names = _names_for(answer, d)
    p = answer.printed
    if answer.kind == "expr":
        return parse(p, names)
    if answer.kind == "matrix":
        return sp.Matrix([[parse(e, names) for e in row] for row in p])
    if answer.kind == "vector":
        if isinstance(p, list):
            return sp.Matrix([parse(e, names) for e in p])
        return parse(p, names)
    if answer.kind == "vector_matrix":
        columns = []
        for j in range(len(p[0])):
            parts = []
            for row in p:
                v = parse(row[j], names)
                parts.append(
                    v if isinstance(v, sp.MatrixBase) else sp.zeros(3, 1) + v * sp.ones(3, 1)
                )
            columns.append(sp.Matrix.vstack(*parts))
        return sp.Matrix.hstack(*columns)
    if answer.kind == "shape":
        return tuple(p)
    if answer.kind == "zeros":
        value, period = parse(p["value"]), parse(p["period"])
        k = sp.Symbol("k", integer=True)
        return sp.ImageSet(sp.Lambda(k, value + k * period), sp.Integers).intersect(
            sp.Interval(-sp.pi, sp.pi)
        )
    raise ValueError(f"{answer.id}: unknown kind {answer.kind!r}")


def compare(answer: PrintedAnswer, d: Derivation | None = None) -> Comparison:
    """Compare one printed answer with the derivation (θ3 = 0, as printed)."""
    d = d or derive()
    printed = parse_printed(answer, d)
    derived = derived_quantity(d, answer.quantity)
    if answer.kind in ("shape", "zeros"):
        return Comparison(answer, printed, derived, printed == derived, None, ())
    if isinstance(derived, sp.MatrixBase):
        printed_m = sp.Matrix(printed)
        if printed_m.shape != derived.shape:
            return Comparison(answer, printed, derived, False, None, ())
        diff = (printed_m - derived).applyfunc(
            lambda e: sp.S.Zero if is_identically_zero(e) else _tidy(e)
        )
        bad = tuple((i, j) for i in range(diff.rows) for j in range(diff.cols) if diff[i, j] != 0)
        return Comparison(answer, printed, derived, not bad, diff, bad)
    diff = printed - derived
    matches = is_identically_zero(diff)
    return Comparison(answer, printed, derived, matches, sp.S.Zero if matches else _tidy(diff), ())


@lru_cache(maxsize=1)
def compare_all() -> tuple[Comparison, ...]:
    """Every printed answer compared with the derivation, in the exercise's order."""
    d = derive()
    return tuple(compare(a, d) for a in printed_answers())


def errata() -> tuple[Comparison, ...]:
    """The printed answers the comparison rejects."""
    return tuple(c for c in compare_all() if not c.matches)
