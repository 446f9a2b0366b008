"""Check a student's answer to one result of the exercise, and say what is wrong with it.

Pure sympy (and numpy for the numeric probes); no web code. The app runs
:func:`check_text` in a worker process with a time limit (see :mod:`app.check`).

The catalogue
-------------
:func:`catalogue` lists every checkable result, by id, with the question it
answers and the derived expression from :func:`models.derivation.derive`
(θ3 = 0, as printed). Matrix and vector ids use **0-based** ``[row, column]``
indices, like sympy; labels use the course's 1-based indices:

* ``1b``: ``A04[i,j]`` (the 16 entries of ⁰A₄);
* ``2a``: ``omega_4[k]`` and ``v_E[k]`` (components on x₀, y₀, z₀ for k = 0, 1, 2);
* ``2c``: ``det_J_R2`` (det ²J, the course's) and ``det_J_R0`` (det ⁰J = −det ²J);
* ``3a``: ``2T1`` … ``2T4``, ``2T``, ``H[i,j]``;
* ``3b``: ``G[i]`` (``G[2]`` is G₃ = −m₃g) and ``V`` (accepted up to a constant);
* ``3c``: ``B[i,j]`` (coefficient of q̇ⱼ² in τᵢ), ``C[i,k]`` (coefficient of the
  product q̇ₐq̇_b in τᵢ, where (a, b) = :data:`models.symbols.C_PAIRS` [k], 1-based:
  k = 0…5 ↔ 12, 13, 14, 23, 24, 34; so ``C[0,0]`` is the course's C₁₁₂), and
  ``tau1`` … ``tau4`` (which may use the names ``H11`` … ``H44`` of 3a, as printed).

The check
---------
:func:`check` decides equality **exactly**: the difference, with tan written as
sin/cos and :func:`sympy.expand_trig` applied, is written as a polynomial in
sᵢ = sin θᵢ, cᵢ = cos θᵢ and reduced modulo sᵢ² + cᵢ² − 1 (zero iff the
difference is identically zero); anything that is not a trigonometric polynomial
goes to :func:`sympy.simplify`. Hints come from numeric probes at a few random
configurations (fast, and they never decide the verdict alone except when the
exact test cannot conclude): the whole answer negated or scaled, a term missing,
extra or with the wrong sign (term by term in the joint velocities for ω, V_E,
2T, τ: each product of velocities is compared separately), a variable used in
place of another, sin for cos, equality only at some configurations.
"""

from __future__ import annotations

import ast
import itertools
import math
from collections.abc import Callable, Iterable, Mapping, Sequence
from dataclasses import dataclass, field
from fractions import Fraction
from functools import lru_cache
from typing import Any, Literal

import numpy as np
import sympy as sp

from models import notation
from models import symbols as s
from models.derivation import derive

#: The questions that ask for results, in the exercise's order.
QUESTIONS: tuple[str, ...] = ("1b", "2a", "2c", "3a", "3b", "3c")

#: Largest product of nested exponents, ``(x**a)**b`` counting a·b (the parser bounds each one).
MAX_TOTAL_EXPONENT = 20
#: Largest size of a number in an answer, in bits (about 120 decimal digits).
MAX_NUMBER_BITS = 400
#: Above this estimated number of terms once expanded, no term-by-term analysis (too costly).
MAX_EXPANDED_TERMS = 2000
#: Number of random configurations of the numeric probes.
PROBES = 8

Verdict = Literal["right", "wrong"]

#: Every hint code :func:`check` may return, for the text files of the app.
HINT_CODES: tuple[str, ...] = (
    "simplify_further",  # right, but the question asks for a simpler form
    "numerically_equal",  # right at every probe, the exact test could not conclude
    "up_to_constant",  # right up to an additive constant (the potential V)
    "should_be_zero",  # the expected result is 0
    "is_not_zero",  # the answer is 0, the expected result is not
    "sign",  # the whole answer has the wrong sign
    "factor",  # the answer is a constant multiple of the expected result ({factor})
    "coefficient_only",  # a B or C entry written with its velocity product
    "sin_cos",  # sin and cos swapped
    "wrong_variable",  # {used} in place of {expected} (in {term} if given)
    "missing_variable",  # the result depends on {variables}, the answer does not
    "unexpected_variable",  # the answer depends on {variables}, the result does not
    "missing_terms",  # {terms} of the result are missing
    "extra_terms",  # {terms} of the answer are not in the result
    "sign_terms",  # {terms} of the answer have the wrong sign
    "wrong_terms",  # {terms} of the answer are wrong ({count} terms of the result unmatched)
    "factor_terms",  # {terms} of the answer are off by a constant factor
    "wrong_coefficient",  # the coefficient of {terms} (velocity products) is wrong
    "equal_at_some_configurations",  # equal only at {configurations}
    "not_simplified_equal",  # the difference does not simplify to 0 (no specific mistake found)
)


