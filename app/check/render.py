"""Rendering, in the worker: the parsed answer and the data of the hints as text and MathML.

Runs in the worker process (slow printing is bounded by the check's time limit). The
text version writes formulas in the course's plain notation (``a2*c12*θ̇1``); the MathML
comes from sympy's LaTeX printer through :mod:`app.html.typeset`.
"""

from __future__ import annotations

from typing import Any

import sympy as sp
from sympy.printing.str import StrPrinter

from app.html import typeset
from models.answers import notation
from models.answers.answer_check import Issue
from models.derivation import symbols as s
from models.derivation.labels import Label


def _plain_names() -> dict[sp.Basic, sp.Symbol]:
    names: dict[sp.Basic, sp.Symbol] = {}
    for i, (x, v, a) in enumerate(zip(s.q, s.qd, s.qdd, strict=True)):
        if i == 2:
            names.update({x: sp.Symbol("d3"), v: sp.Symbol("ḋ3"), a: sp.Symbol("d̈3")})
        else:
            k = i + 1
            names.update({x: sp.Symbol(f"θ{k}"), v: sp.Symbol(f"θ̇{k}"), a: sp.Symbol(f"θ̈{k}")})
    for name, sym in s.PARAMETERS.items():
        names[sym] = sp.Symbol(name)
    names[sp.pi] = sp.Symbol("π")
    for digits in ("1", "2", "4", "12", "14", "24", "124"):
        for letter in "cs":
            names[sp.Symbol(f"{letter}_{{{digits}}}", real=True)] = sp.Symbol(f"{letter}{digits}")
    return names


_PLAIN = _plain_names()


class _PlainPrinter(StrPrinter):
    """sympy's text printer, with the course's |x| for sympy's ``Abs(x)``."""

    def _print_Abs(self, expr: sp.Abs) -> str:
        return f"|{self._print(expr.args[0])}|"


def plain(expr: Any) -> str:
    """An expression in the course's plain notation, for text (``a2*c12*θ̇1``, ``|c1|``)."""
    shown = notation.course_shorthand(expr)
    if hasattr(shown, "xreplace"):
        shown = shown.xreplace(_PLAIN)
    return _PlainPrinter().doprint(shown).replace("**", "^")


def item(expr: Any) -> dict[str, str]:
    """One formula, rendered: plain text, LaTeX and inline MathML."""
    tex = typeset.latex(expr)
    return {"text": plain(expr), "latex": tex, "mathml": typeset.mathml(tex, display=False)}


def _maths(text: str, tex: str) -> dict[str, str]:
    return {"text": text, "latex": tex, "mathml": typeset.mathml(tex, display=False)}


def _condition(conditions: list[tuple[sp.Symbol, sp.Expr]]) -> dict[str, str]:
    text = ", ".join(f"{plain(x)} = {plain(v)}" for x, v in conditions)
    tex = r",\ ".join(f"{typeset.latex(x)} = {typeset.latex(v)}" for x, v in conditions)
    return _maths(text, tex)


def _range(x: sp.Symbol, lo: sp.Expr, hi: sp.Expr) -> dict[str, str]:
    text = f"{plain(lo)} ≤ {plain(x)} ≤ {plain(hi)}"
    tex = rf"{typeset.latex(lo)} \le {typeset.latex(x)} \le {typeset.latex(hi)}"
    return _maths(text, tex)


def _template(issue: Issue) -> str:
    """The hint's template: its code, or a variant that says more."""
    code, data = issue.code, issue.data
    if code == "wrong_variable" and "term" in data:
        return "wrong_variable_term"
    if code == "set_missing" and list(data.get("values", ())) == [sp.pi]:
        return "set_missing_folded"
    if code == "wrong_shape":  # "1 row of 1 entry", not "1 rows of 1 entries"
        one_row, one_col = data.get("got_rows") == 1, data.get("got_cols") == 1
        return code + ("_one_row" if one_row else "") + ("_one_entry" if one_col else "")
    if code == "entries_wrong" and data.get("count") == 1:
        return "entry_wrong"
    if code in ("factor", "factor_terms") and data.get("factor") in (2, sp.Rational(1, 2)):
        return f"{code}_{'double' if data['factor'] == 2 else 'half'}"
    return code


def render_issue(issue: Issue) -> dict[str, Any]:
    """``{"code", "template", "values"}``: plain data that crosses the worker's pipe."""
    values: dict[str, list[dict[str, str]]] = {}
    for key, value in issue.data.items():
        if key == "configurations":
            values[key] = [_condition(c) for c in value]
        elif key == "ranges":
            values[key] = [_range(*r) for r in value]
        elif key == "count":
            values[key] = [{"text": str(value)}]
        elif isinstance(value, Label):
            values[key] = [_maths(value.text, value.latex)]
        elif isinstance(value, str):
            values[key] = [{"text": value}]
        elif isinstance(value, (list, tuple)):
            values[key] = [
                _maths(v.text, v.latex) if isinstance(v, Label) else item(v) for v in value
            ]
        else:
            values[key] = [item(value)]
    return {"code": issue.code, "template": _template(issue), "values": values}


def echo(expr: Any) -> dict[str, str | None]:
    """The answer as understood: LaTeX and display MathML (None if printing fails)."""
    try:
        tex = typeset.latex(expr)
        return {"latex": tex, "mathml": typeset.mathml(tex)}
    except Exception:  # printing can fail on extreme numbers: still give the verdict
        return {"latex": None, "mathml": None}
