"""The symbols of the exercise, named as the course writes them.

Joint coordinates ``q = [θ1, θ2, d3, θ4]`` (rad, rad, m, rad), their first and
second time derivatives, and the robot's parameters (lengths in m, masses in kg,
inertia in kg·m², g in m/s²). Everything symbolic in :mod:`models` is built
from these objects, so a formula printed by sympy uses the course's letters.
"""

from __future__ import annotations

import sympy as sp

# Joint coordinates, in the exercise's order.
theta1, theta2, d3, theta4 = sp.symbols("theta_1 theta_2 d_3 theta_4", real=True)
q = sp.Matrix([theta1, theta2, d3, theta4])

# Joint velocities and accelerations (sympy prints "thetadot_1" as \dot{\theta}_1).
theta1_d, theta2_d, d3_d, theta4_d = sp.symbols(
    "thetadot_1 thetadot_2 ddot_3 thetadot_4", real=True
)
qd = sp.Matrix([theta1_d, theta2_d, d3_d, theta4_d])
theta1_dd, theta2_dd, d3_dd, theta4_dd = sp.symbols(
    "thetaddot_1 thetaddot_2 dddot_3 thetaddot_4", real=True
)
qdd = sp.Matrix([theta1_dd, theta2_dd, d3_dd, theta4_dd])

# Geometry (m).
a1, a2, d4 = sp.symbols("a_1 a_2 d_4", real=True)
# Mass model: masses (kg), centre-of-gravity distances (m), I4 (kg·m²), g (m/s²).
m1, m2, m3 = sp.symbols("m_1 m_2 m_3", positive=True)
lG1, lG2 = sp.symbols("l_{G_1} l_{G_2}", positive=True)
I4 = sp.symbols("I_4", positive=True)
g = sp.symbols("g", positive=True)

#: Parameter symbols by the names used in ``params`` mappings and the JSON API.
PARAMETERS: dict[str, sp.Symbol] = {
    "a1": a1,
    "a2": a2,
    "d4": d4,
    "m1": m1,
    "m2": m2,
    "m3": m3,
    "lG1": lG1,
    "lG2": lG2,
    "I4": I4,
    "g": g,
}

#: Joint names, in the order of ``q``.
JOINT_NAMES: tuple[str, ...] = ("theta1", "theta2", "d3", "theta4")

#: The index pairs (i, j), i < j, of the Coriolis products q̇_i q̇_j, 1-based,
#: in the course's column order of C.
C_PAIRS: tuple[tuple[int, int], ...] = ((1, 2), (1, 3), (1, 4), (2, 3), (2, 4), (3, 4))


def time_derivative(expr: sp.Expr | sp.Matrix) -> sp.Expr | sp.Matrix:
    """d/dt of an expression of ``q`` and ``qd`` (chain rule, no ``Function`` objects).

    >>> time_derivative(sp.cos(theta2)) == -sp.sin(theta2) * theta2_d
    True
    """
    terms = [sp.diff(expr, x) * xd for x, xd in zip(q, qd, strict=True)]
    terms += [sp.diff(expr, xd) * xdd for xd, xdd in zip(qd, qdd, strict=True)]
    total = terms[0]
    for term in terms[1:]:
        total = total + term
    return total
