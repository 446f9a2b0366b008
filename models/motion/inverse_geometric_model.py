"""The inverse geometric model: joint values for a target pose of the gripper.

From ⁰A₄ (question 1(b)): E = (a1 c1 + a2 c12, a1 s1 + a2 s12, d4 - d3) and the
gripper's x4 axis makes the angle φ = θ1 + θ2 + θ4 with x0. So for a target
(x, y, z, φ):

* d3 = d4 - z;
* c2 = (x² + y² - a1² - a2²) / (2 a1 a2), two elbows θ2 = ±acos(c2);
* θ1 = atan2(y, x) - atan2(a2 s2, a1 + a2 c2);
* θ4 = φ - θ1 - θ2, taken in the turn nearest zero within J4's ±360°.

Elbows: ``"right"`` has θ2 ≥ 0 (the arm bends like a right arm seen from
above, z0 up), ``"left"`` has θ2 ≤ 0.

Examples
--------
>>> sol = inverse_geometric_model(0.325, 0.275, -0.12, math.pi / 2)
>>> [round(x, 9) + 0.0 for x in sol.solution("right").q]
[0.0, 1.570796327, 0.1, 0.0]
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass, field

from models.derivation.robot import JOINTS
from models.errors import FieldError
from models.numeric.evaluate import joints_outside_limits
from models.numeric.validate import resolve_params

ELBOWS: tuple[str, ...] = ("right", "left")


@dataclass(frozen=True)
class IGMSolution:
    """One elbow's joint values [θ1, θ2, d3, θ4] (SI) and the limits it breaks."""

    elbow: str
    q: tuple[float, float, float, float]
    outside_limits: tuple[str, ...]

    @property
    def within_limits(self) -> bool:
        return not self.outside_limits


@dataclass(frozen=True)
class IGMResult:
    """Both elbow solutions, or why there is none (``reason``, in English; ``kind`` says
    which case it is for a translated message: ``"beyond"`` or ``"inside"`` the reach, whose
    radius is ``bound`` (m), or ``"limits"``)."""

    target: tuple[float, float, float, float]
    solutions: tuple[IGMSolution, ...] = field(default_factory=tuple)
    reason: str | None = None
    kind: str | None = None
    bound: float | None = None

    def solution(self, elbow: str) -> IGMSolution | None:
        """The solution of that elbow, if the target is reachable."""
        for s in self.solutions:
            if s.elbow == elbow:
                return s
        return None

    @property
    def feasible(self) -> tuple[IGMSolution, ...]:
        """The solutions inside every joint limit of the Cobra i600."""
        return tuple(s for s in self.solutions if s.within_limits)


def _wrap_theta4(angle: float) -> float:
    """The angle equal to ``angle`` mod 2π nearest zero (J4 spans ±360°)."""
    return math.remainder(angle, 2 * math.pi)


def _out_of_reach(
    target: tuple[float, float, float, float], r: float, a1: float, a2: float
) -> IGMResult | None:
    """The result for a target ``r`` (m) from the axis z0 that no elbow reaches, else None."""
    outer, inner = a1 + a2, abs(a1 - a2)
    tol = 1e-12
    if r > outer + tol:
        return IGMResult(
            target,
            reason=f"out of reach: {r * 1000:.1f} mm from the axis z0, "
            f"beyond a1 + a2 = {outer * 1000:.1f} mm",
            kind="beyond",
            bound=outer,
        )
    if r < inner - tol:
        return IGMResult(
            target,
            reason=f"out of reach: {r * 1000:.1f} mm from the axis z0, "
            f"inside |a1 - a2| = {inner * 1000:.1f} mm",
            kind="inside",
            bound=inner,
        )
    return None


def inverse_geometric_model(
    x: float, y: float, z: float, phi: float = 0.0, params: Mapping[str, float] | None = None
) -> IGMResult:
    """Return both elbow solutions reaching E = (x, y, z) with gripper angle φ.

    Parameters
    ----------
    x, y, z : float
        The target E in R0 (m).
    phi : float
        The gripper's angle (rad).
    params : mapping or None
        Overrides of :data:`models.derivation.robot.DEFAULT_PARAMS` (SI).

    Returns
    -------
    IGMResult
        Each solution with the joints it puts outside the i600's limits; ``reason`` says
        why no solution exists ("out of reach: …"), or why none is within limits.
    """
    for name, value in (("x", x), ("y", y), ("z", z), ("phi", phi)):
        if (
            isinstance(value, bool)
            or not isinstance(value, (int, float))
            or not math.isfinite(value)
        ):
            raise FieldError(name, f"{name}: expected a finite number, got {value!r}")
    p = resolve_params(params)
    a1, a2, d4 = p["a1"], p["a2"], p["d4"]
    target = (float(x), float(y), float(z), float(phi))
    r2 = x * x + y * y
    unreachable = _out_of_reach(target, math.sqrt(r2), a1, a2)
    if unreachable is not None:
        return unreachable
    c2 = max(-1.0, min(1.0, (r2 - a1 * a1 - a2 * a2) / (2 * a1 * a2)))
    d3 = d4 - z
    solutions = []
    for elbow, sign in (("right", 1.0), ("left", -1.0)):
        theta2 = sign * math.acos(c2)
        s2 = math.sin(theta2)
        theta1 = math.atan2(y, x) - math.atan2(a2 * s2, a1 + a2 * c2)
        theta1 = math.remainder(theta1, 2 * math.pi)
        theta4 = _wrap_theta4(phi - theta1 - theta2)
        q = (theta1, theta2, d3, theta4)
        solutions.append(IGMSolution(elbow, q, tuple(joints_outside_limits(q))))
    reason = None
    if not any(s.within_limits for s in solutions):
        broken = sorted(
            {n for s in solutions for n in s.outside_limits}, key=[j.name for j in JOINTS].index
        )
        reason = "outside joint limits: " + ", ".join(broken)
    return IGMResult(target, tuple(solutions), reason, "limits" if reason else None)
