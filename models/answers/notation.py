"""Read formulas written in the course's notation, safely, into sympy; and the bounds that
guard the reader.

``a1*c1 + a2*c12``, ``2a1 s2 (m2 lG2 + m3 a2)``, ``m2*[a1^2 + lG2^2 + 2*a1*lG2*c2]*th1d^2``,
``0,5*m1*lG1^2*th1d^2``, ``cos²(θ1)``, ``I4*(θ1' + θ2' + θ4')^2``,
``\\frac{1}{2} m_1 l_{G_1}^2 \\dot{\\theta}_1^2``… Text is **never** handed to ``eval``,
``sympify`` or ``parse_expr`` (they run Python's ``eval``): :mod:`models.answers.notation_tokens`
cuts it into tokens, :mod:`models.answers.notation_names` reads the names, and the small
recursive-descent parser below builds sympy objects directly, checking at each step:

* length (:data:`MAX_LENGTH` characters), nesting (:data:`MAX_DEPTH` levels), size
  (:data:`MAX_NODES` parts);
* each exponent a whole number of at most :data:`MAX_EXPONENT` (or a simple fraction),
  nested exponents multiplying to at most :data:`MAX_TOTAL_EXPONENT`, checked *before*
  sympy builds the power; numbers of at most :data:`MAX_NUMBER_BITS` bits.

Anything else raises :class:`NotationError` with a kind code (its sentence, in French and
English, is in ``content/notation.toml``). The reading decisions are listed there too
(``[help]``): implicit products, the decimal comma, powers of functions, primes…

Grammar (juxtaposition is a product, like ``*``, read left to right)::

    sum     := signs product (("+" | "-") signs product)*
    product := power (("*" | "/") signs power | power)*
    power   := atom ("^" exponent | superscript)?
    atom    := number | name | function | "(" sum ")" | "[" sum "]" | "{" sum "}"
             | \\frac {sum} {sum}
    function:= (cos | sin | tan | sqrt) ("^" n | superscript)? ( "(" sum ")" | name )
"""

from __future__ import annotations

import unicodedata
from collections.abc import Mapping
from dataclasses import dataclass
from fractions import Fraction
from typing import Any

import sympy as sp

from models.answers.notation_errors import NotationError
from models.answers.notation_names import glued_function, is_name, resolve
from models.answers.notation_tokens import Token, tokenize
from models.derivation import symbols as s

__all__ = [
    "MAX_DEPTH",
    "MAX_EXPONENT",
    "MAX_LENGTH",
    "MAX_NODES",
    "MAX_NUMBER_BITS",
    "MAX_TOTAL_EXPONENT",
    "NotationError",
    "Reading",
    "course_shorthand",
    "parse",
    "read",
]

#: Longest text read, in characters (a pasted expansion of 2T is about 550).
MAX_LENGTH = 2000
#: Deepest nesting of brackets, functions and fractions.
MAX_DEPTH = 40
#: Largest number of parts (numbers, names, operations) of a formula.
MAX_NODES = 2000
#: Largest exponent, in absolute value.
MAX_EXPONENT = 10
#: Largest product of nested exponents, ``(x^a)^b`` counting a·b.
MAX_TOTAL_EXPONENT = 20
#: Largest size of a number in a formula, in bits (about 120 decimal digits).
MAX_NUMBER_BITS = 400
#: Largest absolute value of a number as typed.
MAX_NUMBER = 10**12

_FUNCTIONS = {"cos": sp.cos, "sin": sp.sin, "tan": sp.tan, "sqrt": sp.sqrt}
_CLOSING = {"(": ")", "[": "]", "{": "}"}


@dataclass(frozen=True)
class Reading:
    """A formula as read: the sympy value and the notes a student should see.

    ``notes``: ``theta3`` (θ3 was read as the constant 0), ``theta3_derivative`` (θ̇3 or
    θ̈3 was read as 0).
    """

    value: Any
    notes: frozenset[str]


def read(text: Any, names: Mapping[str, Any] | None = None) -> Reading:
    """Read ``text`` into a sympy expression (or a Matrix, for vector names) and its notes.

    ``names`` adds allowed names, flattened (``H11``, ``C112``, a basis vector ``x1``).

    >>> read("2a1 s2 (m2 lG2 + m3 a2)").value
    2*a_1*(a_2*m_3 + l_{G_2}*m_2)*sin(theta_2)
    >>> read("th3dd").notes
    frozenset({'theta3_derivative'})
    """
    if not isinstance(text, str):
        raise NotationError("not_text")
    if len(text) > MAX_LENGTH:
        raise NotationError("too_long", length=len(text), limit=MAX_LENGTH)
    text = unicodedata.normalize("NFC", text)
    if not text.strip():
        raise NotationError("empty")
    tokens = tokenize(text)
    parser = _Parser(text, tokens, names or {})
    value = parser.sum(0).expr
    parser.finish()
    _check_sizes(value)
    return Reading(value, frozenset(parser.notes))


