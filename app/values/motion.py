"""Motion panel values: the gizmo's inverse model, the workspace and the pick-and-place cycle.

Pure functions from a request to plain data, like :mod:`app.values.panels`; the GUI only
draws what they return. The numbers come from :mod:`models` (inverse geometric
model, ``workspace_grid``, the planned cycle evaluated by one ``evaluate_batch``).
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from functools import lru_cache
from typing import Any

import numpy as np

from app.html.style import WORKSPACE_RGB
from app.values.units import DISPLAY_FACTORS, JOINT_NAMES
from models.motion.inverse_geometric_model import inverse_geometric_model
from models.motion.trajectory import Trajectory, plan_pick_and_place
from models.motion.workspace import workspace_boundary, workspace_grid


def gizmo_target(
    x: float, y: float, z: float, phi: float, elbow: str, params: Mapping[str, float] | None
) -> dict[str, Any]:
    """The joint values that put E at (x, y, z) with gripper angle φ, for the elbow chosen.

    Returns ``{"ok": True, "q": [...]}`` or ``{"ok": False, "reason": "...", "notice":
    {...}}``; when the chosen elbow breaks a limit but the other does not, the reason says
    so. ``reason`` is in English (the API's); ``notice`` is the same for a translated
    message: the ``content/ui.toml`` key (``motion_unreachable_beyond``, ``…_inside``,
    ``…_limits``, ``…_limits_other``) and its ``values`` (``distance``/``bound`` in mm, or
    ``elbow``, ``joints``, ``other``).
    """
    result = inverse_geometric_model(x, y, z, phi, dict(params) if params else None)
    chosen = result.solution(elbow)
    if chosen is None:
        far = {
            "distance": f"{math.hypot(x, y) * 1000:.1f}",
            "bound": f"{(result.bound or 0.0) * 1000:.1f}",
        }
        key = f"motion_unreachable_{result.kind or 'beyond'}"
        return {
            "ok": False,
            "reason": result.reason or "no solution",
            "notice": {"key": key, "values": far},
        }
    if chosen.within_limits:
        return {"ok": True, "q": list(chosen.q), "elbow": elbow}
    other = [s.elbow for s in result.feasible]
    reason = f"{elbow} elbow: outside joint limits: {', '.join(chosen.outside_limits)}"
    joints = ", ".join(JOINT_NAMES.get(n, n) for n in chosen.outside_limits)
    key = "motion_unreachable_limits"
    values = {"elbow": elbow, "joints": joints}
    if other:
        reason += f" (the {other[0]} elbow reaches it)"
        key = "motion_unreachable_limits_other"
        values["other"] = other[0]
    return {"ok": False, "reason": reason, "notice": {"key": key, "values": values}}


def _colour(index: np.ndarray) -> np.ndarray:
    """|sin θ2| in [0, 1] → RGB: red at the singular boundary, yellow, then green inside."""
    t = np.clip(np.asarray(index, dtype=float), 0.0, 1.0)[:, None]
    red, yellow, green = (np.array(c, float) for c in WORKSPACE_RGB)
    low = red + (yellow - red) * np.clip(t / 0.3, 0, 1)
    high = yellow + (green - yellow) * np.clip((t - 0.3) / 0.7, 0, 1)
    return np.where(t < 0.3, low, high).astype(np.uint8)


def workspace_values(
    z: float, params: Mapping[str, float] | None = None, n: int = 81
) -> dict[str, Any]:
    """Points of the reachable region in the plane z coloured by |det J|, and its outline."""
    p = dict(params) if params else None
    grid = workspace_grid(z, p, n=n)
    mask = grid.reachable
    points = np.column_stack([grid.X[mask], grid.Y[mask], np.full(int(mask.sum()), z)])
    boundary = workspace_boundary(z, p)
    return {
        "points": points,
        "colours": _colour(grid.singularity_index[mask]),
        "abs_det_J_R2": grid.abs_det_J_R2[mask],
        "outline": boundary.outline,
        "reason": grid.reason,
    }


@lru_cache(maxsize=8)
def _planned(params_items: tuple[tuple[str, float], ...]) -> Trajectory:
    return plan_pick_and_place(params=dict(params_items) or None, dt=0.004)


def cycle_values(params: Mapping[str, float] | None = None) -> dict[str, Any]:
    """The pick-and-place cycle's plot data (SI; angles also in degrees for the plots)."""
    items = tuple(sorted((params or {}).items()))
    trajectory = _planned(items)
    data = trajectory.evaluate(dict(items) or None)
    return {
        "trajectory": trajectory,
        "t": data.t,
        "cycle_time": data.cycle_time,
        "boundaries": data.boundaries,
        "q_display": data.q * DISPLAY_FACTORS,  # °, °, mm, °
        "qd_display": data.qd * DISPLAY_FACTORS,  # °/s, °/s, mm/s, °/s
        "tau": data.tau,
        "tau_terms": data.tau_terms,
        "det_J_R2": data.det_J_R2,
        "T": data.T,
        "power": data.power,
        "E": data.E,
    }


def cycle_state(params: Mapping[str, float] | None, t: float) -> tuple[list[float], ...]:
    """The cycle's exact (q, q̇, q̈) at time t (s), for playing and scrubbing."""
    trajectory = _planned(tuple(sorted((params or {}).items())))
    q, qd, qdd = trajectory.state_at(t)
    return list(map(float, q)), list(map(float, qd)), list(map(float, qdd))
