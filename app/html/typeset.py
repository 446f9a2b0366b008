"""Typesetting: sympy objects and numbers → LaTeX → MathML (browsers render MathML natively).

No algebra here: expressions come from :mod:`models` and are only printed,
with the course's shorthand (``c_{12}``…) from :func:`models.answers.notation.course_shorthand`.
"""

from __future__ import annotations

import html
import re
import unicodedata
from functools import lru_cache
from typing import Any

import numpy as np
import sympy as sp
from latex2mathml.converter import convert

from app.html.linebreak import break_lines
from models.answers.notation import course_shorthand


def latex(obj: Any) -> str:
    """Return the LaTeX of a sympy expression or Matrix in the course's notation.

    Parameters
    ----------
    obj : sympy.Expr or sympy.Matrix
        A derived result.

    Returns
    -------
    str
        LaTeX (``bmatrix`` for matrices), with the course's names (s1, c12, θ̇1…).
    """
    return sp.latex(course_shorthand(obj), mat_str="bmatrix", mat_delim="")


_ALIGNED = re.compile(r"\\begin\{aligned\}(.*?)\\end\{aligned\}", re.S)
_CELL_ALIGN = re.compile(r'<mtd columnalign="(right|left)"')


def _aligned_as_array(match: re.Match[str]) -> str:
    """``aligned`` (which latex2mathml does not read) as an ``array`` of right-left pairs."""
    body = match.group(1)
    columns = 1 + max(row.count("&") for row in body.split(r"\\"))
    spec = ("rl" * columns)[:columns]
    return rf"\begin{{array}}{{{spec}}}{body}\end{{array}}"


@lru_cache(maxsize=4096)
def mathml(tex: str, display: bool = True) -> str:
    """Convert trusted LaTeX (from sympy or the content files, never from a user) to MathML.

    A display formula too wide for the panel is broken over lines, by terms
    (:func:`app.html.linebreak.break_lines`). ``aligned`` blocks become tables whose cells
    are aligned on their ``&`` (MathML Core ignores ``columnalign``, so the alignment is
    also written as a style).

    Parameters
    ----------
    tex : str
        The LaTeX.
    display : bool
        A displayed formula (else inline).

    Returns
    -------
    str
        One ``<math>`` element.
    """
    if display:  # a sum too wide for the panel (or the key's page): lines, by terms
        tex = break_lines(tex)
    out = convert(_ALIGNED.sub(_aligned_as_array, tex), display="block" if display else "inline")
    return _CELL_ALIGN.sub(
        lambda m: (
            f'<mtd columnalign="{m.group(1)}" style="text-align:{m.group(1)};'
            f'padding-left:0;padding-right:0"'
        ),
        out,
    )


def formula(obj: Any, lhs: str | None = None, relation: str = "=") -> dict[str, str]:
    """Typeset a symbolic result.

    Parameters
    ----------
    obj : sympy.Expr or sympy.Matrix
        The result.
    lhs : str or None
        LaTeX of its left-hand side, to write ``lhs = …``.
    relation : str
        The relation written after ``lhs``.

    Returns
    -------
    dict
        ``{"latex": …, "mathml": …}``.
    """
    tex = latex(obj)
    if lhs:
        tex = f"{lhs} {relation} {tex}"
    return {"latex": tex, "mathml": mathml(tex)}


_DOTS = {"": "", "dot": "\u0307", "ddot": "\u0308"}
_SUPERSCRIPTS = str.maketrans("0123456789", "⁰¹²³⁴⁵⁶⁷⁸⁹")


def _plain_name(name: str) -> str:
    """A sympy symbol's name as the course writes it in plain text: ``thetadot_1`` → θ̇1,
    ``ddot_3`` → ḋ3 (the velocity of d3), ``l_{G_2}`` → lG2, ``c_{12}`` → c12."""
    flat = re.sub(r"[{}_]", "", name)
    joint = re.fullmatch(r"theta(dot|ddot)?(\d)", flat)
    if joint:
        return f"θ{_DOTS[joint.group(1) or '']}{joint.group(2)}"
    # d_3, its velocity ddot_3 and acceleration dddot_3 (d + dot, d + ddot).
    length = re.fullmatch(r"d(dot|ddot)?(\d)", flat)
    if length:
        return f"d{_DOTS[length.group(1) or '']}{length.group(2)}"
    return flat


def plain(obj: Any) -> str:
    """Write a result as one line of plain text in the course's notation (a terminal's).

    Parameters
    ----------
    obj : sympy.Expr or sympy.Matrix
        The result.

    Returns
    -------
    str
        E.g. ``2 a1 s2 (m2 lG2 + m3 a2) θ̇2²``, ``m3 d3² − m3 ḋ3²``.
    """
    expr = course_shorthand(obj)
    names = {x: sp.Symbol(_plain_name(x.name)) for x in getattr(expr, "free_symbols", ())}
    text = sp.sstr(expr.xreplace(names) if names else expr, order="none")
    text = re.sub(r"\*\*(\d+)", lambda m: m.group(1).translate(_SUPERSCRIPTS), text)
    text = text.replace("*", " ").replace(" - ", " − ").replace("-", "−")
    return unicodedata.normalize("NFC", text)  # ḋ as one character, as the sliders write it


