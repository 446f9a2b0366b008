"""Read formulas written in the course's plain notation, safely, into sympy.

``a1*c1 + a2*c12``, ``m3*d3d^2``, ``I4*(th1d + th2d + th4d)**2``… Names are the
course's: joint variables ``theta1``/``th1``/``θ1``, ``d3``; velocities
``th1d``/``theta1dot``/``θ̇1``, ``d3d``/``ḋ3``; accelerations ``th1dd``/``θ̈1``,
``d3dd``/``d̈3``; parameters ``a1 a2 d4 m1 m2 m3 lG1 lG2 I4 g``; the shorthands
``c1 s2 c12 s124…`` for cos/sin of sums of θ1, θ2, θ4; ``pi``; functions
``cos sin tan sqrt``. θ3 is the constant DH angle (0 as printed), so ``th3``
and its derivatives are 0.

Text is **never** handed to ``eval``, ``sympify`` or ``parse_expr`` (they run
Python's ``eval``). It is normalised, checked to be plain ASCII, parsed by
:func:`ast.parse` (which only builds a tree) and the tree is walked with a
whitelist of node types, names and functions, bounded in length, depth and
exponent size. Anything else raises :class:`NotationError` with a short
message fit to show a student.
"""

from __future__ import annotations

import ast
import unicodedata
from collections.abc import Callable, Mapping
from fractions import Fraction
from typing import Any

import sympy as sp

from models import symbols as s

MAX_LENGTH = 500
MAX_DEPTH = 40
MAX_EXPONENT = 10
MAX_NODES = 400


class NotationError(ValueError):
    """The text is not a formula of the course's notation; the message says why."""


_THETA = {1: s.theta1, 2: s.theta2, 4: s.theta4}

# Unicode spellings mapped to ASCII names before parsing (longest first).
_UNICODE = [
    ("θ\u0308", "thdd"),
    ("θ\u0307", "thd"),
    ("d\u0308", "ddd"),
    ("d\u0307", "dd_"),
    ("ḋ", "dd_"),
    ("θ", "th"),
    ("ϑ", "th"),
    ("·", "*"),
    ("×", "*"),
    ("−", "-"),
    ("²", "**2"),
    ("³", "**3"),
    ("π", "pi"),
    ("₁", "1"),
    ("₂", "2"),
    ("₃", "3"),
    ("₄", "4"),
]


def _base_names() -> dict[str, sp.Expr]:
    names: dict[str, sp.Expr] = {"pi": sp.pi}
    for i, sym, vel, acc in zip((1, 2, 3, 4), s.q, s.qd, s.qdd, strict=True):
        if i == 3:
            for spelled in ("d3",):
                names[spelled] = sym
            for spelled in ("d3d", "d3dot", "dd_3", "dot_d3", "d3_dot"):
                names[spelled] = vel
            for spelled in ("d3dd", "d3ddot", "ddd3", "ddot_d3", "d3_ddot"):
                names[spelled] = acc
            for spelled in (
                "th3",
                "theta3",
                "th3d",
                "theta3d",
                "theta3dot",
                "thd3",
                "th3dd",
                "theta3dd",
                "theta3ddot",
                "thdd3",
            ):
                names[spelled] = sp.S.Zero
            continue
        for stem in ("th", "theta", "t"):
            names[f"{stem}{i}"] = sym
            names[f"{stem}{i}d"] = vel
            names[f"{stem}{i}dot"] = vel
            names[f"{stem}{i}dd"] = acc
            names[f"{stem}{i}ddot"] = acc
        names[f"thetadot{i}"] = vel
        names[f"thetaddot{i}"] = acc
        names[f"thd{i}"] = vel
        names[f"thdd{i}"] = acc
    names.update(
        {
            "a1": s.a1,
            "a2": s.a2,
            "d4": s.d4,
            "m1": s.m1,
            "m2": s.m2,
            "m3": s.m3,
            "lG1": s.lG1,
            "lG2": s.lG2,
            "l_G1": s.lG1,
            "l_G2": s.lG2,
            "I4": s.I4,
            "g": s.g,
        }
    )
    # Shorthands c_ij…, s_ij… for sums of distinct angles among θ1, θ2, θ4.
    for digits in ("1", "2", "4", "12", "14", "24", "124"):
        angle = sum((_THETA[int(k)] for k in digits), sp.S.Zero)
        names[f"c{digits}"] = sp.cos(angle)
        names[f"s{digits}"] = sp.sin(angle)
    return names