# --------------------------------------------------------------------------------------------
# Catalogue


@dataclass(frozen=True)
class Quantity:
    """One checkable result.

    ``label`` is plain Unicode, ``latex`` the same for typesetting, ``expr`` the
    derived expression. ``simplest`` marks results the question asks in their
    simplest form (1b, 2a), ``up_to_constant`` the potential, ``velocity_product``
    the product of joint velocities a B or C entry multiplies in τ, ``h_names``
    that the answer may use the names ``H11`` … ``H44`` (τ, as printed).
    """

    id: str
    question: str
    label: str
    latex: str
    expr: sp.Expr
    simplest: bool = False
    up_to_constant: bool = False
    velocity_product: sp.Expr | None = None
    h_names: Mapping[str, sp.Expr] | None = None


_SUB = str.maketrans("0123456789", "₀₁₂₃₄₅₆₇₈₉")
_AXES = ("x", "y", "z")


def _sub(n: int | str) -> str:
    return str(n).translate(_SUB)


@lru_cache(maxsize=1)
def catalogue() -> dict[str, Quantity]:
    """Every checkable result by id, in the exercise's order (see the module's docstring)."""
    d = derive()
    out: list[Quantity] = []
    for i in range(4):
        for j in range(4):
            out.append(
                Quantity(
                    f"A04[{i},{j}]",
                    "1b",
                    f"⁰A₄ ({i + 1}, {j + 1})",
                    rf"\left({{}}^{{0}}A_{{4}}\right)_{{{i + 1}{j + 1}}}",
                    d.A04[i, j],
                    simplest=True,
                )
            )
    for k, axis in enumerate(_AXES):
        out.append(
            Quantity(
                f"omega_4[{k}]",
                "2a",
                f"ω₄/₀ · {axis}₀",
                rf"\vec{{\omega}}_{{4/0}} \cdot \vec{{{axis}}}_{{0}}",
                d.omega_4[k],
                simplest=True,
            )
        )
    for k, axis in enumerate(_AXES):
        out.append(
            Quantity(
                f"v_E[{k}]",
                "2a",
                f"V_E/R₀ · {axis}₀",
                rf"\vec{{V}}_{{E/R_{{0}}}} \cdot \vec{{{axis}}}_{{0}}",
                d.v_E[k],
                simplest=True,
            )
        )
    out.append(Quantity("det_J_R2", "2c", "det ²J", r"\det\left({}^{2}J\right)", d.det_J_R2))
    out.append(Quantity("det_J_R0", "2c", "det ⁰J", r"\det\left({}^{0}J\right)", d.det_J_R0))
    for i in range(4):
        out.append(
            Quantity(f"2T{i + 1}", "3a", f"2T{_sub(i + 1)}", f"2T_{{{i + 1}}}", d.twice_T_bodies[i])
        )
    out.append(Quantity("2T", "3a", "2T", "2T", d.twice_T))
    for i in range(4):
        for j in range(4):
            out.append(
                Quantity(
                    f"H[{i},{j}]",
                    "3a",
                    f"H{_sub(i + 1)}{_sub(j + 1)}",
                    f"H_{{{i + 1}{j + 1}}}",
                    d.H[i, j],
                )
            )
    for i in range(4):
        out.append(Quantity(f"G[{i}]", "3b", f"G{_sub(i + 1)}", f"G_{{{i + 1}}}", d.G[i]))
    out.append(Quantity("V", "3b", "V", "V", d.V, up_to_constant=True))
    for i in range(4):
        for j in range(4):
            out.append(
                Quantity(
                    f"B[{i},{j}]",
                    "3c",
                    f"B{_sub(i + 1)}{_sub(j + 1)}",
                    f"B_{{{i + 1}{j + 1}}}",
                    d.B[i, j],
                    velocity_product=s.qd[j] ** 2,
                )
            )
    for i in range(4):
        for k, (a, b) in enumerate(s.C_PAIRS):
            out.append(
                Quantity(
                    f"C[{i},{k}]",
                    "3c",
                    f"C{_sub(i + 1)},{_sub(a)}{_sub(b)}",
                    f"C_{{{i + 1},{a}{b}}}",
                    d.C[i, k],
                    velocity_product=s.qd[a - 1] * s.qd[b - 1],
                )
            )
    h_names = {f"H{i + 1}{j + 1}": d.H[i, j] for i in range(4) for j in range(4)}
    for i in range(4):
        out.append(
            Quantity(
                f"tau{i + 1}",
                "3c",
                f"τ{_sub(i + 1)}",
                rf"\tau_{{{i + 1}}}",
                d.tau[i],
                h_names=h_names,
            )
        )
    return {q.id: q for q in out}


