"""The names of the notation: one scheme for the joint variables, their derivatives and the
parameters, read from a name as the tokenizer flattened it (``l_{G_2}`` → ``lG2``).

The scheme (also in ``content/notation.toml``, ``[help]``):

* a joint variable is a **stem** and an **index**: θ1 ``th1`` ``theta1`` ``t1`` ``θ1``
  ``theta_1`` ``\\theta_1`` ``q1``; θ2, θ4 alike; d3 ``d3`` ``d_3`` ``q3``. θ3 is the
  constant DH angle (0 as printed), read as 0 with a note;
* its derivatives: a **marker** after the index (``d`` or ``dot`` for the first, ``dd`` or
  ``ddot`` for the second, with or without ``_``: ``th1d``, ``theta1_dot``, ``d3dd``,
  ``q3d``), or after a θ stem (``thd1``, ``thetadot1``), or a **prime** (``θ1'``, ``d3''``),
  or a **dot** on the letter (``θ̇1``, ``ḋ3``, ``\\dot{\\theta}_1``), or the prefix ``dot_``
  (``dot_d3``). Marks add up (at most 2);
* the parameters ``a1 a2 d4 m1 m2 m3 lG1 lG2 I4 g``, with ``_`` anywhere and ``lg1`` for
  lG1; the shorthands ``c1 s2 c12 s124…`` (cos, sin of the sum of θ1, θ2, θ4 named by their
  indices, in any order); ``pi``;
* names a question adds: ``H11`` … ``H44``, ``G3`` in τ. ``B12`` and ``C112`` (C₁,₁₂) are
  refused everywhere with a sentence: they are what 3(c) asks to compute.
"""

from __future__ import annotations

import re
from collections.abc import Mapping
from functools import lru_cache
from typing import Any

import sympy as sp

from models.answers.notation_errors import NotationError
from models.derivation import symbols as s

_THETA = {1: s.theta1, 2: s.theta2, 4: s.theta4}
_BY_ORDER = (tuple(s.q), tuple(s.qd), tuple(s.qdd))
_MARKERS = {"d": 1, "dot": 1, "dd": 2, "ddot": 2}
_MARK = r"(?P<{}>ddot|dot|dd|d)"
_JOINT_PATTERNS = (
    # stem, optional marker, index, optional marker: th1d, thd1, theta1dot, q3d, t4dd
    re.compile(
        r"(?P<stem>theta|th|t|q)" + _MARK.format("mid") + r"?(?P<i>\d)" + _MARK.format("post") + "?"
    ),
    # d3, d3d, d3dot, d3dd (no marker before the index: "dd3" would be ambiguous)
    re.compile(r"(?P<stem>d)(?P<i>\d)" + _MARK.format("post") + "?"),
    # dot_d3, ddot_theta1 (the tokenizer drops the underscore)
    re.compile(r"(?P<pre>ddot|dot)(?P<stem>theta|th|t|q|d)(?P<i>\d)"),
)
_PARAMETERS = {
    "a1": s.a1,
    "a2": s.a2,
    "d4": s.d4,
    "m1": s.m1,
    "m2": s.m2,
    "m3": s.m3,
    "lG1": s.lG1,
    "lG2": s.lG2,
    "lg1": s.lG1,
    "lg2": s.lG2,
    "I4": s.I4,
    "g": s.g,
}
#: How a suggestion writes a parameter found by its lower-case spelling.
_CANONICAL = {"lg1": "lG1", "lg2": "lG2"}
_SHORTHAND = re.compile(r"(?P<f>[cs])(?P<digits>[124]{1,3})")
_COURSE_TERM = re.compile(r"H[1-4][1-4]|G[1-4]")
_COMPUTED_TERM = re.compile(r"B(?P<i>[1-4])(?P<j>[1-4])|C(?P<r>[1-4])(?P<a>[1-4])(?P<b>[1-4])")
#: Words for numbers a student may type, and the number to write instead.
NUMBER_WORDS: dict[str, str] = {
    "zéro": "0",
    "zero": "0",
    "nul": "0",
    "nulle": "0",
    "un": "1",
    "one": "1",
    "deux": "2",
    "two": "2",
    "demi": "1/2",
    "half": "1/2",
}