BASE_NAMES: dict[str, sp.Expr] = _base_names()
FUNCTIONS: dict[str, Callable[[sp.Expr], sp.Expr]] = {
    "cos": sp.cos,
    "sin": sp.sin,
    "tan": sp.tan,
    "sqrt": sp.sqrt,
}


def _normalise(text: str) -> str:
    text = unicodedata.normalize("NFC", text)
    # NFC composes "d" + U+0307 into "ḋ"; undo that one so both spellings agree.
    text = text.replace("ḋ", "d\u0307")
    for uni, ascii_ in _UNICODE:
        text = text.replace(uni, ascii_)
    text = text.replace("^", "**")
    return text


def _bad_character(text: str) -> str | None:
    for ch in text:
        if ord(ch) > 127 or (not ch.isprintable() and ch not in " \t"):
            name = unicodedata.name(ch, "unknown")
            return f"unexpected character {ch!r} (U+{ord(ch):04X} {name})"
    return None


def parse(text: Any, names: Mapping[str, Any] | None = None) -> Any:
    """Parse ``text`` into a sympy expression (or a Matrix, for vector names).

    ``names`` adds allowed names (for instance ``H11`` or a basis vector ``x1``)
    to :data:`BASE_NAMES`.

    >>> parse("a1*c1 + a2*c12")
    a_1*cos(theta_1) + a_2*cos(theta_1 + theta_2)
    >>> parse("__import__('os')")
    Traceback (most recent call last):
    ...
    models.notation.NotationError: not allowed in a formula: the function '__import__'
    """
    if not isinstance(text, str):
        raise NotationError("expected text")
    if len(text) > MAX_LENGTH:
        raise NotationError(f"too long: {len(text)} characters, at most {MAX_LENGTH}")
    if not text.strip():
        raise NotationError("empty formula")
    normalised = _normalise(text)
    bad = _bad_character(normalised)
    if bad:
        raise NotationError(bad)
    if normalised.count("(") > MAX_DEPTH:
        raise NotationError(f"too many parentheses (at most {MAX_DEPTH})")
    try:
        tree = ast.parse(normalised.strip(), mode="eval")
    except (SyntaxError, ValueError, RecursionError, MemoryError) as exc:
        msg = exc.msg if isinstance(exc, SyntaxError) else "not a formula"
        raise NotationError(f"cannot read the formula: {msg}") from None
    allowed = dict(BASE_NAMES)
    if names:
        allowed.update(names)
    return _Builder(allowed).build(tree.body, 0)