def quantities_by_question() -> dict[str, list[Quantity]]:
    """The catalogue grouped by question id, in :data:`QUESTIONS` order."""
    grouped: dict[str, list[Quantity]] = {q: [] for q in QUESTIONS}
    for quantity in catalogue().values():
        grouped[quantity.question].append(quantity)
    return grouped


# --------------------------------------------------------------------------------------------
# Reading an answer


def parse_answer(quantity: Quantity, text: str) -> sp.Expr:
    """The student's text as a sympy expression, through the safe :func:`models.notation.parse`.

    On top of the parser's bounds: nested powers whose exponents multiply beyond
    :data:`MAX_TOTAL_EXPONENT` are refused *before* sympy builds them (``((10**10)**10)**10``
    would otherwise be computed), and so are numbers beyond :data:`MAX_NUMBER_BITS` bits.
    Raises :class:`models.notation.NotationError`.
    """
    if not isinstance(text, str):
        raise notation.NotationError("expected text")
    if len(text) > notation.MAX_LENGTH:
        raise notation.NotationError(
            f"too long: {len(text)} characters, at most {notation.MAX_LENGTH}"
        )
    if "#" in text:  # Python would drop the rest of the line as a comment
        raise notation.NotationError("not allowed in a formula: comments (#)")
    _check_nested_powers(text)
    value = notation.parse(text, quantity.h_names)
    if isinstance(value, sp.MatrixBase) or not isinstance(value, sp.Expr):
        raise notation.NotationError("expected a single expression")
    _check_sizes(value)
    return value


def _check_nested_powers(text: str) -> None:
    """Refuse nested powers with a large total exponent (the parser checks them one by one)."""
    try:
        # The parser's own normalisation (unicode, ``^``), so both read the same text.
        tree = ast.parse(notation._normalise(text).strip(), mode="eval")
    except (SyntaxError, ValueError, RecursionError, MemoryError):
        return  # the parser reports it
    stack: list[tuple[ast.AST, Fraction]] = [(tree.body, Fraction(1))]
    while stack:
        node, factor = stack.pop()
        if isinstance(node, ast.BinOp) and isinstance(node.op, ast.Pow):
            exponent = _literal_exponent(node.right)
            factor = factor * (abs(exponent) if exponent is not None else 1)
            if factor > MAX_TOTAL_EXPONENT:
                raise notation.NotationError(
                    f"powers nested too deeply: the exponents multiply to more than "
                    f"{MAX_TOTAL_EXPONENT}"
                )
            stack.append((node.left, factor))
            continue
        if (
            isinstance(node, ast.Call)
            and isinstance(node.func, ast.Name)
            and node.func.id == "sqrt"
        ):
            factor = factor / 2
        for child in ast.iter_child_nodes(node):
            stack.append((child, factor))


def _literal_exponent(node: ast.AST) -> Fraction | None:
    while isinstance(node, ast.UnaryOp) and isinstance(node.op, (ast.USub, ast.UAdd)):
        node = node.operand
    if isinstance(node, ast.Constant) and type(node.value) is int:
        return Fraction(node.value)
    if isinstance(node, ast.BinOp) and isinstance(node.op, ast.Div):
        num, den = node.left, node.right
        if (
            isinstance(num, ast.Constant)
            and type(num.value) is int
            and isinstance(den, ast.Constant)
            and type(den.value) is int
            and den.value != 0
        ):
            return Fraction(num.value, den.value)
    return None


