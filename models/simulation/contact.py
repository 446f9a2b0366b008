"""The contact model of the stops: pure functions of H, b, τ, q̇ and the touching stops.

Each joint's range (:data:`models.derivation.robot.JOINTS`) is a rigid stop, which can only
push. Two complementarity problems decide which stops hold their joint:

* at an impact (:func:`impact`), on the **impulse**: the stops of the set ``L`` stop their
  joints (``q̇⁺_L = 0``) with impulses ``p_L`` that push, and every other touching joint
  leaves its stop (``q̇⁺`` away from it);
* at rest on a stop (:func:`hold`), on the **acceleration**: the held joints' reactions
  ``λ`` push, and every other touching joint accelerates away from its stop.

``H`` being positive definite, each problem has exactly one solution (the matrices
``Eᵀ H⁻¹ E`` are P-matrices); with at most four stops it is found by trying the subsets.
Sides are ``"lower"`` or ``"upper"``; for each, ``sign`` turns "away from the stop" and
"a push" into a positive number.
"""

from __future__ import annotations

import itertools
from collections.abc import Iterable, Mapping
from dataclasses import dataclass

import numpy as np
import numpy.typing as npt

from models.derivation.robot import LOWER, UPPER
from models.numeric.dynamics import constrained_accelerations, inelastic_impact

FloatArray = npt.NDArray[np.float64]

#: How close to a stop (rad or m) a joint counts as touching it.
CONTACT_TOLERANCE = 1e-9
#: Rounding allowed on a push (N·m·s, N·m) or on a velocity or acceleration away from a
#: stop when the subsets are sorted: a complementarity condition met to this is met.
COMPLEMENTARITY_SLACK = 1e-9


def sign(side: str) -> float:
    """+1 at a lower stop, −1 at an upper one: the direction away from the stop."""
    return 1.0 if side == "lower" else -1.0


def stop_value(j: int, side: str) -> float:
    """The position of joint ``j``'s stop on ``side``."""
    return float(LOWER[j] if side == "lower" else UPPER[j])


def touching(
    q: FloatArray, held: Mapping[int, str], tolerance: float = CONTACT_TOLERANCE
) -> dict[int, str]:
    """The stops each joint touches: the held ones, and every other joint at (or beyond) a
    stop to within ``tolerance``."""
    out = dict(held)
    for j in range(4):
        if j in out:
            continue
        if q[j] <= LOWER[j] + tolerance:
            out[j] = "lower"
        elif q[j] >= UPPER[j] - tolerance:
            out[j] = "upper"
    return out


@dataclass(frozen=True)
class Impact:
    """The outcome of a perfectly plastic impact."""

    qd: FloatArray  # q̇ just after
    locked: dict[int, str]  # the joints the impulse stopped
    impulse: FloatArray  # H (q̇⁺ − q̇⁻): nonzero on the locked joints only (N·m·s, N·s)
    energy_lost: float  # ½ q̇⁻ᵀ H q̇⁻ − ½ q̇⁺ᵀ H q̇⁺ (J)


def impact(h: FloatArray, qd: FloatArray, stops: Mapping[int, str]) -> Impact:
    """The impact of the joints on the touching ``stops``: the one set of stopped joints
    whose impulses all push, every other touching joint leaving its stop."""
    before = 0.5 * float(qd @ h @ qd)
    items = sorted(stops.items())
    for subset in _subsets(items):
        locks = dict(subset)
        after = inelastic_impact(h, qd, locks)
        impulse = h @ (after - qd)
        if _pushes(impulse, locks) and _leaves(after, stops, locks):
            for j in range(4):
                if j not in locks:
                    impulse[j] = 0.0  # rounding of H q̇ on the free joints
            return Impact(after, locks, impulse, before - 0.5 * float(after @ h @ after))
    # Not reached for a positive definite H; kept so that rounding never loses the run.
    return Impact(qd.copy(), {}, np.zeros(4), 0.0)


@dataclass(frozen=True)
class Holding:
    """Which stops hold their joints at rest, with the accelerations and the reactions."""

    locked: dict[int, str]
    qdd: FloatArray
    reaction: FloatArray  # λ, the stops' generalised forces (zero on free joints)


def hold(
    h: FloatArray,
    b: FloatArray,
    tau: FloatArray,
    stops: Mapping[int, str],
    prefer: Mapping[int, str] | None = None,
) -> Holding:
    """The joints at rest on the touching ``stops`` that their stops hold: each pushed,
    every other touching joint accelerating away. ``prefer`` (the set held so far) is tried
    first, so that a contact within the slack keeps its state instead of chattering."""
    candidates: list[dict[int, str]] = []
    if prefer is not None:
        candidates.append(dict(prefer))
    candidates += [dict(s) for s in _subsets(sorted(stops.items()))]
    for locks in candidates:
        qdd, reaction = constrained_accelerations(h, b, tau, locks)
        if _pushes(reaction, locks) and _leaves(qdd, stops, locks):
            return Holding(locks, qdd, reaction)
    qdd, reaction = constrained_accelerations(h, b, tau, {})
    return Holding({}, qdd, reaction)


def _subsets(items: list[tuple[int, str]]) -> Iterable[tuple[tuple[int, str], ...]]:
    """Every subset, largest first (a resting contact kept when two sets tie in the slack)."""
    for size in range(len(items), -1, -1):
        yield from itertools.combinations(items, size)


def _pushes(force: FloatArray, locks: Mapping[int, str]) -> bool:
    return all(sign(side) * force[j] >= -COMPLEMENTARITY_SLACK for j, side in locks.items())


def _leaves(motion: FloatArray, stops: Mapping[int, str], locks: Mapping[int, str]) -> bool:
    return all(
        sign(side) * motion[j] >= -COMPLEMENTARITY_SLACK
        for j, side in stops.items()
        if j not in locks
    )