class _Builder:
    def __init__(self, names: Mapping[str, Any]) -> None:
        self.names = names
        self.count = 0

    def build(self, node: ast.AST, depth: int) -> Any:
        self.count += 1
        if depth > MAX_DEPTH:
            raise NotationError(f"formula nested too deeply (at most {MAX_DEPTH} levels)")
        if self.count > MAX_NODES:
            raise NotationError(f"formula too large (at most {MAX_NODES} parts)")
        if isinstance(node, ast.Constant):
            return self.number(node.value)
        if isinstance(node, ast.Name):
            if node.id not in self.names:
                raise NotationError(f"unknown name {node.id!r}")
            return self.names[node.id]
        if isinstance(node, ast.UnaryOp) and isinstance(node.op, (ast.USub, ast.UAdd)):
            value = self.build(node.operand, depth + 1)
            return -value if isinstance(node.op, ast.USub) else value
        if isinstance(node, ast.BinOp):
            return self.binop(node, depth)
        if isinstance(node, ast.Call):
            return self.call(node, depth)
        raise NotationError(f"not allowed in a formula: {_describe(node)}")

    def number(self, value: object) -> sp.Expr:
        if isinstance(value, bool) or not isinstance(value, (int, float)):
            raise NotationError(f"not allowed in a formula: the constant {value!r}"[:120])
        if isinstance(value, int):
            if abs(value) > 10**12:
                raise NotationError("number too large")
            return sp.Integer(value)
        if value != value or abs(value) > 1e12:
            raise NotationError("number too large")
        frac = Fraction(repr(value))
        return sp.Rational(frac.numerator, frac.denominator)

    def binop(self, node: ast.BinOp, depth: int) -> Any:
        op = node.op
        if isinstance(op, ast.Pow):
            base = self.build(node.left, depth + 1)
            exponent = self.exponent(node.right)
            if isinstance(base, sp.MatrixBase):
                raise NotationError("a vector cannot be raised to a power")
            return base**exponent
        left = self.build(node.left, depth + 1)
        right = self.build(node.right, depth + 1)
        if isinstance(op, ast.Add):
            return left + right
        if isinstance(op, ast.Sub):
            return left - right
        if isinstance(op, ast.Mult):
            if isinstance(left, sp.MatrixBase) and isinstance(right, sp.MatrixBase):
                raise NotationError("two vectors cannot be multiplied")
            return left * right
        if isinstance(op, ast.Div):
            if isinstance(right, sp.MatrixBase):
                raise NotationError("cannot divide by a vector")
            if right == 0:
                raise NotationError("division by zero")
            return left / right
        raise NotationError(f"operator not allowed: {type(op).__name__}")

    def exponent(self, node: ast.AST) -> sp.Expr:
        sign = 1
        while isinstance(node, ast.UnaryOp) and isinstance(node.op, (ast.USub, ast.UAdd)):
            sign = -sign if isinstance(node.op, ast.USub) else sign
            node = node.operand
        if isinstance(node, ast.BinOp) and isinstance(node.op, ast.Div):
            num, den = _int_constant(node.left), _int_constant(node.right)
            if num is not None and den is not None:
                if abs(num) <= MAX_EXPONENT and 0 < den <= 4:
                    return sign * sp.Rational(num, den)
        whole = _int_constant(node)
        if whole is not None and abs(whole) <= MAX_EXPONENT:
            return sp.Integer(sign * whole)
        raise NotationError(
            f"exponents must be whole numbers from -{MAX_EXPONENT} to {MAX_EXPONENT} "
            "(or a simple fraction like 1/2)"
        )

    def call(self, node: ast.Call, depth: int) -> Any:
        if not isinstance(node.func, ast.Name) or node.func.id not in FUNCTIONS:
            raise NotationError(f"not allowed in a formula: {_describe(node.func)}")
        if node.keywords or len(node.args) != 1:
            raise NotationError(f"{node.func.id}() takes exactly one argument")
        arg = self.build(node.args[0], depth + 1)
        if isinstance(arg, sp.MatrixBase):
            raise NotationError(f"{node.func.id}() of a vector")
        return FUNCTIONS[node.func.id](arg)


def _int_constant(node: ast.AST) -> int | None:
    """The value of an integer literal node, else None."""
    if isinstance(node, ast.Constant) and type(node.value) is int:
        return node.value
    return None


def _describe(node: ast.AST) -> str:
    if isinstance(node, ast.Attribute):
        return "attribute access (.)"
    if isinstance(node, ast.Name):
        return f"the function {node.id!r}"
    if isinstance(node, ast.Call):
        return "a function call"
    if isinstance(node, ast.Subscript):
        return "indexing ([ ])"
    if isinstance(node, ast.Lambda):
        return "lambda"
    if isinstance(node, ast.Constant):
        return "that constant"
    return type(node).__name__


def course_shorthand(expr: Any) -> Any:
    """Write cos/sin of θ1, θ2, θ4 and of their sums as the course's c_{ij}, s_{ij} symbols.

    For display only: the result is a sympy object whose symbols print as
    ``c_{12}``, ``s_{2}``…

    >>> course_shorthand(sp.cos(s.theta1 + s.theta2) * s.a2)
    a_2*c_{12}
    """
    return expr.xreplace(_SHORTHAND) if hasattr(expr, "xreplace") else expr


def _shorthand_table() -> dict[sp.Expr, sp.Symbol]:
    table: dict[sp.Expr, sp.Symbol] = {}
    for digits in ("1", "2", "4", "12", "14", "24", "124"):
        angle = sum((_THETA[int(k)] for k in digits), sp.S.Zero)
        table[sp.cos(angle)] = sp.Symbol(f"c_{{{digits}}}", real=True)
        table[sp.sin(angle)] = sp.Symbol(f"s_{{{digits}}}", real=True)
    return table


_SHORTHAND = _shorthand_table()
