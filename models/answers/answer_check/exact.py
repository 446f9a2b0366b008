"""Exact equality: is the difference of two expressions identically zero?

The difference, with tan written as sin/cos and :func:`sympy.expand_trig` applied, is
written as a polynomial in sᵢ = sin θᵢ, cᵢ = cos θᵢ and reduced modulo sᵢ² + cᵢ² − 1
(zero iff the difference is identically zero); anything that is not a trigonometric
polynomial goes to :func:`sympy.simplify`, which can only prove a zero.
"""

from __future__ import annotations

import sympy as sp

from models.derivation import symbols as s

#: The revolute joints' angles (θ3 is the constant 0).
ANGLES: tuple[sp.Symbol, ...] = (s.theta1, s.theta2, s.theta4)
_SIN = {a: sp.Dummy(f"s{k}") for a, k in zip(ANGLES, (1, 2, 4), strict=True)}
_COS = {a: sp.Dummy(f"c{k}") for a, k in zip(ANGLES, (1, 2, 4), strict=True)}
_TRIG_SUBS: dict[sp.Expr, sp.Expr] = {
    **{sp.sin(a): v for a, v in _SIN.items()},
    **{sp.cos(a): v for a, v in _COS.items()},
}
_PYTHAGORAS = [_SIN[a] ** 2 + _COS[a] ** 2 - 1 for a in ANGLES]
_TRIG_GENS = [x for a in ANGLES for x in (_SIN[a], _COS[a])]


def _tan_as_ratio(e: sp.Expr) -> sp.Expr:
    return e.replace(sp.tan, lambda arg: sp.sin(arg) / sp.cos(arg))


def is_identically_zero(e: sp.Expr) -> bool:
    """Whether ``e`` is identically 0, proven exactly (see the module's docstring).

    >>> is_identically_zero(sp.sin(2 * s.theta2) - 2 * sp.sin(s.theta2) * sp.cos(s.theta2))
    True
    """
    return exact_zero(e) is True


def exact_zero(e: sp.Expr, simplify: bool = True) -> bool | None:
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
