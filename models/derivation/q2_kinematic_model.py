"""Question 2: the direct kinematic model.

2(a) the angular velocity ω₄/₀ and the velocity of E, both expressed in R0;
2(b) the Jacobian ``X = J q̇`` (rows vx, vy, vz, ωx, ωy, ωz; columns θ1, θ2, d3, θ4);
2(c) the Jacobian projected in R0 and in R2, the determinant of the reduced
4×4 (rows vx, vy, vz, ωz) in each frame, and the singular set.
"""

from __future__ import annotations

import sympy as sp

from models.derivation import symbols as s
from models.derivation.robot import REDUCED_ROWS


def angular_velocity(rotation: sp.Matrix) -> sp.Matrix:
    """Return the angular velocity of a rotation of ``q``.

    Parameters
    ----------
    rotation : sympy.Matrix, shape (3, 3)
        ⁰R of a body.

    Returns
    -------
    sympy.Matrix, shape (3, 1)
        ω such that ``Ṙ Rᵀ = [ω]×``, expressed in R0.
    """
    w = sp.simplify(s.time_derivative(rotation) * rotation.T)
    return sp.Matrix([w[2, 1], w[0, 2], w[1, 0]])


def velocity(position: sp.Matrix) -> sp.Matrix:
    """Return the time derivative of a ``position`` of ``q``, Matrix shape (3, 1)."""
    return sp.simplify(s.time_derivative(position))


def jacobian_in_r0(v_e: sp.Matrix, omega: sp.Matrix) -> sp.Matrix:
    """Return the Jacobian at E in R0.

    Parameters
    ----------
    v_e : sympy.Matrix, shape (3, 1)
        The velocity of E in R0.
    omega : sympy.Matrix, shape (3, 1)
        The angular velocity of body 4 in R0.

    Returns
    -------
    sympy.Matrix, shape (6, 4)
        J such that ``[V_E; ω] = J q̇``.
    """
    return sp.Matrix.vstack(v_e.jacobian(s.qd), omega.jacobian(s.qd))


def project(jacobian: sp.Matrix, rotation: sp.Matrix) -> sp.Matrix:
    """Express a Jacobian given in R0 in the frame of rotation ``⁰R_k``.

    Parameters
    ----------
    jacobian : sympy.Matrix, shape (6, n)
        Its rows: V and ω in R0.
    rotation : sympy.Matrix, shape (3, 3)
        ``⁰R_k``.

    Returns
    -------
    sympy.Matrix, shape (6, n)
        ``diag(⁰R_kᵀ, ⁰R_kᵀ) J``, simplified.
    """
    rt = rotation.T
    return sp.simplify(sp.Matrix.vstack(rt * jacobian[:3, :], rt * jacobian[3:, :]))


def reduced(jacobian: sp.Matrix) -> sp.Matrix:
    """Return the square Jacobian of the rows vx, vy, vz, ωz, Matrix shape (4, 4)."""
    return jacobian.extract(list(REDUCED_ROWS), list(range(4)))


def reduced_determinant(jacobian: sp.Matrix) -> sp.Expr:
    """The determinant of :func:`reduced` ``(jacobian)``, simplified and factored.

    Parameters
    ----------
    jacobian : Matrix shape(6, 4)
        The Jacobian at E, in any frame.

    Returns
    -------
    Expr
        ``det`` of its rows vx, vy, vz, ωz (zero where the arm is singular).
    """
    return sp.factor(sp.simplify(reduced(jacobian).det()))


def singular_set(determinant: sp.Expr) -> sp.Set:
    """Return the values of θ2 in [-π, π] where ``determinant`` vanishes (a sympy Set)."""
    return sp.solveset(determinant, s.theta2, sp.Interval(-sp.pi, sp.pi))
