"""The Adept (Omron) Cobra i600 as the exercise models it: DH table, limits, mass model.

Sources are in ``shared/notes/cobra_i600.md`` of the project: a1, a2 and d4 come
from the exercise; joint ranges and speed limits from the Cobra lab sheet and
public URDFs of the s600/i600. No public source gives verified link masses, so
the masses and inertia keep their symbols in every derivation and the numeric
defaults below are **illustrative**: the app labels them so.

All values are SI: m, rad, kg, kg·m², m/s², rad/s, m/s.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import TYPE_CHECKING

if TYPE_CHECKING:  # sympy is imported only by the symbolic parts (dh_table, .symbol)
    import sympy as sp


@dataclass(frozen=True)
class DHRow:
    """One row of the standard (distal) Denavit-Hartenberg table.

    ``A_i = Rot_z(theta) · Trans_z(d) · Trans_x(a) · Rot_x(alpha)``.
    """

    alpha: sp.Expr
    a: sp.Expr
    theta: sp.Expr
    d: sp.Expr


@dataclass(frozen=True)
class Joint:
    """A joint of the i600: its variable, kind, range and top speed (SI)."""

    name: str
    kind: str  # "revolute" or "prismatic"
    lower: float
    upper: float
    max_speed: float
    unit: str  # unit of the joint variable: "rad" or "m"

    @property
    def symbol(self) -> sp.Symbol:
        """The joint's sympy symbol (θ1, θ2, d3 or θ4)."""
        from models import symbols

        return symbols.q[[j.name for j in JOINTS].index(self.name)]


def dh_table(theta3: sp.Expr | int = 0) -> tuple[DHRow, ...]:
    """The exercise's DH table (question 1(a)).

    ``theta3`` is the constant angle of the prismatic joint: 0 as printed, or
    π/2 as the exercise's NB allows. With π/2 the variable θ4 is measured from
    the new x3, so the table's θ4 entry becomes θ4 + π/2 (the change of variable
    the NB alludes to) and ⁰A₄ is unchanged.

    Examples
    --------
    >>> [row.alpha for row in dh_table()]
    [0, pi, pi, pi]
    """
    import sympy as sp

    from models import symbols as s

    theta3 = sp.sympify(theta3)
    return (
        DHRow(alpha=sp.S.Zero, a=s.a1, theta=s.theta1, d=sp.S.Zero),
        DHRow(alpha=sp.pi, a=s.a2, theta=s.theta2, d=sp.S.Zero),
        DHRow(alpha=sp.pi, a=sp.S.Zero, theta=theta3, d=s.d3),
        DHRow(alpha=sp.pi, a=sp.S.Zero, theta=s.theta4 + theta3, d=s.d4),
    )


#: The joints of the real robot, in the order of q.
JOINTS: tuple[Joint, ...] = (
    Joint(
        "theta1",
        "revolute",
        math.radians(-105),
        math.radians(105),
        math.radians(386),
        "rad",
    ),
    Joint(
        "theta2",
        "revolute",
        math.radians(-150),
        math.radians(150),
        math.radians(720),
        "rad",
    ),
    Joint("d3", "prismatic", 0.0, 0.210, 1.100, "m"),
    Joint(
        "theta4",
        "revolute",
        math.radians(-360),
        math.radians(360),
        math.radians(1200),
        "rad",
    ),
)


@dataclass(frozen=True)
class Parameter:
    """A parameter of the model, its default value (SI) and whether it is illustrative."""

    name: str
    default: float
    unit: str
    illustrative: bool
    description: str
    must_be_positive: bool

    @property
    def symbol(self) -> sp.Symbol:
        """The parameter's sympy symbol."""
        from models import symbols

        return symbols.PARAMETERS[self.name]


#: Every parameter, by name. Masses and inertia are the app's illustrative choice.
PARAMETERS: dict[str, Parameter] = {
    p.name: p
    for p in (
        Parameter("a1", 0.325, "m", False, "length of link 1 (O0 to O1)", True),
        Parameter("a2", 0.275, "m", False, "length of link 2 (O1 to O2)", True),
        Parameter("d4", -0.020, "m", False, "gripper offset along z3 (O3 to E = O4)", False),
        Parameter(
            "m1",
            16.28,
            "kg",
            True,
            "mass of body C1 (a CAD-derived URDF's inner link, unverified)",
            True,
        ),
        Parameter(
            "m2",
            8.42,
            "kg",
            True,
            "mass of body C2 (a CAD-derived URDF's outer link, unverified)",
            True,
        ),
        Parameter(
            "m3",
            2.19,
            "kg",
            True,
            "mass of body C3 at O3: 0.19 kg quill plus the 2 kg rated payload",
            True,
        ),
        Parameter(
            "lG1",
            0.1625,
            "m",
            True,
            "distance of G1 from the axis (O0, z0): half of a1",
            True,
        ),
        Parameter(
            "lG2",
            0.1375,
            "m",
            True,
            "distance of G2 from the axis (O1, z1): half of a2",
            True,
        ),
        Parameter("I4", 0.005, "kg·m²", True, "moment of inertia of C4 about (O4, z4)", True),
        Parameter("g", 9.81, "m/s²", False, "gravitational acceleration, along -z0", False),
    )
}

#: Default parameter values (SI), by name.
DEFAULT_PARAMS: dict[str, float] = {name: p.default for name, p in PARAMETERS.items()}
