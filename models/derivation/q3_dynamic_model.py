"""Question 3: the dynamic model by Lagrange's equations.

Mass model of the exercise: C1, C2 and C3 are point masses at G1, G2 and G3
(G1 at l_{G1} from the axis (O0, z0) along x1, G2 at l_{G2} from (O1, z1) along
x2, G3 = O3); C4 has no mass and a moment of inertia I4 about (O4, z4).

3(a) ``2T_i`` of each body, ``2T`` and the kinetic-energy matrix H
(``2T = q̇ᵀ H q̇``); 3(b) the potential V of gravity ``g⃗ = -g z⃗0`` and the
generalised forces ``G_i = ∂V/∂q_i``; 3(c) ``τ = d/dt ∂T/∂q̇ - ∂T/∂q + G``,
written in the course's form

    τ = H q̈ + B [q̇_j²] + C [q̇_i q̇_j] + G

with **B** (4×4) the coefficients of the squared velocities (centrifugal) and
**C** (4×6) those of the products q̇_i q̇_j, i < j, columns in the order
:data:`models.derivation.symbols.C_PAIRS` (Coriolis). Craig's textbook uses the same
shape with the two letters swapped (its B is Coriolis, its C centrifugal).
"""

from __future__ import annotations

import sympy as sp

from models.derivation import symbols as s
from models.derivation.q1_geometric_model import Frames


def _simplify(e: sp.Expr) -> sp.Expr:
    return sp.factor_terms(sp.trigsimp(sp.expand(e)))


def collect_quadratic(expr: sp.Expr) -> sp.Expr:
    """Collect a quadratic form in q̇ term by term, each coefficient simplified."""
    terms = quadratic_terms(expr)
    return sp.Add(*(coeff * monomial for monomial, coeff in terms))


def quadratic_terms(expr: sp.Expr) -> list[tuple[sp.Expr, sp.Expr]]:
    """Return the terms of a quadratic form in q̇, ordered as the exercise orders them.

    Parameters
    ----------
    expr : sympy.Expr
        A quadratic form in q̇.

    Returns
    -------
    list of (sympy.Expr, sympy.Expr)
        ``[(monomial, coefficient), …]``: first the squares q̇_1² … q̇_4², then the
        products q̇_i q̇_j (i < j) in the order of :data:`models.derivation.symbols.C_PAIRS`;
        terms with a zero coefficient are left out.
    """
    poly = sp.Poly(sp.expand(expr), *s.qd)
    monomials = [s.qd[i] ** 2 for i in range(4)]
    monomials += [s.qd[i - 1] * s.qd[j - 1] for i, j in s.C_PAIRS]
    out = []
    for monomial in monomials:
        coeff = sp.factor(_simplify(poly.coeff_monomial(monomial)))
        if coeff != 0:
            out.append((monomial, coeff))
    return out


def centres_of_gravity(frames: Frames) -> tuple[sp.Matrix, sp.Matrix, sp.Matrix]:
    """Return the positions of G1, G2, G3 in R0.

    Parameters
    ----------
    frames : Frames

    Returns
    -------
    tuple of 3 sympy.Matrix, shape (3, 1)
        ``O0G1, O0G2, O0G3``.
    """
    x1 = frames[0][:3, 0]
    x2 = frames[1][:3, 0]
    o1 = frames[0][:3, 3]
    o3 = frames[2][:3, 3]
    return s.lG1 * x1, o1 + s.lG2 * x2, o3


def twice_kinetic_energies(
    frames: Frames, omega_4: sp.Matrix
) -> tuple[sp.Expr, sp.Expr, sp.Expr, sp.Expr]:
    """Return twice the kinetic energy of each body.

    Parameters
    ----------
    frames : Frames
    omega_4 : sympy.Matrix, shape (3, 1)
        The angular velocity of body 4 in R0.

    Returns
    -------
    tuple of 4 sympy.Expr
        ``2T_1 … 2T_4`` in R0, each a quadratic form in q̇ collected term by term.
    """
    masses = (s.m1, s.m2, s.m3)
    out = []
    for m, position in zip(masses, centres_of_gravity(frames), strict=True):
        v = s.time_derivative(position)
        out.append(collect_quadratic(m * (v.T * v)[0, 0]))
    z4 = frames[3][:3, 2]
    out.append(collect_quadratic(s.I4 * ((omega_4.T * z4)[0, 0]) ** 2))
    return tuple(out)  # type: ignore[return-value]


def kinetic_energy_matrix(twice_t: sp.Expr) -> sp.Matrix:
    """Return H such that ``2T = q̇ᵀ H q̇`` (``twice_t`` is 2T), Matrix shape (4, 4), symmetric."""
    return sp.hessian(twice_t, s.qd).applyfunc(lambda e: sp.factor_terms(_simplify(e / 2)))