def _check_sizes(expr: sp.Expr) -> None:
    if expr.has(sp.zoo, sp.oo, -sp.oo, sp.nan):
        raise notation.NotationError("division by zero")
    if expr.has(sp.I):
        raise notation.NotationError("not a real number (sqrt of a negative number?)")
    for node in sp.preorder_traversal(expr):
        if isinstance(node, sp.Rational) and (
            abs(int(node.p)).bit_length() > MAX_NUMBER_BITS
            or int(node.q).bit_length() > MAX_NUMBER_BITS
        ):
            raise notation.NotationError("number too large")
        if isinstance(node, sp.Pow) and node.exp.is_Number and abs(node.exp) > MAX_TOTAL_EXPONENT:
            raise notation.NotationError(f"exponent too large: at most {MAX_TOTAL_EXPONENT} in all")


# --------------------------------------------------------------------------------------------
# Results


@dataclass(frozen=True)
class Issue:
    """One thing wrong (or worth saying) about an answer: a code of :data:`HINT_CODES` and data.

    Data values are sympy expressions (``terms``: a list of them; ``used``,
    ``expected``, ``term``: symbols or terms; ``variables``: a list of symbols;
    ``factor``: a Rational; ``configurations``: a list of configurations, each a list
    of (symbol, value) conditions; ``count``: an int).
    """

    code: str
    data: Mapping[str, Any] = field(default_factory=dict)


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


# --------------------------------------------------------------------------------------------
# Exact equality

_ANGLES: tuple[sp.Symbol, ...] = (s.theta1, s.theta2, s.theta4)
_SIN = {a: sp.Dummy(f"s{k}") for a, k in zip(_ANGLES, (1, 2, 4), strict=True)}
_COS = {a: sp.Dummy(f"c{k}") for a, k in zip(_ANGLES, (1, 2, 4), strict=True)}
_TRIG_SUBS: dict[sp.Expr, sp.Expr] = {
    **{sp.sin(a): v for a, v in _SIN.items()},
    **{sp.cos(a): v for a, v in _COS.items()},
}
_PYTHAGORAS = [_SIN[a] ** 2 + _COS[a] ** 2 - 1 for a in _ANGLES]
_TRIG_GENS = [x for a in _ANGLES for x in (_SIN[a], _COS[a])]


def _tan_as_ratio(e: sp.Expr) -> sp.Expr:
    return e.replace(sp.tan, lambda arg: sp.sin(arg) / sp.cos(arg))


def is_identically_zero(e: sp.Expr) -> bool:
    """Whether ``e`` is identically 0, proven exactly (see the module's docstring)."""
    return _exact_zero(e) is True


def _exact_zero(e: sp.Expr, simplify: bool = True) -> bool | None:
    """True: ``e`` is identically 0; False: proven not to be; None: the test cannot tell.

    A trigonometric polynomial (or ratio) in θ1, θ2, θ4 is decided by reduction
    modulo sᵢ² + cᵢ² − 1; anything else by :func:`sympy.simplify` (if ``simplify``),
    which can only prove a zero (else None).
    """
    if not isinstance(e, sp.Basic):
        raise TypeError("expected a sympy expression")
    e = sp.expand_trig(_tan_as_ratio(e))
    if e == 0:
        return True
    poly_form = e.xreplace(_TRIG_SUBS)
    if poly_form.has(sp.Function) or any(
        isinstance(p, sp.Pow) and not p.exp.is_Integer for p in sp.preorder_traversal(poly_form)
    ):
        if not simplify:
            return None
        return True if sp.simplify(e) == 0 else None
    num, _den = sp.fraction(sp.together(poly_form))
    num = sp.expand(num)
    if num == 0:
        return True
    if not any(num.has(x) for x in _TRIG_GENS):
        return False
    # s² + c² − 1 for distinct angles: already a Gröbner basis (lex, s > c), and the
    # ideal it generates is that of the polynomials vanishing on the real torus.
    _, rem = sp.reduced(num, _PYTHAGORAS, *_TRIG_GENS)
    return bool(sp.expand(rem) == 0)


