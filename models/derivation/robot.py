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

import numpy as np
import numpy.typing as npt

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
        from models.derivation import symbols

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

    from models.derivation import symbols as s

    theta3 = sp.sympify(theta3, strict=True)  # a number or an expression, never text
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

#: The rows of a 6-row Jacobian a SCARA controls, (vx, vy, vz, ωz): its 4×4 reduced
#: Jacobian, whose determinant says where the arm is singular.
REDUCED_ROWS: tuple[int, ...] = (0, 1, 2, 5)

#: The joint limits and top speeds as arrays in the order of q (SI), for vectorised checks.
#: Read-only: they are :data:`JOINTS`, written once.
LOWER: npt.NDArray[np.float64] = np.array([j.lower for j in JOINTS])
UPPER: npt.NDArray[np.float64] = np.array([j.upper for j in JOINTS])
MAX_SPEED: npt.NDArray[np.float64] = np.array([j.max_speed for j in JOINTS])
for _array in (LOWER, UPPER, MAX_SPEED):
    _array.setflags(write=False)


@dataclass(frozen=True)
class Parameter:
    """A parameter of the model: default (SI), bounds, and whether it is illustrative.

    The bounds are the one place the accepted range of a parameter is written: the
    evaluator, the JSON API's schema and the GUI's number inputs all read them. They
    keep every result finite (the singularity index divides by a1·a2, H must stay
    positive definite) without forbidding any robot worth studying.
    """

    name: str
    default: float
    unit: str
    illustrative: bool
    description: str
    minimum: float
    maximum: float
    #: True when ``minimum`` itself is refused (a mass or inertia must be > 0).
    exclusive_minimum: bool = False

    @property
    def must_be_positive(self) -> bool:
        return self.minimum > 0 or (self.minimum == 0 and self.exclusive_minimum)

    @property
    def symbol(self) -> sp.Symbol:
        """The parameter's sympy symbol."""
        from models.derivation import symbols

        return symbols.PARAMETERS[self.name]


def _length(name: str, default: float, illustrative: bool, description: str) -> Parameter:
    """A length of at least a micrometre and at most 10 m."""
    return Parameter(name, default, "m", illustrative, description, 1e-6, 10.0)


def _mass(name: str, default: float, description: str, unit: str = "kg") -> Parameter:
    """A (illustrative) mass or inertia: positive, at most 10,000 kg (1,000 kg·m²)."""
    top = 1e4 if unit == "kg" else 1e3
    return Parameter(name, default, unit, True, description, 0.0, top, exclusive_minimum=True)


#: Every parameter, by name. Masses and inertia are the app's illustrative choice.
PARAMETERS: dict[str, Parameter] = {
    p.name: p
    for p in (
        _length("a1", 0.325, False, "length of link 1 (O0 to O1)"),
        _length("a2", 0.275, False, "length of link 2 (O1 to O2)"),
        Parameter("d4", -0.020, "m", False, "gripper offset along z3 (O3 to E = O4)", -10.0, 10.0),
        _mass("m1", 16.28, "mass of body C1 (a CAD-derived URDF's inner link, unverified)"),
        _mass("m2", 8.42, "mass of body C2 (a CAD-derived URDF's outer link, unverified)"),
        _mass("m3", 2.19, "mass of body C3 at O3: 0.19 kg quill plus the 2 kg rated payload"),
        _length("lG1", 0.1625, True, "distance of G1 from the axis (O0, z0): half of a1"),
        _length("lG2", 0.1375, True, "distance of G2 from the axis (O1, z1): half of a2"),
        _mass("I4", 0.005, "moment of inertia of C4 about (O4, z4)", unit="kg·m²"),
        Parameter("g", 9.81, "m/s²", False, "gravitational acceleration, along -z0", 0.0, 100.0),
    )
}

#: Default parameter values (SI), by name.
DEFAULT_PARAMS: dict[str, float] = {name: p.default for name, p in PARAMETERS.items()}
