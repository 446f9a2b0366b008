"""Typesetting: sympy objects and numbers → LaTeX → MathML (browsers render MathML natively).

No algebra here: expressions come from :mod:`models` and are only printed,
with the course's shorthand (``c_{12}``…) from :func:`models.notation.course_shorthand`.
"""

from __future__ import annotations

import html
from collections.abc import Sequence
from functools import lru_cache
from typing import Any

import numpy as np
import sympy as sp
from latex2mathml.converter import convert

from models.notation import course_shorthand


def latex(obj: Any) -> str:
    """LaTeX of a sympy expression or Matrix in the course's notation (bmatrix for matrices)."""
    return sp.latex(course_shorthand(obj), mat_str="bmatrix", mat_delim="")


@lru_cache(maxsize=4096)
def mathml(tex: str, display: bool = True) -> str:
    """MathML for trusted LaTeX (from sympy or the content files, never from a user)."""
    return convert(tex, display="block" if display else "inline")


def formula(obj: Any, lhs: str | None = None, relation: str = "=") -> dict[str, str]:
    """``{"latex", "mathml"}`` of a symbolic result, optionally as ``lhs = …``."""
    tex = latex(obj)
    if lhs:
        tex = f"{lhs} {relation} {tex}"
    return {"latex": tex, "mathml": mathml(tex)}


def number(x: float, digits: int = 4) -> str:
    """A number in plain LaTeX: fixed digits, no ``-0``."""
    if abs(x) < 0.5 * 10**-digits:
        x = 0.0
    return f"{x:.{digits}f}"


def numeric_matrix_latex(values: Sequence[Any] | np.ndarray, digits: int = 4) -> str:
    """LaTeX bmatrix of a numeric array (1-D arrays as a column)."""
    arr = np.asarray(values, dtype=float)
    if arr.ndim == 0:
        return number(float(arr), digits)
    if arr.ndim == 1:
        arr = arr[:, None]
    rows = [" & ".join(number(float(x), digits) for x in row) for row in arr]
    return r"\begin{bmatrix}" + r" \\ ".join(rows) + r"\end{bmatrix}"


def numeric(values: Any, lhs: str | None = None, digits: int = 4, unit: str = "") -> str:
    """MathML of live numbers, e.g. ``{}^0A_4 = [ … ]``."""
    tex = numeric_matrix_latex(values, digits)
    if lhs:
        tex = f"{lhs} = {tex}"
    if unit:
        tex = rf"{tex} \ \mathrm{{{unit}}}"
    return convert(tex, display="block")


def text(value: str) -> str:
    """Escape text for HTML (anything not produced by this module)."""
    return html.escape(value, quote=True)


def rich_text(value: str) -> str:
    """Trusted prose with ``$…$`` maths (from ``content/``): escaped text, inline MathML."""
    parts = value.split("$")
    out = []
    for i, part in enumerate(parts):
        if i % 2:
            try:
                out.append(mathml(part, display=False))
            except Exception:  # a formula latex2mathml cannot read: show it as text
                out.append(f"<code>{text(part)}</code>")
        else:
            out.append(text(part).replace("\n\n", "<br><br>"))
    return "".join(out)