def potential(frames: Frames) -> sp.Expr:
    """Return the potential of gravity, ``V = -Σ m_i g⃗·O0G_i`` with ``g⃗ = -g z⃗0`` (J).

    Parameters
    ----------
    frames : Frames

    Returns
    -------
    sympy.Expr
        V, a function of q.
    """
    masses = (s.m1, s.m2, s.m3)
    return sp.simplify(
        sum(
            (m * s.g * p[2] for m, p in zip(masses, centres_of_gravity(frames), strict=True)),
            sp.S.Zero,
        )
    )


def gravity_terms(v: sp.Expr) -> sp.Matrix:
    """Return ``G_i = ∂V/∂q_i`` of the potential ``v``, Matrix shape (4, 1)."""
    return sp.Matrix([sp.diff(v, qi) for qi in s.q])


def lagrange_torques(twice_t: sp.Expr, v: sp.Expr) -> sp.Matrix:
    """Return τ from Lagrange's equations with ``L = T - V``.

    Parameters
    ----------
    twice_t : sympy.Expr
        2T, a quadratic form in q̇.
    v : sympy.Expr
        V, a function of q.

    Returns
    -------
    sympy.Matrix, shape (4, 1)
        ``τ_i = d/dt ∂L/∂q̇_i − ∂L/∂q_i``.
    """
    t = twice_t / 2
    tau = []
    for qi, qdi in zip(s.q, s.qd, strict=True):
        p = sp.diff(t, qdi)
        tau.append(sp.expand(s.time_derivative(p) - sp.diff(t, qi) + sp.diff(v, qi)))
    return sp.Matrix(tau)


def velocity_coefficients(
    tau: sp.Matrix, h: sp.Matrix, g_terms: sp.Matrix
) -> tuple[sp.Matrix, sp.Matrix]:
    """Read the course's B and C off τ.

    Parameters
    ----------
    tau : sympy.Matrix, shape (4, 1)
        Lagrange's τ.
    h : sympy.Matrix, shape (4, 4)
        The kinetic energy matrix.
    g_terms : sympy.Matrix, shape (4, 1)
        G.

    Returns
    -------
    tuple of (sympy.Matrix, shape (4, 4), sympy.Matrix, shape (4, 6))
        B (centrifugal): ``B[i, j]`` multiplies q̇_j² in τ_i; C (Coriolis): ``C[i, k]``
        multiplies q̇_a q̇_b with ``(a, b) = C_PAIRS[k]``.
    """
    rest = (tau - h * s.qdd - g_terms).applyfunc(sp.expand)
    b = sp.zeros(4, 4)
    c = sp.zeros(4, len(s.C_PAIRS))
    for i in range(4):
        poly = sp.Poly(rest[i], *s.qd)
        for j in range(4):
            b[i, j] = sp.factor(_simplify(poly.coeff_monomial(s.qd[j] ** 2)))
        for k, (a, bb) in enumerate(s.C_PAIRS):
            c[i, k] = sp.factor(_simplify(poly.coeff_monomial(s.qd[a - 1] * s.qd[bb - 1])))
    return b, c


def h_symbols() -> sp.Matrix:
    """The entries of H as the symbols ``H_{ij}`` the course writes in τ, shape (4, 4)."""
    return sp.Matrix(4, 4, lambda i, j: sp.Symbol(f"H_{{{i + 1}{j + 1}}}", real=True))


def course_form(h: sp.Matrix, b: sp.Matrix, c: sp.Matrix, g_terms: sp.Matrix) -> sp.Matrix:
    """Write τ as the course writes it: ``Σ_j H_ij q̈_j + B [q̇_j²] + C [q̇_i q̇_j] + G``.

    Parameters
    ----------
    h : sympy.Matrix, shape (4, 4)
        H; its non-zero entries are kept as the symbols ``H_ij`` (:func:`h_symbols`).
    b, c : sympy.Matrix, shape (4, 4) and (4, 6)
        B and C (:func:`velocity_coefficients`).
    g_terms : sympy.Matrix, shape (4, 1)
        G.

    Returns
    -------
    sympy.Matrix, shape (4, 1)
        τ; substituting :func:`h_symbols` by H gives back Lagrange's τ.
    """
    names = h_symbols()
    squares = s.qd.applyfunc(lambda x: x**2)
    products = sp.Matrix([s.qd[i - 1] * s.qd[j - 1] for i, j in s.C_PAIRS])
    out = []
    for i in range(4):
        inertial = sum((names[i, j] * s.qdd[j] for j in range(4) if h[i, j] != 0), sp.S.Zero)
        out.append(inertial + (b[i, :] * squares)[0, 0] + (c[i, :] * products)[0, 0] + g_terms[i])
    return sp.Matrix(out)
