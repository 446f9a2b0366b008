"""Resolved-rate motion: jog E at a velocity command, as a robot controller does near the
singularity θ2 = 0.

The reduced ⁰J (rows vx, vy, vz, ωz; generated from the derivation) is block triangular:
vx, vy depend on θ̇1, θ̇2 alone (the planar block ``J_p``, 2×2, in m), and vz, ωz on θ̇1,
θ̇2 through a constant block in ḋ3, θ̇4. So:

* θ̇1, θ̇2 come from **damped least squares** on the planar block,
  ``q̇_p = J_pᵀ (J_p J_pᵀ + λ² I)⁻¹ (vx, vy)``, with
  ``λ² = λ_max² (1 − (w / w_0)²)²`` while the manipulability ``w = |det J_p|`` is below
  ``w_0`` (:data:`DAMPING_MAX`, :data:`DAMPING_ZONE`), and λ = 0 (the exact inverse)
  elsewhere (the square makes the rates smooth where the damping starts, so that RK4
  keeps its order there). Near θ2 = 0 the radial part of the command, which J_p cannot
  produce there, is slowed down smoothly instead of asking for unbounded joint speeds;
* ḋ3, θ̇4 then make vz and ωz exactly: the axes J never blocks move at every pose.

The joint speeds are then scaled down together to the i600's limits. q̇ is a smooth
function of q, so RK4 integrates it to its order, and the reported q̇, speed bars and
E velocity (``J q̇``) are the motion that happens.
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from typing import Any

import numpy as np

from models.derivation.robot import JOINTS, LOWER, MAX_SPEED, UPPER
from models.numeric import _generated_dynamics as gen
from models.numeric.evaluate import evaluate_batch
from models.numeric.validate import param_values, vector4
from models.simulation.budget import Budget, Stopped
from models.simulation.inputs import FieldError
from models.simulation.rk4 import TIME_TOLERANCE, rk4_step, step_count

#: Largest damping λ_max (m) of the least squares, reached at the singularity itself.
DAMPING_MAX = 0.04
#: The damping starts when the manipulability |det J_p| falls below this fraction of its
#: largest value a1·a2 (|sin θ2| < 0.25, θ2 within about 14.5° of 0).
DAMPING_ZONE = 0.25

_MAX_SPEED: list[float] = MAX_SPEED.tolist()
_LOWER: list[float] = LOWER.tolist()
_UPPER: list[float] = UPPER.tolist()


def damped_rates(
    q: Sequence[float], v: Sequence[float], p: tuple[float, ...]
) -> tuple[list[float], float]:
    """(q̇, λ): the joint rates for the E velocity ``v`` = (vx, vy, vz, ωz) at ``q``, before
    the speed limits, and the damping λ (m) used."""
    j = gen.reduced_jacobian(*q, *p)
    if j[2] or j[3] or j[6] or j[7]:  # vx, vy must not depend on ḋ3, θ̇4
        raise ValueError("the reduced Jacobian is not block triangular")
    a, b, c, d = j[0], j[1], j[4], j[5]  # J_p = [[a, b], [c, d]]
    w = abs(a * d - b * c)
    w0 = DAMPING_ZONE * p[0] * p[1]  # a1·a2, the largest |det J_p|
    lam2 = DAMPING_MAX**2 * (1.0 - (w / w0) ** 2) ** 2 if w < w0 else 0.0
    # (J_p J_pᵀ + λ² I) x = (vx, vy), then q̇_p = J_pᵀ x.
    m11, m12, m22 = a * a + b * b + lam2, a * c + b * d, c * c + d * d + lam2
    det = m11 * m22 - m12 * m12
    x1 = (m22 * v[0] - m12 * v[1]) / det
    x2 = (m11 * v[1] - m12 * v[0]) / det
    r1, r2 = a * x1 + c * x2, b * x1 + d * x2
    # vz, ωz: [[j10, j11], [j14, j15]] (ḋ3, θ̇4) = (vz, ωz) − (rows vz, ωz of θ̇1, θ̇2).
    e1 = v[2] - j[8] * r1 - j[9] * r2
    e2 = v[3] - j[12] * r1 - j[13] * r2
    k11, k12, k21, k22 = j[10], j[11], j[14], j[15]
    det_k = k11 * k22 - k12 * k21
    return [r1, r2, (k22 * e1 - k12 * e2) / det_k, (k11 * e2 - k21 * e1) / det_k], math.sqrt(lam2)


def limited_rates(
    q: Sequence[float], v: Sequence[float], p: tuple[float, ...]
) -> tuple[list[float], float, int | None, float]:
    """(q̇, s, joint, λ): :func:`damped_rates` scaled by s ∈ (0, 1] so that the fastest
    joint, relative to its limit, is at it (all joints together); that joint (None when
    none is), the damping."""
    raw, lam = damped_rates(q, v, p)
    ratios = [abs(x) / m for x, m in zip(raw, _MAX_SPEED, strict=True)]
    worst = max(range(4), key=ratios.__getitem__)
    if ratios[worst] > 1.0:
        scale = 1.0 / ratios[worst]
        return [x * scale for x in raw], scale, worst, lam
    return raw, 1.0, None, lam


def resolved_rate(
    q0: Sequence[float],
    velocity: Sequence[float] = (0.1, 0.0, 0.0, 0.0),
    duration: float = 2.0,
    samples: int | None = None,
    params: Mapping[str, float] | None = None,
    step: float = 1e-3,
    budget: Budget | None = None,
) -> dict[str, Any]:
    """Jog E at the velocity (vx, vy, vz in m/s, ωz in rad/s, R0) from ``q0``, by RK4.

    Returns the samples with ``qd`` the joint rates actually integrated, ``scale`` and
    ``saturating`` (the joint at its speed limit, or None), ``damping`` (λ, m) and
    ``v_achieved = J q̇`` the E velocity actually obtained. A joint reaching its range
    stops the motion there (``stopped_by``). q̈ is the derivative of the sampled q̇; τ =
    H q̈ + B [q̇²] + C [q̇ᵢq̇ⱼ] + G the efforts this motion needs. ``completed`` is False,
    with the reason, past the budget.
    """
    qv = vector4(q0, "q0")
    v = vector4(velocity, "resolved_rate.velocity")
    if not (math.isfinite(duration) and duration > 0):
        raise FieldError("duration", f"duration: expected a positive time (s), got {duration!r}")
    if not all(lo <= x <= hi for x, lo, hi in zip(qv, _LOWER, _UPPER, strict=True)):
        raise FieldError("q0", "q0: outside the i600's joint ranges")
    budget = budget if budget is not None else Budget()
    n = samples if samples is not None else max(2, min(2001, round(duration * 200) + 1))
    p = param_values(params)
    n_steps, h = step_count(duration, step)
    grid = np.linspace(0.0, duration, n)

    def f(_: float, q: Sequence[float]) -> list[float]:
        budget.tick()
        return limited_rates(q, v, p)[0]

    qs = np.empty((n, 4))
    q = list(qv)
    qs[0] = q
    filled = 1
    stopped: dict[str, Any] | None = None
    outcome: dict[str, str] | None = None
    t_reached = duration
    try:
        for i in range(n_steps):
            t, t_next = i * h, (i + 1) * h
            new = rk4_step(f, t, q, h)
            beyond = [j for j in range(4) if not _LOWER[j] <= new[j] <= _UPPER[j]]
            if beyond:
                stopped = {"joint": JOINTS[beyond[0]].name, "t": t_next}
                new = [min(max(x, lo), hi) for x, lo, hi in zip(new, _LOWER, _UPPER, strict=True)]
            while filled < n and grid[filled] <= t_next + TIME_TOLERANCE:
                s = float(grid[filled])
                qs[filled] = new if s >= t_next - TIME_TOLERANCE else rk4_step(f, t, q, s - t)
                filled += 1
            q = new
            if stopped is not None:
                qs[filled:] = q
                filled = n
                break
    except Stopped as exc:
        outcome = {"reason": exc.reason, "message": exc.message}
        t_reached = float(grid[filled - 1])
    grid, qs = grid[:filled], qs[:filled]
    return _samples(grid, qs, v, p, params, h, stopped, outcome, t_reached)


def _samples(
    grid: np.ndarray,
    qs: np.ndarray,
    v: Sequence[float],
    p: tuple[float, ...],
    params: Mapping[str, float] | None,
    h: float,
    stopped: dict[str, Any] | None,
    outcome: dict[str, str] | None,
    t_reached: float,
) -> dict[str, Any]:
    n = len(grid)
    qds = np.zeros((n, 4))
    scales = np.zeros(n)
    damping = np.zeros(n)
    saturating: list[str | None] = []
    stop_index = n
    if stopped is not None:
        stop_index = int(np.searchsorted(grid, stopped["t"] - TIME_TOLERANCE))
    for k in range(n):  # the rates at each sample: the motion integrated there
        if k >= stop_index:
            saturating.append(None)
            continue
        qd, scale, worst, lam = limited_rates(qs[k].tolist(), v, p)
        qds[k], scales[k], damping[k] = qd, scale, lam
        saturating.append(JOINTS[worst].name if worst is not None else None)
    qdds = np.gradient(qds, grid, axis=0) if n > 2 else np.zeros_like(qds)
    batch = evaluate_batch(qs, qds, qdds, params)
    jac = gen.reduced_jacobian_batch(*qs.T, *p, np.empty((16, n)))  # rows vx, vy, vz, ωz
    achieved = np.einsum("ijn,nj->ni", np.asarray(jac).reshape(4, 4, n), qds)
    return {
        "t": grid,
        "q": qs,
        "qd": qds,
        "qdd": qdds,
        "tau": batch["tau"],
        "tau_stop": np.zeros((n, 4)),
        "tau_terms": batch["tau_terms"],
        "T": batch["T"],
        "V": batch["V"],
        "v_command": np.asarray(v, dtype=float),
        "v_achieved": achieved,
        "scale": scales,
        "saturating": saturating,
        "damping": damping,
        "damped": damping > 0,
        "speed_ratio": np.abs(qds) / np.array(_MAX_SPEED),
        "singularity_index": batch["singularity_index"],
        "stopped_by": stopped,
        "integration": {
            "method": "rk4",
            "step": h,
            "of": "q̇ from damped least squares on J (kinematic)",
            "damping_max": DAMPING_MAX,
            "damping_zone": DAMPING_ZONE,
            "completed": outcome is None,
            "t_reached": t_reached,
            "stopped": outcome,
        },
    }
