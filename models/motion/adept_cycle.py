"""The Adept cycle's poses: from the pick point P, 25 mm up, 305 mm across, 25 mm down to the
place point Q, and back the same way; each pose with its joint values by the inverse
geometric model (one elbow throughout).

>>> [w.name for w in cycle_waypoints(ADEPT_CYCLE)][:3]
['pick', 'above pick', 'above place']
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass

from models.derivation.robot import JOINTS
from models.errors import FieldError
from models.motion.inverse_geometric_model import ELBOWS, inverse_geometric_model

#: Default pick point P (m, in R0): in front of the robot, 400 mm out, 152.5 mm to the right.
PICK: tuple[float, float, float] = (0.400, -0.1525, -0.170)
#: Default lift (m) and crossing (m) of the Adept cycle, and its direction in R0's xy.
LIFT = 0.025
ACROSS = 0.305
DIRECTION: tuple[float, float] = (0.0, 1.0)


@dataclass(frozen=True)
class Cycle:
    """Where the Adept cycle goes: P, P + lift, Q + lift, Q and back, Q = P + across · direction.

    Attributes
    ----------
    pick : sequence of 3 floats
        The pick point P (m, in R0), where the cycle starts and ends at rest.
    lift, across : float
        The vertical lift (m) at both ends and the horizontal distance P → Q (m).
    direction : sequence of 2 floats
        The direction of P → Q in R0's xy (normalised where it is used).
    phi : float
        The gripper angle in R0 (rad), held at every waypoint.
    elbow : str
        ``"right"`` (θ2 ≥ 0) or ``"left"``, used for every waypoint.
    """

    pick: Sequence[float] = PICK
    lift: float = LIFT
    across: float = ACROSS
    direction: Sequence[float] = DIRECTION
    phi: float = 0.0
    elbow: str = "right"


#: The Adept cycle of the exercise (its default P, lift, crossing and direction).
ADEPT_CYCLE = Cycle()


@dataclass(frozen=True, eq=False)
class Waypoint:
    """A pose of the cycle: E's position (m), gripper angle (rad), and its joint values."""

    name: str
    position: tuple[float, float, float]
    phi: float
    q: tuple[float, float, float, float]


def _unwrap_theta4(theta4: float, previous: float) -> float:
    """θ4 + 2πk nearest ``previous`` within J4's range (θ4 itself if none is nearer)."""
    j4 = JOINTS[3]
    best = theta4
    for k in (-2, -1, 1, 2):
        cand = theta4 + 2 * math.pi * k
        if j4.lower <= cand <= j4.upper and abs(cand - previous) < abs(best - previous):
            best = cand
    return best


def _poses(cycle: Cycle) -> tuple[tuple[str, tuple[float, float, float]], ...]:
    """The cycle's seven named positions of E (m), its elbow and distances checked."""
    elbow, lift, across = cycle.elbow, cycle.lift, cycle.across
    if elbow not in ELBOWS:
        raise FieldError("elbow", f"elbow: expected one of {ELBOWS}, got {elbow!r}")
    if not (math.isfinite(lift) and lift > 0):
        raise FieldError("lift", f"lift: expected a positive distance (m), got {lift!r}")
    if not (math.isfinite(across) and across > 0):
        raise FieldError("across", f"across: expected a positive distance (m), got {across!r}")
    px, py, pz = (float(v) for v in cycle.pick)
    dx, dy = (float(v) for v in cycle.direction)
    norm = math.hypot(dx, dy)
    if not (math.isfinite(norm) and norm > 0):
        raise FieldError(
            "direction",
            f"direction: expected a non-zero horizontal vector, got {cycle.direction!r}",
        )
    qx, qy = px + across * dx / norm, py + across * dy / norm
    up = pz + lift
    return (
        ("pick", (px, py, pz)),
        ("above pick", (px, py, up)),
        ("above place", (qx, qy, up)),
        ("place", (qx, qy, pz)),
        ("above place", (qx, qy, up)),
        ("above pick", (px, py, up)),
        ("pick", (px, py, pz)),
    )


def cycle_waypoints(
    cycle: Cycle = ADEPT_CYCLE, params: Mapping[str, float] | None = None
) -> tuple[Waypoint, ...]:
    """Return the seven poses of the Adept cycle and their joint values (one elbow throughout).

    Parameters
    ----------
    cycle : Cycle
        P, P + lift, Q + lift, Q, Q + lift, P + lift, P.
    params : mapping or None
        Overrides of :data:`models.derivation.robot.DEFAULT_PARAMS` (SI).

    Returns
    -------
    tuple of 7 Waypoint
        Each pose with its joint values by the inverse geometric model.

    Raises
    ------
    ValueError
        With the inverse geometric model's reason, if a pose is out of reach or outside
        the chosen elbow's limits (a FieldError for a bad elbow, lift, across or direction).
    """
    elbow, phi = cycle.elbow, cycle.phi
    poses = _poses(cycle)
    out: list[Waypoint] = []
    for name, pos in poses:
        result = inverse_geometric_model(*pos, phi, params)
        sol = result.solution(elbow)
        if sol is None or not sol.within_limits:
            if sol is None:
                why = str(result.reason)
            else:
                why = f"the {elbow} elbow is outside joint limits: {', '.join(sol.outside_limits)}"
            raise ValueError(f"{name} at ({pos[0]:.4f}, {pos[1]:.4f}, {pos[2]:.4f}) m: {why}")
        q = list(sol.q)
        if out:
            q[3] = _unwrap_theta4(q[3], out[-1].q[3])
        out.append(Waypoint(name, pos, float(phi), (q[0], q[1], q[2], q[3])))
    return tuple(out)