def parse(text: Any, names: Mapping[str, Any] | None = None) -> Any:
    """Parse ``text`` into a sympy expression (or a Matrix, for vector names): :func:`read`'s
    value.

    >>> parse("a1*c1 + a2*c12")
    a_1*cos(theta_1) + a_2*cos(theta_1 + theta_2)
    >>> parse("__import__('os')")  # doctest: +ELLIPSIS
    Traceback (most recent call last):
    ...
    models.answers.notation_errors.NotationError: The symbol “_” (column 1) has no meaning...
    """
    return read(text, names).value


def _check_sizes(value: Any) -> None:
    """Refuse what the parser's arithmetic produced but a check could not use."""
    if isinstance(value, sp.MatrixBase):
        return
    if not isinstance(value, sp.Basic):
        raise NotationError("not_text")
    if value.has(sp.zoo, sp.oo, -sp.oo, sp.nan):
        raise NotationError("division_by_zero")
    if value.has(sp.I):
        raise NotationError("complex")
    for node in sp.preorder_traversal(value):
        if isinstance(node, sp.Rational) and (
            abs(int(node.p)).bit_length() > MAX_NUMBER_BITS
            or int(node.q).bit_length() > MAX_NUMBER_BITS
        ):
            raise NotationError("number_too_large")
        if isinstance(node, sp.Pow) and node.exp.is_Number and abs(node.exp) > MAX_TOTAL_EXPONENT:
            raise NotationError("too_many_powers", limit=MAX_TOTAL_EXPONENT)


def _is_matrix(x: Any) -> bool:
    return isinstance(x, sp.MatrixBase)


class _Value:
    """A value being built and its *weight*: the product of the exponents it sits under."""

    __slots__ = ("expr", "weight")

    def __init__(self, expr: Any, weight: Fraction = Fraction(1)) -> None:
        self.expr = expr
        self.weight = weight