def number(x: float, digits: int = 4) -> str:
    """Write ``x`` in plain LaTeX with ``digits`` fixed digits, never ``-0``."""
    if abs(x) < 0.5 * 10**-digits:
        x = 0.0
    return f"{x:.{digits}f}"


def _inner(tex: str) -> str:
    """The MathML of trusted LaTeX without its ``<math>`` wrapper (cached)."""
    full = mathml(tex, display=False)
    return full[full.index(">") + 1 : full.rindex("</math>")]


_MINUS = "\u2212"
#: The box of every live number (em): the same height and depth whatever its digits, so a
#: slider move changes the text of a panel but not its size (the browser then lays out and
#: paints the new digits only, and the panel's scrollbar does not move).
NUMBER_HEIGHT_EM = 0.7
NUMBER_DEPTH_EM = 0.05
_PHANTOM_MINUS = f'<mphantom><mo lspace="0" rspace="0">{_MINUS}</mo></mphantom>'


def _mn(x: float, digits: int) -> str:
    """One live number in a box of fixed height and depth, its sign's place kept by an
    invisible minus when it has none (so 0.5 and −0.5 are as wide)."""
    return _boxed(number(x, digits))


@lru_cache(maxsize=8192)
def _boxed(shown: str) -> str:
    """The box of :func:`_mn` around a number already written (cached: a pose's numbers
    repeat, 0.0000 and 1.0000 most of all)."""
    sign = "" if shown.startswith("-") else _PHANTOM_MINUS
    return (
        f'<mpadded height="{NUMBER_HEIGHT_EM}em" depth="{NUMBER_DEPTH_EM}em">'
        f"{sign}<mn>{shown.replace('-', _MINUS)}</mn></mpadded>"
    )


@lru_cache(maxsize=256)
def _lhs_mathml(lhs: str) -> str:
    """The MathML of a left-hand side and its ``=`` (cached: the panels have a few dozen)."""
    return f"{_inner(lhs)}<mo>=</mo>"


@lru_cache(maxsize=64)
def _unit_mathml(unit: str) -> str:
    """The MathML of a unit written after a value (cached)."""
    return f'<mspace width="0.4em"/><mtext>{html.escape(unit)}</mtext>'


def numeric(values: Any, lhs: str | None = None, digits: int = 4, unit: str = "") -> str:
    """Typeset live numbers as MathML, written directly.

    No LaTeX round trip: the panels redraw these on every slider move.

    Parameters
    ----------
    values : array_like
        A number, a vector (a column) or a matrix.
    lhs : str or None
        LaTeX of the left-hand side, e.g. ``{}^0A_4``.
    digits : int
        Digits after the point.
    unit : str
        A unit written after the value.

    Returns
    -------
    str
        One displayed ``<math>`` element.
    """
    arr = np.asarray(values, dtype=float)
    if arr.ndim == 0:
        body = _mn(float(arr), digits)
    else:
        if arr.ndim == 1:
            arr = arr[:, None]
        # tolist() gives Python floats at once (float(x) per numpy scalar costs more).
        rows = "".join(
            "<mtr>" + "".join([f"<mtd>{_mn(x, digits)}</mtd>" for x in row]) + "</mtr>"
            for row in arr.tolist()
        )
        body = f"<mrow>{_OPEN}<mtable>{rows}</mtable>{_CLOSE}</mrow>"
    return (
        '<math xmlns="http://www.w3.org/1998/Math/MathML" display="block"><mrow>'
        + (_lhs_mathml(lhs) if lhs else "")
        + body
        + (_unit_mathml(unit) if unit else "")
        + "</mrow></math>"
    )


_OPEN = '<mo stretchy="true">[</mo>'
_CLOSE = '<mo stretchy="true">]</mo>'


def text(value: str) -> str:
    """Escape text for HTML (anything not produced by this module), quotes included."""
    return html.escape(value, quote=True)


def rich_text(value: str) -> str:
    """Typeset trusted prose with ``$…$`` maths (from ``content/``): escaped text, inline MathML."""
    parts = value.split("$")
    out = []
    for i, part in enumerate(parts):
        if i % 2:
            try:
                out.append(mathml(part, display=False))
            except Exception:  # a formula latex2mathml cannot read: show it as text
                out.append(f"<code>{text(part)}</code>")
        else:
            prose = text(part).replace("\n\n", "<br><br>")
            out.append(re.sub(r"\*\*(.+?)\*\*", r"<b>\1</b>", prose))  # the text's **bold**
    return "".join(out)