# --------------------------------------------------------------------------------------------
# Numeric probes

_RANGES: dict[sp.Symbol, tuple[float, float]] = {
    s.theta1: (-math.pi, math.pi),
    s.theta2: (-math.pi, math.pi),
    s.theta4: (-math.pi, math.pi),
    s.d3: (-0.6, 0.6),
    s.a1: (0.2, 1.5),
    s.a2: (0.2, 1.5),
    s.d4: (-0.8, 0.8),
    s.m1: (0.5, 3.0),
    s.m2: (0.5, 3.0),
    s.m3: (0.5, 3.0),
    s.lG1: (0.2, 1.5),
    s.lG2: (0.2, 1.5),
    s.I4: (0.1, 2.0),
    s.g: (5.0, 15.0),
}
for _x in s.qd:
    _RANGES[_x] = (-2.0, 2.0)
for _x in s.qdd:
    _RANGES[_x] = (-4.0, 4.0)

#: The symbols an answer may contain (every name of the notation), by kind.
ALL_SYMBOLS: tuple[sp.Symbol, ...] = tuple(_RANGES)
_COUNTERPART = {
    **{q: v for q, v in zip(s.q, s.qd, strict=True)},
    **{v: q for q, v in zip(s.q, s.qd, strict=True)},
    **{v: a for v, a in zip(s.qd, s.qdd, strict=True)},
    **{a: v for v, a in zip(s.qd, s.qdd, strict=True)},
}

_UNARY: dict[type, Callable[[np.ndarray], np.ndarray]] = {
    sp.sin: np.sin,
    sp.cos: np.cos,
    sp.tan: np.tan,
    sp.Abs: np.abs,
    sp.exp: np.exp,
    sp.log: np.log,
}


def _default_env() -> dict[sp.Symbol, np.ndarray]:
    rng = np.random.default_rng(20240517)  # fixed: the same answer always gets the same hints
    return {sym: rng.uniform(lo, hi, PROBES).astype(complex) for sym, (lo, hi) in _RANGES.items()}


class _Probe:
    """Values of expressions at :data:`PROBES` random configurations (complex, vectorised)."""

    def __init__(
        self,
        fixed: Mapping[sp.Symbol, float] | None = None,
        env: Mapping[sp.Symbol, np.ndarray] | None = None,
    ) -> None:
        if env is None:
            env = _default_env()
        self.env: dict[sp.Symbol, np.ndarray] = dict(env)
        for sym, value in (fixed or {}).items():
            self.env[sym] = np.full(PROBES, value, dtype=complex)
        self._cache: dict[sp.Basic, np.ndarray] = {}

    def __call__(self, e: sp.Basic) -> np.ndarray:
        cached = self._cache.get(e)
        if cached is not None:
            return cached
        with np.errstate(all="ignore"):
            value = self._eval(e)
        self._cache[e] = value
        return value

    def _eval(self, e: sp.Basic) -> np.ndarray:
        if isinstance(e, sp.Symbol):
            got = self.env.get(e)
            if got is None:  # a symbol of no kind we know: still a consistent random value
                seed = sum(ord(ch) for ch in e.name)
                got = np.random.default_rng(seed).uniform(0.5, 2, PROBES).astype(complex)
                self.env[e] = got
            return got
        if e.is_number:
            return np.full(PROBES, complex(sp.N(e, 17)), dtype=complex)
        if isinstance(e, sp.Add):
            total = np.zeros(PROBES, dtype=complex)
            for arg in e.args:
                total = total + self(arg)
            return total
        if isinstance(e, sp.Mul):
            prod = np.ones(PROBES, dtype=complex)
            for arg in e.args:
                prod = prod * self(arg)
            return prod
        if isinstance(e, sp.Pow):
            base = self(e.base)
            if e.exp.is_Integer:
                return base ** int(e.exp)
            return base ** self(e.exp)
        fn = _UNARY.get(type(e))
        if fn is not None and len(e.args) == 1:
            return fn(self(e.args[0]))
        # Anything else (rare): sympy's own numeric evaluation, point by point.
        out = []
        for k in range(PROBES):
            point = {x: sp.Float(v[k].real, 17) for x, v in self.env.items() if x in e.free_symbols}
            out.append(complex(sp.N(e.xreplace(point), 17)))
        return np.array(out, dtype=complex)