class _Parser:
    def __init__(self, text: str, tokens: list[Token], names: Mapping[str, Any]) -> None:
        self.text = text
        self.tokens = tokens
        self.k = 0
        self.names = names
        self.nodes = 0
        self.notes: set[str] = set()

    # -- helpers ---------------------------------------------------------------------------

    @property
    def tok(self) -> Token:
        return self.tokens[self.k]

    def advance(self) -> Token:
        token = self.tokens[self.k]
        self.k += 1
        return token

    def count(self, token: Token) -> None:
        self.nodes += 1
        if self.nodes > MAX_NODES:
            raise NotationError("too_large", limit=MAX_NODES, column=token.start + 1)

    def enter(self, depth: int) -> Token:
        """Take the token that opens a nested part (a bracket, a function, a fraction).

        Parameters
        ----------
        depth : the nesting the part opens at.

        Returns
        -------
        Token
            The opening token, counted.

        Raises
        ------
        NotationError
            ``too_large`` past :data:`MAX_NODES`, ``too_deep`` past :data:`MAX_DEPTH`.
        """
        token = self.advance()
        self.count(token)
        if depth + 1 > MAX_DEPTH:
            raise NotationError("too_deep", limit=MAX_DEPTH, column=token.start + 1)
        return token

    def fragment(self, start: int, end: int) -> str:
        return self.text[max(0, start) : end].strip()[:40]

    def starts_atom(self, token: Token) -> bool:
        return token.kind in ("num", "name", "func", "open", "frac")

    def finish(self) -> None:
        token = self.tok
        if token.kind == "end":
            return
        if token.kind == "close":
            raise NotationError("unopened", bracket=_CLOSING[token.value], column=token.start + 1)
        raise NotationError(  # pragma: no cover - the product loop takes every other token
            "unexpected_symbol", symbol=token.text, column=token.start + 1
        )

    # -- sums and products -------------------------------------------------------------------

    def signs(self) -> int:
        """Read leading signs (any number, no recursion): +1 or -1."""
        sign = 1
        while self.tok.kind == "op" and self.tok.value in "+-":
            if self.tok.value == "-":
                sign = -sign
            self.count(self.advance())
        return sign

    def sum(self, depth: int) -> _Value:
        terms: list[Any] = []
        weight = Fraction(1)
        sign = self.signs()
        while True:
            value = self.product(depth)
            weight = max(weight, value.weight)
            terms.append(value.expr if sign > 0 else -value.expr)
            token = self.tok
            if token.kind == "op" and token.value in "+-":
                self.count(self.advance())
                self.expect_operand(token)
                sign = (1 if token.value == "+" else -1) * self.signs()
                continue
            break
        if any(_is_matrix(t) for t in terms):
            total = terms[0]
            for t in terms[1:]:
                if _is_matrix(total) != _is_matrix(t):
                    raise NotationError("vector")
                total = total + t
            return _Value(total, weight)
        return _Value(sp.Add(*terms), weight)

    def expect_operand(self, op: Token) -> None:
        """After an operator: something to operate on, else say so."""
        token = self.tok
        if (
            token.kind == "end"
            or token.kind == "close"
            or (token.kind == "op" and token.value in "*/^")
        ):
            raise NotationError(
                "missing_operand",
                operator=op.text,
                column=op.start + 1,
                fragment=self.fragment(op.start - 12, token.end),
            )

    def product(self, depth: int) -> _Value:
        token = self.tok
        if token.kind == "op" and token.value in "*/^":
            raise NotationError(
                "missing_operand",
                operator=token.text,
                column=token.start + 1,
                fragment=self.fragment(token.start, token.end + 8),
            )
        if not self.starts_atom(token):
            self.not_an_atom(token)
        first = self.power(depth)
        factors = [first.expr]
        divisors: list[Any] = []
        weight = first.weight
        last_was_division = False
        while True:
            token = self.tok
            if token.kind == "op" and token.value in "*/":
                self.count(self.advance())
                self.expect_operand(token)
                sign = self.signs()
                value = self.power(depth)
                weight = max(weight, value.weight)
                expr = value.expr if sign > 0 else -value.expr
                if token.value == "*":
                    factors.append(expr)
                    last_was_division = False
                else:
                    if _is_matrix(expr):
                        raise NotationError("vector")
                    divisors.append(expr)
                    last_was_division = True
                continue
            if self.starts_atom(token):
                if token.kind == "num":
                    previous = self.tokens[self.k - 1]
                    raise NotationError(
                        "missing_operator",
                        column=token.start + 1,
                        fragment=self.fragment(previous.start, token.end),
                        left=previous.text,
                        right=token.text,
                    )
                if last_was_division and not token.space_before:
                    start = self.tokens[self.k - 2].start if self.k >= 2 else token.start
                    raise NotationError(
                        "ambiguous_division",
                        column=token.start + 1,
                        fragment=self.fragment(start, token.end),
                    )
                self.count(token)
                value = self.power(depth)
                weight = max(weight, value.weight)
                factors.append(value.expr)
                last_was_division = False
                continue
            break
        return _Value(self.multiply(factors, divisors), weight)

    def multiply(self, factors: list[Any], divisors: list[Any]) -> Any:
        matrices = [f for f in factors if _is_matrix(f)]
        if len(matrices) > 1:
            raise NotationError("vector")
        scalars = [f for f in factors if not _is_matrix(f)]
        for d in divisors:
            if d == 0:
                raise NotationError("division_by_zero")
        value = sp.Mul(*scalars) / sp.Mul(*divisors) if divisors else sp.Mul(*scalars)
        return value * matrices[0] if matrices else value

    def not_an_atom(self, token: Token) -> None:
        if token.kind == "end":
            if self.k == 0:
                raise NotationError("empty")
            previous = self.tokens[self.k - 1]
            raise NotationError(
                "missing_operand",
                operator=previous.text,
                column=previous.start + 1,
                fragment=self.fragment(previous.start - 12, previous.end),
            )
        if token.kind == "close":
            if self.k > 0 and self.tokens[self.k - 1].kind == "open":
                raise NotationError("empty_group", column=token.start)
            raise NotationError("unopened", bracket=_CLOSING[token.value], column=token.start + 1)
        if token.kind == "sup":
            raise NotationError(
                "missing_operand", operator=token.text, column=token.start + 1, fragment=token.text
            )
        raise NotationError("unexpected_symbol", symbol=token.text, column=token.start + 1)

    # -- powers --------------------------------------------------------------------------------

    def power(self, depth: int) -> _Value:
        base = self.atom(depth)
        token = self.tok
        if token.kind == "sup" or (token.kind == "op" and token.value == "^"):
            exponent = self.exponent(depth)
            if _is_matrix(base.expr):
                raise NotationError("vector")
            weight = base.weight * abs(exponent)
            if weight > MAX_TOTAL_EXPONENT:
                raise NotationError(
                    "too_many_powers", limit=MAX_TOTAL_EXPONENT, column=token.start + 1
                )
            if exponent < 0 and base.expr == 0:
                raise NotationError("division_by_zero")
            after = self.tok
            if after.kind == "sup" or (after.kind == "op" and after.value == "^"):
                raise NotationError(
                    "ambiguous_power",
                    column=after.start + 1,
                    fragment=self.fragment(token.start - 6, after.end + 4),
                )
            return _Value(
                base.expr ** sp.Rational(exponent.numerator, exponent.denominator),
                max(weight, Fraction(1)),
            )
        return base

    def exponent(self, depth: int) -> Fraction:
        """After ``^`` (or a superscript): a whole number up to :data:`MAX_EXPONENT` in absolute
        value, or a simple fraction (``^(1/2)``, ``^{-1/2}``)."""
        token = self.advance()
        self.count(token)
        if token.kind == "sup":
            value = Fraction(int(token.value))
        else:
            self.expect_operand(token)
            start = self.tok.start
            sign = self.signs()
            nxt = self.tok
            if nxt.kind == "num":
                self.advance()
                if not nxt.value.isdigit():
                    raise NotationError("exponent", column=nxt.start + 1, fragment=nxt.text)
                value = sign * Fraction(int(nxt.value[:4]))
            elif nxt.kind == "open":
                inner = self.group(depth)
                if not (isinstance(inner.expr, sp.Rational)):
                    raise NotationError(
                        "exponent", column=start + 1, fragment=self.fragment(start, self.tok.start)
                    )
                value = sign * Fraction(int(inner.expr.p), int(inner.expr.q))
            else:
                raise NotationError(
                    "exponent", column=nxt.start + 1, fragment=self.fragment(start, nxt.end)
                )
        if abs(value) > MAX_EXPONENT or value.denominator > 4:
            raise NotationError(
                "exponent",
                column=token.start + 1,
                fragment=self.fragment(token.start, self.tokens[self.k - 1].end),
                limit=MAX_EXPONENT,
            )
        return value

    # -- atoms ---------------------------------------------------------------------------------

    def atom(self, depth: int) -> _Value:
        token = self.tok
        if token.kind == "num":
            self.advance()
            self.count(token)
            return _Value(self.number(token))
        if token.kind == "name":
            self.advance()
            self.count(token)
            if self.tok.kind == "open" and not token.dots and not is_name(token.value, self.names):
                self.glued_function(token)
            value, notes = resolve(token.value, token.dots, self.names, token.start + 1)
            self.notes.update(notes)
            return _Value(value)
        if token.kind == "open":
            return self.group(depth)
        if token.kind == "func":
            return self.function(depth)
        if token.kind == "frac":
            return self.fraction(depth)
        self.not_an_atom(token)
        raise AssertionError  # pragma: no cover

    def glued_function(self, token: Token) -> None:
        """``a1cos(θ1)``: refuse with the suggestion ``a1*cos(θ1)``."""
        parts = glued_function(token.value, self.names)
        if parts is None:
            return
        depth, k = 0, self.k
        while k < len(self.tokens) and self.tokens[k].kind != "end":
            kind = self.tokens[k].kind
            depth += 1 if kind == "open" else -1 if kind == "close" else 0
            if depth == 0:
                break
            k += 1
        end = self.tokens[k].end if k < len(self.tokens) else len(self.text)
        argument = self.text[self.tok.start : end]
        suggestion = "*".join(parts[:-1]) + f"*{parts[-1]}{argument}"
        raise NotationError(
            "glued_names", name=token.text, column=token.start + 1, suggestion=suggestion[:60]
        )

    def number(self, token: Token) -> sp.Expr:
        try:
            value = Fraction(token.value)
        except (ValueError, ZeroDivisionError):
            raise NotationError(
                "number_format", column=token.start + 1, fragment=token.text
            ) from None
        if abs(value) > MAX_NUMBER:
            raise NotationError("number_too_large", column=token.start + 1)
        if value.denominator.bit_length() > MAX_NUMBER_BITS:
            raise NotationError("number_too_large", column=token.start + 1)
        return sp.Rational(value.numerator, value.denominator)

    def group(self, depth: int) -> _Value:
        opening = self.enter(depth)
        if self.tok.kind == "close":
            raise NotationError(
                "empty_group",
                column=opening.start + 1,
                fragment=self.fragment(opening.start, self.tok.end),
            )
        if self.tok.kind == "end":
            raise NotationError("unclosed", bracket=opening.text[-1], column=opening.start + 1)
        inner = self.sum(depth + 1)
        expr, weight = inner.expr, inner.weight
        closing = self.tok
        if closing.kind == "close":
            if closing.value != opening.value:
                raise NotationError(
                    "mismatched",
                    opening=opening.text.strip("\\"),
                    closing=closing.text[-1],
                    column=closing.start + 1,
                    open_column=opening.start + 1,
                )
            self.advance()
            return _Value(expr, weight)
        if closing.kind == "end":
            raise NotationError("unclosed", bracket=opening.text[-1], column=opening.start + 1)
        raise NotationError(  # pragma: no cover - sum() stops only at these
            "unexpected_symbol", symbol=closing.text, column=closing.start + 1
        )

    def function(self, depth: int) -> _Value:
        func = self.enter(depth)
        name = func.value
        power: Fraction | None = None
        token = self.tok
        if token.kind == "sup" or (token.kind == "op" and token.value == "^"):
            # cos²(θ1), cos^2(th1): the power of the function's value.
            power = self.exponent(depth)
            if power.denominator != 1 or power <= 0:
                raise NotationError(
                    "function_power",
                    function=name,
                    column=token.start + 1,
                    fragment=self.fragment(func.start, self.tok.end),
                )
        token = self.tok
        if token.kind == "open":
            arg = self.group(depth)
        elif token.kind == "name":
            # sin θ2, \cos\theta_1: the argument is one name.
            arg = self.atom(depth)
            after = self.tok
            if after.kind == "sup" or (after.kind == "op" and after.value == "^"):
                raise NotationError(
                    "ambiguous_function_power",
                    function=name,
                    column=after.start + 1,
                    fragment=self.fragment(func.start, after.end + 2),
                    argument=token.text.strip(),
                )
        elif token.kind == "num":
            raise NotationError(
                "bare_number_argument",
                function=name,
                column=token.start + 1,
                fragment=self.fragment(func.start, token.end + 4),
            )
        else:
            raise NotationError("function_argument", function=name, column=func.start + 1)
        if _is_matrix(arg.expr):
            raise NotationError("vector")
        value = _FUNCTIONS[name](arg.expr)
        weight = arg.weight / 2 if name == "sqrt" else arg.weight
        if power is not None:
            weight = max(weight, Fraction(1)) * power
            if weight > MAX_TOTAL_EXPONENT:
                raise NotationError(
                    "too_many_powers", limit=MAX_TOTAL_EXPONENT, column=func.start + 1
                )
            value = value ** int(power)
        return _Value(value, weight)

    def fraction(self, depth: int) -> _Value:
        """``\\frac{a}{b}`` (also ``\\frac12``: two single digits)."""
        frac = self.enter(depth)
        token = self.tok
        if token.kind == "num" and len(token.value) == 2 and token.value.isdigit():
            self.advance()
            num, den = int(token.value[0]), int(token.value[1])
            if den == 0:
                raise NotationError("division_by_zero")
            return _Value(sp.Rational(num, den))
        parts = []
        for _ in range(2):
            token = self.tok
            if token.kind != "open" or token.value != "{":
                raise NotationError(
                    "latex_argument", command="\\" + frac.value, column=frac.start + 1
                )
            parts.append(self.group(depth))
        numerator, denominator = parts
        if _is_matrix(denominator.expr):
            raise NotationError("vector")
        if denominator.expr == 0:
            raise NotationError("division_by_zero")
        return _Value(numerator.expr / denominator.expr, max(numerator.weight, denominator.weight))


def course_shorthand(expr: Any) -> Any:
    """Write cos/sin of θ1, θ2, θ4 and of their sums as the course's c_{ij}, s_{ij} symbols.

    For display only: the result is a sympy object whose symbols print as
    ``c_{12}``, ``s_{2}``…

    >>> course_shorthand(sp.cos(s.theta1 + s.theta2) * s.a2)
    a_2*c_{12}
    """
    return expr.xreplace(_SHORTHAND) if hasattr(expr, "xreplace") else expr


def _shorthand_table() -> dict[sp.Expr, sp.Symbol]:
    theta = {1: s.theta1, 2: s.theta2, 4: s.theta4}
    table: dict[sp.Expr, sp.Symbol] = {}
    for digits in ("1", "2", "4", "12", "14", "24", "124"):
        angle = sum((theta[int(k)] for k in digits), sp.S.Zero)
        table[sp.cos(angle)] = sp.Symbol(f"c_{{{digits}}}", real=True)
        table[sp.sin(angle)] = sp.Symbol(f"s_{{{digits}}}", real=True)
    return table


_SHORTHAND = _shorthand_table()
