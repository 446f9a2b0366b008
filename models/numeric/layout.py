"""The numeric quantities of one configuration: their names, shapes and sympy expressions.

This is the contract between the derivation and the numeric evaluator: every
name here is a key of :func:`models.evaluate`'s result, in SI units.
"""

from __future__ import annotations

from dataclasses import dataclass
from math import prod

import sympy as sp

from models.derivation import symbols as s
from models.derivation.derive import Derivation, derive


@dataclass(frozen=True)
class Field:
    """A numeric output: its name, shape, unit and its entries as sympy expressions."""

    name: str
    shape: tuple[int, ...]
    unit: str
    exprs: tuple[sp.Expr, ...]

    @property
    def size(self) -> int:
        return prod(self.shape)


def _flat(m: sp.Matrix | list[sp.Matrix]) -> tuple[sp.Expr, ...]:
    if isinstance(m, list):
        return tuple(e for mm in m for e in mm)
    return tuple(m)


def fields(d: Derivation, d_half_pi: Derivation | None = None) -> tuple[Field, ...]:
    """All numeric outputs of the evaluator, in the order they are laid out.

    ``d`` is the derivation with θ3 = 0 (as printed); ``d_half_pi`` the one with
    θ3 = π/2, whose elementary transforms are the field ``A_theta3_half_pi``
    (⁰A₄ and everything else are the same, as the exercise's NB says).
    """
    alternative = d_half_pi if d_half_pi is not None else derive(sp.pi / 2)
    inertial = d.H * s.qdd
    centrifugal = d.B * d.qd_squared
    coriolis = d.C * d.qd_products
    t_bodies = [e / 2 for e in d.twice_T_bodies]
    return (
        Field("A04", (4, 4), "m (last column), 1", _flat(d.A04)),
        Field("A", (4, 4, 4), "m (last column), 1", _flat(list(d.A))),
        Field("A_theta3_half_pi", (4, 4, 4), "m (last column), 1", _flat(list(alternative.A))),
        Field("J_R0", (6, 4), "m (rows v), 1 (rows ω)", _flat(d.J_R0)),
        Field("J_R2", (6, 4), "m (rows v), 1 (rows ω)", _flat(d.J_R2)),
        Field("det_J_R0", (), "m²", (d.det_J_R0,)),
        Field("det_J_R2", (), "m²", (d.det_J_R2,)),
        Field("singularity_index", (), "1", (sp.Abs(d.det_J_R2) / sp.Abs(s.a1 * s.a2),)),
        Field("v_E", (3,), "m/s", _flat(d.v_E)),
        Field("omega_4", (3,), "rad/s", _flat(d.omega_4)),
        Field("T", (), "J", (d.twice_T / 2,)),
        Field("T_bodies", (4,), "J", tuple(t_bodies)),
        Field("V", (), "J", (d.V,)),
        Field("H", (4, 4), "kg·m², kg (H33), kg·m (none here)", _flat(d.H)),
        Field("B", (4, 4), "kg·m², kg·m", _flat(d.B)),
        Field("C", (4, 6), "kg·m², kg·m", _flat(d.C)),
        Field("G", (4,), "N·m (revolute), N (d3)", _flat(d.G)),
        Field("tau", (4,), "N·m (revolute), N (d3)", _flat(d.tau)),
        Field("tau_inertial", (4,), "N·m, N", _flat(inertial)),
        Field("tau_centrifugal", (4,), "N·m, N", _flat(centrifugal)),
        Field("tau_coriolis", (4,), "N·m, N", _flat(coriolis)),
        Field("power", (4,), "W", tuple(t * v for t, v in zip(d.tau, s.qd, strict=True))),
    )


#: Names of the arguments of the generated functions, in order: q, qd, qdd, params.
ARGUMENTS: tuple[tuple[str, sp.Symbol], ...] = (
    *((f"q{i}", x) for i, x in enumerate(s.q)),
    *((f"qd{i}", x) for i, x in enumerate(s.qd)),
    *((f"qdd{i}", x) for i, x in enumerate(s.qdd)),
    *((name, sym) for name, sym in s.PARAMETERS.items()),
)