def _close(x: np.ndarray, y: np.ndarray, rtol: float = 1e-8) -> bool:
    if not (np.all(np.isfinite(x)) and np.all(np.isfinite(y))):
        return False
    scale = 1.0 + np.abs(x) + np.abs(y)
    return bool(np.all(np.abs(x - y) <= rtol * scale))


def _clearly_different(x: np.ndarray, y: np.ndarray) -> bool:
    """Far apart at some probe (1e-6 relative): a witness that two expressions differ."""
    if not (np.all(np.isfinite(x)) and np.all(np.isfinite(y))):
        return False
    return bool(np.any(np.abs(x - y) > 1e-6 * (1.0 + np.abs(x) + np.abs(y))))


def _is_zero_values(x: np.ndarray) -> bool:
    return _close(x, np.zeros_like(x))


def _constant_ratio(x: np.ndarray, y: np.ndarray) -> Fraction | None:
    """``r`` if ``x ≈ r·y`` at every probe for a simple rational r ≠ 0, 1, −1."""
    if _is_zero_values(y) or not np.all(np.isfinite(x)):
        return None
    mask = np.abs(y) > 1e-9
    ratios = x[mask] / y[mask]
    r = complex(ratios[0])
    if abs(r.imag) > 1e-9 or not np.allclose(ratios, r, rtol=1e-8, atol=1e-12):
        return None
    frac = Fraction(r.real).limit_denominator(12)
    if frac in (0, 1, -1) or abs(frac) > 12 or abs(float(frac) - r.real) > 1e-8 * (1 + abs(r)):
        return None
    return frac


def _depends_on(probe: _Probe, e: sp.Expr, x: sp.Symbol) -> bool:
    if x not in e.free_symbols:
        return False
    moved = dict(probe.env)
    moved[x] = np.flip(probe.env[x]) * 0.7 + 0.3
    return not _close(probe(e), _Probe(env=moved)(e))


# --------------------------------------------------------------------------------------------
# Terms


def _expanded_size(e: sp.Basic) -> int:
    """An upper estimate of the number of terms of ``expand(e)``, without expanding."""
    if isinstance(e, sp.Add):
        return sum(_expanded_size(a) for a in e.args)
    if isinstance(e, sp.Mul):
        total = 1
        for a in e.args:
            total *= _expanded_size(a)
            if total > 10**9:
                return total
        return total
    if isinstance(e, sp.Pow) and e.exp.is_Integer and int(e.exp) > 1:
        k, n = _expanded_size(e.base), int(e.exp)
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
        if x in _COUNTERPART:
            candidates.append(_COUNTERPART[x])
        for y in candidates:
            if y != x and (x, y) not in seen:
                seen.add((x, y))
                yield x, y