#: Longest name tried when looking for names written without a space (``a1c1``).
_MAX_SPLIT = 32
_FUNCTIONS = ("cos", "sin", "tan", "sqrt")


def _joint(flat: str) -> tuple[str, int, int] | None:
    """``(stem, index, order)`` of a joint variable's name, else None."""
    for pattern in _JOINT_PATTERNS:
        m = pattern.fullmatch(flat)
        if m is None:
            continue
        groups = m.groupdict()
        marks = [groups.get(k) for k in ("pre", "mid", "post")]
        present = [x for x in marks if x]
        if len(present) > 1:
            continue
        order = _MARKERS[present[0]] if present else 0
        return groups["stem"], int(groups["i"]), order
    return None


def resolve(
    flat: str,
    dots: int = 0,
    extra: Mapping[str, Any] | None = None,
    column: int = 0,
    explain: bool = True,
) -> tuple[Any, frozenset[str]]:
    """The sympy value of a name and the notes it calls for (``theta3``,
    ``theta3_derivative``); raises :class:`NotationError` if it is not a name of the scheme
    (with a suggestion if ``explain`` and one is clear).

    >>> resolve("theta1", 1)[0]
    thetadot_1
    >>> resolve("q3d")[0], resolve("lg2")[0]
    (ddot_3, l_{G_2})
    """
    if extra and flat in extra:
        if dots:
            raise NotationError("derivative_target", name=flat, column=column)
        return extra[flat], frozenset()
    joint = _joint(flat)
    if joint is not None:
        stem, index, order = joint
        order += dots
        if order > 2:
            raise NotationError("derivative_order", name=flat, column=column)
        if stem in ("theta", "th", "t"):
            if index == 3:
                note = "theta3_derivative" if order else "theta3"
                return sp.S.Zero, frozenset({note})
            if index in _THETA:
                return _BY_ORDER[order][index - 1], frozenset()
        elif stem == "q" and 1 <= index <= 4:
            return _BY_ORDER[order][index - 1], frozenset()
        elif stem == "d" and index == 3:
            return _BY_ORDER[order][2], frozenset()
        elif stem == "d" and index == 4:
            if order:
                raise NotationError("derivative_of_constant", name="d4", column=column)
            return s.d4, frozenset()
        raise NotationError("unknown_joint", name=flat, column=column)
    if flat in _PARAMETERS:
        if dots:
            raise NotationError("derivative_of_constant", name=flat, column=column)
        return _PARAMETERS[flat], frozenset()
    if flat == "pi":
        if dots:
            raise NotationError("derivative_of_constant", name=flat, column=column)
        return sp.pi, frozenset()
    m = _SHORTHAND.fullmatch(flat)
    if m is not None and len(set(m["digits"])) == len(m["digits"]):
        if dots:
            raise NotationError("derivative_target", name=flat, column=column)
        angle = sum((_THETA[int(k)] for k in sorted(m["digits"])), sp.S.Zero)
        return (sp.cos if m["f"] == "c" else sp.sin)(angle), frozenset()
    if explain:
        raise unknown(flat, extra, column)
    raise NotationError("unknown_name", name=flat, column=column)


def is_name(flat: str, extra: Mapping[str, Any] | None = None) -> bool:
    """Whether ``flat`` is a name of the scheme (or of ``extra``)."""
    try:
        resolve(flat, 0, extra, explain=False)
    except NotationError:
        return False
    return True


@lru_cache(maxsize=512)
def _split(flat: str, extra_names: frozenset[str]) -> tuple[str, ...] | None:
    """The fewest known names whose concatenation is ``flat`` (``a1c1`` → a1, c1), else None."""
    extra = dict.fromkeys(extra_names, sp.S.One)
    n = len(flat)
    best: list[tuple[str, ...] | None] = [None] * (n + 1)
    best[0] = ()
    for end in range(1, n + 1):
        for begin in range(max(0, end - 12), end):
            prefix = best[begin]
            if prefix is None:
                continue
            part = flat[begin:end]
            if is_name(part, extra) or (part in _FUNCTIONS and end < n):
                candidate = (*prefix, part)
                current = best[end]
                if current is None or len(candidate) < len(current):
                    best[end] = candidate
    found = best[n]
    return found if found is not None and len(found) > 1 else None


