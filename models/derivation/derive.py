"""The one derivation every panel, API field and test reads.

:func:`derive` runs questions 1, 2 and 3 in the exercise's order, from the DH
table and the mass model alone, and returns a frozen :class:`Derivation` of
sympy objects. It takes about two seconds, so it is cached per choice of θ3;
the numeric evaluator does not need it at run time (see :mod:`models.numeric.codegen`).
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import lru_cache

import sympy as sp

from models.derivation import q1_geometric_model as q1
from models.derivation import q2_kinematic_model as q2
from models.derivation import q3_dynamic_model as q3
from models.derivation import symbols as s
from models.derivation.robot import DHRow, dh_table


@dataclass(frozen=True)
class Derivation:
    """Every symbolic result of the exercise, in its notation (SI symbols).

    Attributes
    ----------
    theta3 : the constant DH angle θ3 chosen (0 or π/2).
    dh : the DH table, 4 rows.
    A : the elementary transforms ``⁰A₁, ¹A₂, ²A₃, ³A₄``, each Matrix shape(4, 4).
    A0 : the products ``⁰A₁, ⁰A₂, ⁰A₃, ⁰A₄``, each Matrix shape(4, 4).
    omega_4 : ω₄/₀ in R0, Matrix shape(3, 1).
    v_E : V_{E/R0} in R0, Matrix shape(3, 1).
    J_R0, J_R2 : the Jacobian at E in R0 and in R2, Matrix shape(6, 4).
    det_J_R0, det_J_R2 : determinants of the reduced 4×4 (rows vx, vy, vz, ωz).
    singular_theta2 : the θ2 in [-π, π] where the determinant vanishes.
    twice_T_bodies : ``2T_1 … 2T_4``; twice_T : ``2T``.
    H : Matrix shape(4, 4); V : potential; G : Matrix shape(4, 1).
    tau : Lagrange's τ, Matrix shape(4, 1).
    B : Matrix shape(4, 4), centrifugal; C : Matrix shape(4, 6), Coriolis.
    """

    theta3: sp.Expr
    dh: tuple[DHRow, ...]
    A: tuple[sp.Matrix, ...]
    A0: tuple[sp.Matrix, ...]
    omega_4: sp.Matrix
    v_E: sp.Matrix
    J_R0: sp.Matrix
    J_R2: sp.Matrix
    det_J_R0: sp.Expr
    det_J_R2: sp.Expr
    singular_theta2: sp.Set
    twice_T_bodies: tuple[sp.Expr, ...]
    twice_T: sp.Expr
    H: sp.Matrix
    V: sp.Expr
    G: sp.Matrix
    tau: sp.Matrix
    B: sp.Matrix
    C: sp.Matrix

    @property
    def A04(self) -> sp.Matrix:
        """``⁰A₄``, Matrix shape(4, 4)."""
        return self.A0[3]

    @property
    def qd_squared(self) -> sp.Matrix:
        """``[q̇_j²]``, Matrix shape(4, 1), the vector B multiplies."""
        return s.qd.applyfunc(lambda x: x**2)

    @property
    def qd_products(self) -> sp.Matrix:
        """``[q̇_i q̇_j]`` for i < j in the order of C's columns, Matrix shape(6, 1)."""
        return sp.Matrix([s.qd[i - 1] * s.qd[j - 1] for i, j in s.C_PAIRS])


@lru_cache(maxsize=2)
def derive(theta3: sp.Expr = sp.S.Zero) -> Derivation:
    """Derive the whole exercise for the constant angle ``theta3``.

    Parameters
    ----------
    theta3 : sympy.Expr
        The constant angle of the prismatic joint: 0 as printed, or π/2 as the NB allows.

    Returns
    -------
    Derivation
        Every result of questions 1 to 3, frozen.

    Examples
    --------
    >>> d = derive()
    >>> d.det_J_R2
    a_1*a_2*sin(theta_2)
    >>> d.G.T
    Matrix([[0, 0, -g*m_3, 0]])
    """
    theta3 = sp.sympify(theta3, strict=True)  # a number or an expression, never text
    elementary = q1.elementary_transforms(theta3)
    frames = q1.cumulative_transforms(elementary)
    a04 = frames[3]
    omega = q2.angular_velocity(a04[:3, :3])
    v_e = q2.velocity(a04[:3, 3])
    j0 = q2.jacobian_in_r0(v_e, omega)
    j2 = q2.project(j0, frames[1][:3, :3])
    det0 = q2.reduced_determinant(j0)
    det2 = q2.reduced_determinant(j2)
    t_bodies = q3.twice_kinetic_energies(frames, omega)
    twice_t = q3.collect_quadratic(sum(t_bodies, sp.S.Zero))
    h = q3.kinetic_energy_matrix(twice_t)
    v = q3.potential(frames)
    g_terms = q3.gravity_terms(v)
    tau = q3.lagrange_torques(twice_t, v)
    b, c = q3.velocity_coefficients(tau, h, g_terms)
    return Derivation(
        theta3=theta3,
        dh=dh_table(theta3),
        A=elementary,
        A0=frames,
        omega_4=omega,
        v_E=v_e,
        J_R0=j0,
        J_R2=j2,
        det_J_R0=det0,
        det_J_R2=det2,
        singular_theta2=q2.singular_set(det2),
        twice_T_bodies=t_bodies,
        twice_T=twice_t,
        H=h,
        V=v,
        G=g_terms,
        tau=tau,
        B=b,
        C=c,
    )