class _Analysis:
    def __init__(self, probe: _Probe) -> None:
        self.p = probe
        self.missing: list[sp.Expr] = []
        self.extra: list[sp.Expr] = []
        self.sign: list[sp.Expr] = []
        self.wrong: list[sp.Expr] = []
        self.unmatched_expected = 0
        self.answer_terms = 0
        self.wrong_coefficient: list[sp.Expr] = []
        self.factor: list[sp.Expr] = []
        self.variables: list[Issue] = []
        self.sin_cos = False

    def group(self, monomial: sp.Expr, ta: list[sp.Expr], te: list[sp.Expr]) -> None:
        """Compare the coefficients of one velocity product (``ta`` answer, ``te`` expected)."""
        p = self.p
        ca = p(sp.Add(*ta)) if ta else np.zeros(PROBES, dtype=complex)
        ce = p(sp.Add(*te)) if te else np.zeros(PROBES, dtype=complex)
        if _close(ca, ce):
            return
        if not ta or _is_zero_values(ca):
            self.missing.append(_times(sp.Add(*te), monomial))
            return
        if not te or _is_zero_values(ce):
            self.extra.append(_times(sp.Add(*ta), monomial))
            return
        if _close(ca, -ce):
            self.sign.append(_times(sp.Add(*ta), monomial))
            return
        if monomial != 1 and _constant_ratio(ca, ce) is not None:
            self.wrong_coefficient.append(monomial)
            return
        self.terms(monomial, ta, te)

    def terms(self, monomial: sp.Expr, ta: list[sp.Expr], te: list[sp.Expr]) -> None:
        """Match single terms (equal, or opposite), then explain what is left."""
        p = self.p
        self.answer_terms += len(ta)
        ra, re_ = list(ta), list(te)
        for e in list(re_):
            ve = p(e)
            match = next((a for a in ra if _close(p(a), ve)), None)
            if match is not None:
                ra.remove(match)
                re_.remove(e)
        for e in list(re_):
            ve = p(e)
            match = next((a for a in ra if _close(p(a), -ve)), None)
            if match is not None:
                ra.remove(match)
                re_.remove(e)
                self.sign.append(_times(match, monomial))
        for e in list(re_):
            ve = p(e)
            match = next((a for a in ra if _constant_ratio(p(a), ve) is not None), None)
            if match is not None:
                ra.remove(match)
                re_.remove(e)
                self.factor.append(_times(match, monomial))
        sa = p(sp.Add(*ra)) if ra else np.zeros(PROBES, dtype=complex)
        se = p(sp.Add(*re_)) if re_ else np.zeros(PROBES, dtype=complex)
        if _close(sa, se):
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
                if _close(p(_sin_cos_swapped(a)), p(e)):
                    self.sin_cos = True
                    explained.add(ia)
                    break
                hit = next(
                    (
                        (x, y)
                        for x, y in _substitutions(a, e)
                        if _close(p(a.xreplace({x: y})), p(e))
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


def _times(coefficient: sp.Expr, monomial: sp.Expr) -> sp.Expr:
    """A term to show: its coefficient (factored if a sum) times its velocity product."""
    if isinstance(coefficient, sp.Add) and _expanded_size(coefficient) <= 40:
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
            if _close(matrix[list(combo)].sum(axis=0), target):
                return set(combo)
    return None


# --------------------------------------------------------------------------------------------
# Special configurations

_SPECIAL_VALUES: tuple[tuple[sp.Expr, float], ...] = (
    (sp.S.Zero, 0.0),
    (sp.pi / 2, math.pi / 2),
    (sp.pi, math.pi),
    (-sp.pi / 2, -math.pi / 2),
)


def _special_configurations(diff: sp.Expr) -> list[list[tuple[sp.Symbol, sp.Expr]]]:
    """Configurations where ``diff`` vanishes though it is not 0: each a list of conditions.

    Single conditions first (θ2 = 0, θ1 = π/2, d3 = 0…, at most four), else q = 0 as a whole.
    """
    found: list[list[tuple[sp.Symbol, sp.Expr]]] = []
    for x in (*_ANGLES, s.d3):
        if x not in diff.free_symbols:
            continue
        values = _SPECIAL_VALUES if x != s.d3 else _SPECIAL_VALUES[:1]
        for exact, value in values:
            if _is_zero_values(_Probe(fixed={x: value})(diff)):
                found.append([(x, exact)])
    if not found and diff.free_symbols & set(s.q):
        if _is_zero_values(_Probe(fixed={x: 0.0 for x in s.q})(diff)):
            found.append([(x, sp.S.Zero) for x in s.q])
    return found[:4]


# --------------------------------------------------------------------------------------------
# The check


def check(quantity: str | Quantity, expr: sp.Expr) -> CheckResult:
    """Compare a parsed answer with the derived result: a verdict and the hints found.

    ``quantity`` is an id of :func:`catalogue` (or the :class:`Quantity` itself).

    >>> from models.notation import parse
    >>> check("A04[0,3]", parse("a1*c1 + a2*c12")).verdict
    'right'
    >>> r = check("A04[0,3]", parse("a1*c1 - a2*c12"))
    >>> r.verdict, r.hint, r.data["terms"]
    ('wrong', 'sign_terms', [-a_2*cos(theta_1 + theta_2)])
    """
    q = catalogue()[quantity] if isinstance(quantity, str) else quantity
    expected = q.expr
    if not isinstance(expr, sp.Expr):  # never sympify: a string would go through eval
        raise TypeError("expected a sympy expression (parse text with parse_answer)")
    answer = expr
    probe = _Probe()
    va, ve = probe(answer), probe(expected)
    diff = answer - expected
    small = _expanded_size(answer) + _expanded_size(expected) <= MAX_EXPANDED_TERMS
    # Too large to expand: the numeric probes decide alone (and say so). Where only
    # simplify could decide, a clear numeric difference (a witness) spares the effort.
    exact = _exact_zero(diff, simplify=not _clearly_different(va, ve)) if small else None
    if exact:
        issues: list[Issue] = []
        if q.simplest and sp.count_ops(answer) > 1.5 * sp.count_ops(expected) + 2:
            issues.append(Issue("simplify_further", {"simplest": expected}))
        return CheckResult(q.id, "right", tuple(issues))
    if exact is None and _close(va, ve):
        # Equal at every probe, but the exact test did not conclude (Abs, sqrt…).
        return CheckResult(q.id, "right", (Issue("numerically_equal"),), exact=False)
    if q.up_to_constant and not any(_depends_on(probe, diff, x) for x in ALL_SYMBOLS):
        return CheckResult(q.id, "right", (Issue("up_to_constant", {"constant": diff}),))
    issues = _diagnose(q, answer, probe, small)
    return CheckResult(q.id, "wrong", tuple(issues), exact=exact is False)


def _diagnose(q: Quantity, answer: sp.Expr, probe: _Probe, small: bool) -> list[Issue]:
    expected = q.expr
    va, ve = probe(answer), probe(expected)
    if _is_zero_values(ve):
        return [Issue("should_be_zero")]
    if _is_zero_values(va):
        return [Issue("is_not_zero")]
    if _close(va, -ve):
        return [Issue("sign")]
    ratio = _constant_ratio(va, ve)
    if ratio is not None:
        return [Issue("factor", {"factor": sp.Rational(ratio.numerator, ratio.denominator)})]
    if q.velocity_product is not None and _close(va, probe(expected * q.velocity_product)):
        return [Issue("coefficient_only", {"product": q.velocity_product})]
    if _close(probe(_sin_cos_swapped(answer)), ve):
        return [Issue("sin_cos")]
    for x, y in _substitutions(answer, expected):
        if _close(probe(answer.xreplace({x: y})), ve):
            return [Issue("wrong_variable", {"used": x, "expected": y})]

    issues: list[Issue] = []
    missing_vars = [x for x in ALL_SYMBOLS if _depends_on(probe, expected, x)]
    missing_vars = [x for x in missing_vars if not _depends_on(probe, answer, x)]
    extra_vars = [x for x in ALL_SYMBOLS if _depends_on(probe, answer, x)]
    extra_vars = [x for x in extra_vars if not _depends_on(probe, expected, x)]

    analysis = _Analysis(probe)
    if small:
        ga = _by_velocity_product(answer)
        ge = _by_velocity_product(expected)
        if ga is None or ge is None:
            ga = {sp.S.One: list(sp.Add.make_args(sp.expand(answer)))}
            ge = {sp.S.One: list(sp.Add.make_args(sp.expand(expected)))}
        for monomial in [*ge, *(m for m in ga if m not in ge)]:
            analysis.group(monomial, ga.get(monomial, []), ge.get(monomial, []))

    term_level = bool(analysis.missing or analysis.extra or analysis.sign or analysis.factor)
    if term_level:  # the terms say it better
        missing_vars, extra_vars = [], []
    if analysis.sign:
        issues.append(Issue("sign_terms", {"terms": analysis.sign}))
    if analysis.missing:
        issues.append(Issue("missing_terms", {"terms": analysis.missing}))
    if analysis.extra:
        issues.append(Issue("extra_terms", {"terms": analysis.extra}))
    if analysis.factor:
        issues.append(Issue("factor_terms", {"terms": analysis.factor}))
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
    if not term_level and not analysis.variables and not analysis.sin_cos:
        configurations = _special_configurations(answer - expected)
        if configurations:
            issues.append(Issue("equal_at_some_configurations", {"configurations": configurations}))
    if not issues:
        issues.append(Issue("not_simplified_equal"))
    return issues


def check_text(quantity: str | Quantity, text: str) -> tuple[sp.Expr, CheckResult]:
    """Parse ``text`` (safely) and check it: ``(parsed expression, result)``.

    Raises :class:`models.notation.NotationError` for text that is not a formula.
    """
    q = catalogue()[quantity] if isinstance(quantity, str) else quantity
    expr = parse_answer(q, text)
    return expr, check(q, expr)
