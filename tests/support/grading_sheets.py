"""Answer sheets for the grading tests and benchmark, with right answers printed from the
derivation in the course's plain notation (what a student who got everything right types)."""

from __future__ import annotations

import random
from typing import Any

import sympy as sp

from models import derive
from models.answers.notation import course_shorthand
from models.derivation import symbols as s


def _names() -> dict[sp.Basic, sp.Symbol]:
    names: dict[sp.Basic, sp.Symbol] = {}
    for i, (x, v, a) in enumerate(zip(s.q, s.qd, s.qdd, strict=True)):
        base = "d3" if i == 2 else f"th{i + 1}"
        names.update({x: sp.Symbol(base), v: sp.Symbol(base + "d"), a: sp.Symbol(base + "dd")})
    for name, sym in s.PARAMETERS.items():
        names[sym] = sp.Symbol(name)
    for digits in ("1", "2", "4", "12", "14", "24", "124"):
        for letter in "cs":
            names[sp.Symbol(f"{letter}_{{{digits}}}", real=True)] = sp.Symbol(f"{letter}{digits}")
    return names


def plain(expr: sp.Expr) -> str:
    """``expr`` in plain notation: ``a1*c1 + a2*c12``, ``th1d``, ``d3dd``…"""
    return sp.sstr(course_shorthand(expr).xreplace(_names()))


def right_answers() -> dict[str, tuple[str, str]]:
    """Every checkable quantity of the exercise: (question, right answer in plain notation)."""
    d = derive()
    out: dict[str, tuple[str, str]] = {}
    for i in range(4):
        for j in range(4):
            out[f"A04[{i},{j}]"] = ("1b", plain(d.A04[i, j]))
    for k in range(3):
        out[f"omega_4[{k}]"] = ("2a", plain(d.omega_4[k]))
        out[f"v_E[{k}]"] = ("2a", plain(d.v_E[k]))
    for i in range(6):
        for j in range(4):
            out[f"J_R0[{i},{j}]"] = ("2b", plain(d.J_R0[i, j]))
    out["det_J_R2"] = ("2c", plain(d.det_J_R2))
    out["det_J_R0"] = ("2c", plain(d.det_J_R0))
    for k in range(4):
        out[f"2T{k + 1}"] = ("3a", plain(d.twice_T_bodies[k]))
    out["2T"] = ("3a", plain(d.twice_T))
    for i in range(4):
        for j in range(4):
            out[f"H[{i},{j}]"] = ("3a", plain(d.H[i, j]))
    out["V"] = ("3b", plain(d.V))
    for k in range(4):
        out[f"G[{k}]"] = ("3b", plain(d.G[k]))
    for i in range(4):
        for j in range(4):
            out[f"B[{i},{j}]"] = ("3c", plain(d.B[i, j]))
        for j in range(6):
            out[f"C[{i},{j}]"] = ("3c", plain(d.C[i, j]))
        out[f"tau{i + 1}"] = ("3c", plain(d.tau[i]))
    return out


def right_results() -> dict[str, tuple[str, str]]:
    """:func:`right_answers` and the results that are not one formula: ⁰A₄ at q = 0 whole
    (a matrix), the size of J⃗ and the singular set (typed as a student would)."""
    d = derive()
    at_zero = d.A04.xreplace({x: 0 for x in s.q})
    rows = "; ".join(", ".join(plain(at_zero[i, j]) for j in range(4)) for i in range(4))
    return {
        **right_answers(),
        "A04_q0": ("1b", rows),
        "J_vec_shape": ("2b", "2 × 4"),
        "singular_set": ("2c", "θ2 = 0 [π]"),
    }


def class_of_sheets(
    n_sheets: int, n_answers: int, distinct: bool, seed: int = 15
) -> list[dict[str, Any]]:
    """``n_sheets`` sheets of ``n_answers`` answers: right, a sign error, a missing factor
    or an unreadable text, at random. ``distinct`` makes every text unique (``+ 0*k``)."""
    rng = random.Random(seed)
    answers = right_answers()
    ids = sorted(answers)
    sheets = []
    for k in range(n_sheets):
        items = []
        for quantity in rng.sample(ids, n_answers):
            question, right = answers[quantity]
            kind = rng.choice(["right", "right", "sign", "factor", "unreadable"])
            text = {
                "right": right,
                "sign": f"-({right})",
                "factor": f"2*({right})",
                "unreadable": f"{right} + (",
            }[kind]
            if distinct and kind != "unreadable":
                text = f"{text} + 0*{k + 1}"
            items.append({"question": question, "quantity": quantity, "answer": text})
        sheets.append({"student": f"Student {k + 1:02d}", "answers": items})
    return sheets