def glued_function(flat: str, extra: Mapping[str, Any] | None = None) -> tuple[str, ...] | None:
    """``a1cos`` before a bracket: the names and the function run together (a1, cos), else
    None (the argument in brackets follows, so the function may end the name)."""
    for f in _FUNCTIONS:
        prefix = flat[: -len(f)]
        if flat.endswith(f) and prefix and len(prefix) <= _MAX_SPLIT:
            if is_name(prefix, extra):
                return (prefix, f)
            parts = _split(prefix, frozenset(extra or ()))
            if parts is not None:
                return (*parts, f)
    return None


def _suggest(parts: tuple[str, ...]) -> str:
    """``a1*c1``, or ``cos(th1)`` for a function followed by its argument."""
    out: list[str] = []
    k = 0
    while k < len(parts):
        if parts[k] in _FUNCTIONS and k + 1 < len(parts):
            out.append(f"{parts[k]}({parts[k + 1]})")
            k += 2
        else:
            out.append(parts[k])
            k += 1
    return "*".join(out)


def computed_term(flat: str, column: int = 0) -> NotationError | None:
    """The refusal of a name of a B or C coefficient (``B12``, ``C112``, ``C121``), naming
    the quantity to check on its own; None for any other name.

    ``C121`` is the course's ``C112`` (the pair of velocities in increasing order) and
    ``C111`` its ``B11`` (the coefficient of θ̇1²): the sentence gives the course's name.
    """
    m = _COMPUTED_TERM.fullmatch(flat)
    if m is None:
        return None
    if m["i"]:
        name, quantity = flat, f"B[{int(m['i']) - 1},{int(m['j']) - 1}]"
    else:
        row, a, b = int(m["r"]), int(m["a"]), int(m["b"])
        if a == b:
            name, quantity = f"B{row}{a}", f"B[{row - 1},{a - 1}]"
        else:
            a, b = min(a, b), max(a, b)
            name = f"C{row}{a}{b}"
            quantity = f"C[{row - 1},{s.C_PAIRS.index((a, b))}]"
    if name != flat:
        return NotationError(
            "course_term_to_compute", name=flat, column=column, suggestion=name, quantity=quantity
        )
    return NotationError("course_term_to_compute", name=flat, column=column, quantity=quantity)


def unknown(flat: str, extra: Mapping[str, Any] | None, column: int) -> NotationError:
    """The error for a name outside the scheme, with a suggestion when one is clear."""
    computed = computed_term(flat, column)
    if computed is not None:
        return computed
    if _COURSE_TERM.fullmatch(flat):
        return NotationError("course_term_elsewhere", name=flat, column=column)
    if flat.lower() in NUMBER_WORDS:
        return NotationError(
            "word", word=flat, column=column, suggestion=NUMBER_WORDS[flat.lower()]
        )
    if flat.lower() in _FUNCTIONS and flat != flat.lower():
        # Sin(θ2), COS θ1: a function written with capitals.
        return NotationError("unknown_name", name=flat, column=column, suggestion=flat.lower())
    if len(flat) <= _MAX_SPLIT:
        parts = _split(flat, frozenset(extra or ()))
        if parts is not None:
            return NotationError(
                "glued_names", name=flat, column=column, suggestion=_suggest(parts)
            )
    for candidate in (flat.lower(), flat[:1].upper() + flat[1:].lower()):
        if candidate != flat and (len(candidate) > 2 or candidate in _PARAMETERS):
            if is_name(candidate, extra):
                suggestion = _CANONICAL.get(candidate, candidate)
                return NotationError(
                    "unknown_name", name=flat, column=column, suggestion=suggestion
                )
    return NotationError("unknown_name", name=flat, column=column)
