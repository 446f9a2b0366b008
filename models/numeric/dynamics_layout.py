"""The forward-dynamics expressions the numeric simulation runs, read off the derivation.

Question 3 ends with ``τ = H q̈ + B [q̇²] + C [q̇ᵢq̇ⱼ] + G``. Running the model needs it the
other way round: ``q̈ = H⁻¹ (τ − b)`` with the bias ``b = B [q̇²] + C [q̇ᵢq̇ⱼ] + G``. Both
are built here from the one :class:`models.derivation.derive.Derivation` (nothing is retyped)
and printed by :mod:`models.numeric.codegen` into ``models/numeric/_generated_dynamics.py``.

H is symmetric positive definite, so it is solved by sympy's LDLᵀ without pivoting:
each pivot is a Schur complement of H, positive for every configuration, so the
generated code never divides by something that can vanish (an LU solve of the same
matrix divides by ``a1 cos θ2 (…)``, zero at θ2 = ±90°).
"""

from __future__ import annotations

import sympy as sp

from models.derivation import symbols as s
from models.derivation.derive import Derivation
from models.derivation.robot import REDUCED_ROWS

#: The joint efforts τ1…τ4 (N·m, N·m, N, N·m), arguments of the forward dynamics.
TAU = sp.Matrix(sp.symbols("tau_1:5", real=True))


def bias(d: Derivation) -> sp.Matrix:
    """``b = B [q̇²] + C [q̇ᵢq̇ⱼ] + G``: τ at q̈ = 0, shape (4, 1)."""
    return d.B * d.qd_squared + d.C * d.qd_products + d.G


def joint_accelerations(d: Derivation) -> sp.Matrix:
    """``q̈ = H⁻¹ (τ − b)`` by an LDLᵀ solve (positive pivots), shape (4, 1)."""
    return d.H.LDLsolve(TAU - bias(d))


#: A velocity command of E in R0: vx, vy, vz (m/s), ωz (rad/s), the rows the reduced J keeps.
V_COMMAND = sp.Matrix(sp.symbols("v_x v_y v_z omega_z", real=True))
#: The rows of ⁰J (vx, vy, vz, ωx, ωy, ωz) that the reduced Jacobian keeps.


def joint_rates(d: Derivation) -> sp.Matrix:
    """``q̇ = J⁻¹ V = adj(J) V / det J`` for the reduced ⁰J (4×4), shape (4, 1).

    The only division is by ``det J = −a1 a2 sin θ2`` (:attr:`Derivation.det_J_R0`):
    the generated code divides by zero exactly at the singularity, nowhere else."""
    reduced = d.J_R0.extract(list(REDUCED_ROWS), list(range(4)))
    adjugate = reduced.adjugate().applyfunc(lambda e: sp.factor(sp.trigsimp(e)))
    return (adjugate * V_COMMAND) / d.det_J_R0


def reduced_jacobian(d: Derivation) -> list[sp.Expr]:
    """The reduced ⁰J (rows vx, vy, vz, ωz; columns θ1, θ2, d3, θ4), row by row (16)."""
    return list(d.J_R0.extract(list(REDUCED_ROWS), list(range(4))))


#: Arguments of the generated ``reduced_jacobian``: q, then the parameters.
REDUCED_JACOBIAN_ARGUMENTS: tuple[tuple[str, sp.Symbol], ...] = (
    *((f"q{i}", x) for i, x in enumerate(s.q)),
    *((name, sym) for name, sym in s.PARAMETERS.items()),
)

#: Arguments of the generated ``mass_and_bias``: q, q̇, then the parameters.
MASS_AND_BIAS_ARGUMENTS: tuple[tuple[str, sp.Symbol], ...] = (
    *((f"q{i}", x) for i, x in enumerate(s.q)),
    *((f"qd{i}", x) for i, x in enumerate(s.qd)),
    *((name, sym) for name, sym in s.PARAMETERS.items()),
)

#: Arguments of the generated ``joint_rates``: q, V, then the parameters.
JOINT_RATES_ARGUMENTS: tuple[tuple[str, sp.Symbol], ...] = (
    *((f"q{i}", x) for i, x in enumerate(s.q)),
    *((f"v{i}", x) for i, x in enumerate(V_COMMAND)),
    *((name, sym) for name, sym in s.PARAMETERS.items()),
)

#: Arguments of the generated ``forward``: q, q̇, τ, then the parameters.
FORWARD_ARGUMENTS: tuple[tuple[str, sp.Symbol], ...] = (
    *((f"q{i}", x) for i, x in enumerate(s.q)),
    *((f"qd{i}", x) for i, x in enumerate(s.qd)),
    *((f"tau{i}", x) for i, x in enumerate(TAU)),
    *((name, sym) for name, sym in s.PARAMETERS.items()),
)
