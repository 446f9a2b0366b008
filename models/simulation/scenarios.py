"""The dynamic model run: five scenarios, each returning its samples in SI.

Every scenario returns a dict with ``t`` (N,), ``q``, ``qd``, ``qdd``, ``tau`` (N, 4),
``tau_terms`` (``inertial``, ``centrifugal``, ``coriolis``, ``gravity``, each (N, 4),
from :func:`models.evaluate_batch` at the sampled states: they sum to ``tau`` plus
the stops' reaction ``tau_stop``), ``T`` and ``V`` (N,), ``integration`` (method,
tolerances or step, error estimate, stop contacts) and its own fields:

1. :func:`free` — τ = 0 from a given state;
2. :func:`torque` — a step or a pulse of effort on one joint;
3. :func:`control` — the pick-and-place cycle tracked by an independent-joint PD or by
   computed torque, with a controller model that may be wrong (an unknown payload);
4. :func:`statics` — τ = Jᵀ F for a wrench F at E;
5. :func:`resolved_rate` — q̇ = J⁻¹ V for a velocity command of E, saturated at the
   i600's joint speeds.
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from typing import Any

import numpy as np
import numpy.typing as npt

from models.derivation.robot import JOINTS, LOWER, MAX_SPEED, PARAMETERS, REDUCED_ROWS, UPPER
from models.motion.trajectory import plan_pick_and_place
from models.numeric import _generated_dynamics as gen
from models.numeric.evaluate import evaluate, evaluate_batch
from models.numeric.validate import param_values, resolve_params, vector4
from models.simulation.integrators import DEFAULT_ATOL, DEFAULT_RTOL, DEFAULT_STEP, Run, integrate

FloatArray = npt.NDArray[np.float64]

SCENARIOS: tuple[str, ...] = ("free", "torque", "control", "statics", "resolved_rate")
CONTROLLERS: tuple[str, ...] = ("pd", "computed_torque")
PROFILES: tuple[str, ...] = ("step", "pulse")
#: The rows of J (R0) that the reduced Jacobian keeps: vx, vy, vz, ωz.
_MAX_SPEED, _LOWER, _UPPER = MAX_SPEED, LOWER, UPPER


def _joint(value: Any, field: str) -> int:
    """A joint by index 1…4 or by name (theta1, theta2, d3, theta4) → 0…3."""
    names = [j.name for j in JOINTS]
    if isinstance(value, str) and value in names:
        return names.index(value)
    if isinstance(value, int) and not isinstance(value, bool) and 1 <= value <= 4:
        return value - 1
    raise ValueError(f"{field}: expected 1 to 4 or one of {', '.join(names)}, got {value!r}")


def _finish(run: Run, params: Mapping[str, float] | None, extra: dict[str, Any]) -> dict[str, Any]:
    """The common fields: samples, τ's four terms, T and V from one evaluate_batch."""
    batch = evaluate_batch(run.q, run.qd, run.qdd, params)
    out: dict[str, Any] = {
        "t": run.t,
        "q": run.q,
        "qd": run.qd,
        "qdd": run.qdd,
        "tau": run.tau,
        "tau_stop": run.tau_stop,
        "tau_terms": batch["tau_terms"],
        "T": batch["T"],
        "V": batch["V"],
        "work": run.work,
        "energy_lost": run.energy_lost,
        "integration": run.report.as_dict(),
    }
    out.update(extra)
    return out


def _grid(duration: float, samples: int | None) -> int:
    if samples is None:
        return max(2, min(2001, round(duration * 200) + 1))
    return samples


def free(
    q0: Sequence[float],
    qd0: Sequence[float] | None = None,
    duration: float = 2.0,
    samples: int | None = None,
    params: Mapping[str, float] | None = None,
    method: str = "DOP853",
    rtol: float = DEFAULT_RTOL,
    atol: float = DEFAULT_ATOL,
    step: float = DEFAULT_STEP,
    stops: bool = True,
) -> dict[str, Any]:
    """τ = 0 from (q0, q̇0): the arm coasts, the quill falls to its stop under gravity.

    Without a stop reached, T + V is conserved to the integrator's accuracy."""
    qv, qdv = vector4(q0, "q0"), vector4(qd0, "qd0")
    p = param_values(params)
    run = integrate(
        lambda t, q, qd: (0.0, 0.0, 0.0, 0.0),
        qv,
        qdv,
        duration,
        _grid(duration, samples),
        p,
        method,
        rtol,
        atol,
        step,
        stops,
    )
    return _finish(run, params, {})


def torque_profile(
    joint: int, profile: str, amplitude: float, start: float, width: float
) -> tuple[Any, list[float]]:
    """(τ(t, q, q̇), breakpoints): ``amplitude`` on ``joint`` (0…3) from ``start`` (s), for
    ``width`` s if a pulse."""
    if profile not in PROFILES:
        raise ValueError(f"torque.profile: expected one of {', '.join(PROFILES)}, got {profile!r}")
    for name, value in (("amplitude", amplitude), ("start", start), ("width", width)):
        if not math.isfinite(value):
            raise ValueError(f"torque.{name}: must be finite, got {value}")
    if start < 0:
        raise ValueError(f"torque.start: must be zero or positive (s), got {start:g}")
    if profile == "pulse" and width <= 0:
        raise ValueError(f"torque.width: a pulse lasts a positive time (s), got {width:g}")
    end = start + width if profile == "pulse" else math.inf

    def law(t: float, q: Sequence[float], qd: Sequence[float]) -> tuple[float, ...]:
        value = amplitude if start <= t < end else 0.0
        return tuple(value if k == joint else 0.0 for k in range(4))

    return law, [start] + ([end] if profile == "pulse" else [])


def torque(
    q0: Sequence[float],
    qd0: Sequence[float] | None = None,
    duration: float = 2.0,
    joint: int | str = 1,
    profile: str = "pulse",
    amplitude: float = 20.0,
    start: float = 0.1,
    width: float = 0.2,
    samples: int | None = None,
    params: Mapping[str, float] | None = None,
    method: str = "DOP853",
    rtol: float = DEFAULT_RTOL,
    atol: float = DEFAULT_ATOL,
    step: float = DEFAULT_STEP,
    stops: bool = True,
) -> dict[str, Any]:
    """A step or pulse of effort (N·m, or N on d3) on one joint; the others react through
    H₁₂, H₁₄, B and C."""
    j = _joint(joint, "torque.joint")
    law, breaks = torque_profile(j, profile, float(amplitude), float(start), float(width))
    run = integrate(
        law,
        vector4(q0, "q0"),
        vector4(qd0, "qd0"),
        duration,
        _grid(duration, samples),
        param_values(params),
        method,
        rtol,
        atol,
        step,
        stops,
        breakpoints=breaks,
    )
    return _finish(run, params, {"joint": JOINTS[j].name})


def gains(bandwidth_hz: float, damping: float) -> tuple[float, float]:
    """(K_p, K_v) of the error dynamics ë + K_v ė + K_p e = 0 with natural frequency
    ω = 2π·bandwidth and damping ratio ζ: K_p = ω², K_v = 2ζω."""
    if not (math.isfinite(bandwidth_hz) and bandwidth_hz > 0):
        raise ValueError(f"control.bandwidth: a positive frequency (Hz), got {bandwidth_hz!r}")
    if not (math.isfinite(damping) and damping > 0):
        raise ValueError(f"control.damping: a positive ratio, got {damping!r}")
    omega = 2 * math.pi * bandwidth_hz
    return omega * omega, 2 * damping * omega


def control(
    duration: float | None = None,
    controller: str = "computed_torque",
    bandwidth: float = 10.0,
    damping: float = 1.0,
    payload: float = 0.0,
    samples: int | None = None,
    params: Mapping[str, float] | None = None,
    step: float = DEFAULT_STEP,
    stops: bool = True,
    estimate_error: bool = True,
) -> dict[str, Any]:
    """The pick-and-place cycle (:func:`models.motion.trajectory.plan_pick_and_place`) tracked from
    its start pose at rest, by RK4 at ``step`` (the controller's rate).

    * ``"pd"``: independent joints, ``τ_j = Ĥ_jj(q_d)(K_p e_j + K_v ė_j)``, each joint's
      gains scaled by its own inertia on the controller's model at the cycle's start
      pose, so that ``bandwidth`` and ``damping`` mean the same for every joint.
    * ``"computed_torque"``: ``τ = Ĥ(q)(q̈_d + K_v ė + K_p e) + b̂(q, q̇)``, b̂ = B̂ [q̇²] +
      Ĉ [q̇ᵢq̇ⱼ] + Ĝ.

    Ĥ, b̂ are the controller's model (``params``); the true robot carries ``payload`` kg
    more on m3, which the controller does not know. K_p = ω², K_v = 2ζω (:func:`gains`).
    """
    if controller not in CONTROLLERS:
        raise ValueError(
            f"control.controller: expected one of {', '.join(CONTROLLERS)}, got {controller!r}"
        )
    if not (math.isfinite(payload) and 0 <= payload):
        raise ValueError(f"control.payload: zero or positive (kg), got {payload!r}")
    model = resolve_params(params)
    true = dict(model)
    true["m3"] = model["m3"] + payload
    if true["m3"] > PARAMETERS["m3"].maximum:
        raise ValueError(f"control.payload: m3 + payload at most {PARAMETERS['m3'].maximum:g} kg")
    kp, kv = gains(bandwidth, damping)
    plan = plan_pick_and_place(params=model, dt=0.004)
    total = plan.cycle_time if duration is None else duration
    n_steps = max(1, math.ceil(total / step - 1e-9))
    h = total / n_steps
    # The desired motion at every RK4 stage time: k·h/2 (the cycle repeats).
    times = np.arange(2 * n_steps + 1) * (h / 2)
    qd_all, qdd_d_all, qddd_all = plan.state_at(times, wrap=True)
    half_steps_per_second = 2.0 / h
    desired = {
        round(float(x) / (h / 2)): (a.tolist(), b.tolist(), c.tolist())
        for x, a, b, c in zip(times, qd_all, qdd_d_all, qddd_all, strict=True)
    }
    pc = tuple(model[n] for n in PARAMETERS)
    h0 = np.array(gen.mass_and_bias(*plan.q[0], 0.0, 0.0, 0.0, 0.0, *pc)[:16]).reshape(4, 4)
    inertia = np.diag(h0).tolist()

    def reference(t: float) -> tuple[list[float], list[float], list[float]]:
        key = round(t * half_steps_per_second)
        hit = desired.get(key)
        if hit is not None and abs(key * h / 2 - t) < 1e-9:
            return hit
        a, b, c = plan.state_at(t, wrap=True)  # a sample time between two stages
        return a.tolist(), b.tolist(), c.tolist()

    def pd(t: float, q: Sequence[float], qd: Sequence[float]) -> tuple[float, ...]:
        q_d, v_d, _ = reference(t)
        return tuple(inertia[j] * (kp * (q_d[j] - q[j]) + kv * (v_d[j] - qd[j])) for j in range(4))

    def computed_torque(t: float, q: Sequence[float], qd: Sequence[float]) -> tuple[float, ...]:
        q_d, v_d, a_d = reference(t)
        u0 = a_d[0] + kv * (v_d[0] - qd[0]) + kp * (q_d[0] - q[0])
        u1 = a_d[1] + kv * (v_d[1] - qd[1]) + kp * (q_d[1] - q[1])
        u2 = a_d[2] + kv * (v_d[2] - qd[2]) + kp * (q_d[2] - q[2])
        u3 = a_d[3] + kv * (v_d[3] - qd[3]) + kp * (q_d[3] - q[3])
        f = gen.mass_and_bias(*q, *qd, *pc)  # Ĥ row by row, then b̂: τ = Ĥ u + b̂
        return (
            f[0] * u0 + f[1] * u1 + f[2] * u2 + f[3] * u3 + f[16],
            f[4] * u0 + f[5] * u1 + f[6] * u2 + f[7] * u3 + f[17],
            f[8] * u0 + f[9] * u1 + f[10] * u2 + f[11] * u3 + f[18],
            f[12] * u0 + f[13] * u1 + f[14] * u2 + f[15] * u3 + f[19],
        )

    law = pd if controller == "pd" else computed_torque
    n = _grid(total, samples)
    run = integrate(
        law,
        plan.q[0].tolist(),
        (0.0, 0.0, 0.0, 0.0),
        total,
        n,
        tuple(true[k] for k in PARAMETERS),
        "rk4",
        step=step,
        stops=stops,
        estimate_error=estimate_error,
    )
    q_ref, qd_ref, _ = plan.state_at(run.t, wrap=True)
    error = q_ref - run.q
    return _finish(
        run,
        true,
        {
            "controller": controller,
            "gains": {"Kp": kp, "Kv": kv, "bandwidth": bandwidth, "damping": damping},
            "payload": payload,
            "q_desired": q_ref,
            "qd_desired": qd_ref,
            "tracking_error": error,
            "tracking_error_max": np.max(np.abs(error), axis=0),
            "tracking_error_rms": np.sqrt(np.mean(error**2, axis=0)),
        },
    )


def _reduced_jacobian(j_r0: FloatArray) -> FloatArray:
    return j_r0[..., REDUCED_ROWS, :]


def statics(
    q0: Sequence[float],
    force: Sequence[float] = (0.0, 0.0, 0.0),
    moment: Sequence[float] = (0.0, 0.0, 0.0),
    params: Mapping[str, float] | None = None,
) -> dict[str, Any]:
    """τ = Jᵀ F: the joint efforts with which E exerts the wrench F = (force, moment) (N,
    N·m, in R0) on its surroundings, J = ⁰J (6×4). Holding the pose against gravity too
    takes ``tau = Jᵀ F + G``.

    ``radial`` is the horizontal unit vector from the axis z0 towards E, and
    ``tau_radial`` = Jᵀ (radial, 0) the efforts a 1 N radial force needs: at θ2 = 0 it
    is zero. E, O1 and the axis are then aligned, so the radial force passes through
    both revolute axes (no moment about them), is orthogonal to the quill's z0 and
    produces no moment about z4: the links carry it, the motors don't. By duality it
    is the direction in which E cannot move (Jᵀ F = 0 exactly for F ⟂ image of J).
    """
    qv = vector4(q0, "q0")
    f = _vector3(force, "statics.force")
    m = _vector3(moment, "statics.moment")
    r = evaluate(qv, params=params)
    jac = np.asarray(r["J_R0"])
    wrench = np.array([*f, *m])
    tau_f = jac.T @ wrench
    e = np.asarray(r["A04"])[:3, 3]
    rho = math.hypot(e[0], e[1])
    radial = np.array([e[0] / rho, e[1] / rho, 0.0]) if rho > 0 else np.array([1.0, 0.0, 0.0])
    tau_radial = jac.T @ np.array([*radial, 0.0, 0.0, 0.0])
    g_terms = np.asarray(r["G"])
    zeros = np.zeros((1, 4))
    return {
        "t": np.zeros(1),
        "q": np.array([qv]),
        "qd": zeros,
        "qdd": zeros,
        "tau": (tau_f + g_terms)[None, :],
        "tau_F": tau_f,
        "tau_terms": {
            "inertial": zeros,
            "centrifugal": zeros,
            "coriolis": zeros,
            "gravity": g_terms[None, :],
        },
        "T": np.zeros(1),
        "V": np.array([r["V"]]),
        "wrench": wrench,
        "J_R0": jac,
        "E": e,
        "radial": radial,
        "tau_radial": tau_radial,
        "singular": bool(r["singular"]),
        "integration": {"method": "none (a static pose)"},
    }


def _vector3(value: Any, name: str) -> tuple[float, float, float]:
    try:
        a, b, c = value
        out = (float(a), float(b), float(c))
    except (TypeError, ValueError):
        raise ValueError(f"{name}: expected 3 numbers (x, y, z in R0)") from None
    if not all(math.isfinite(x) for x in out):
        raise ValueError(f"{name}: every entry must be finite")
    return out


def resolved_rate(
    q0: Sequence[float],
    velocity: Sequence[float] = (0.1, 0.0, 0.0, 0.0),
    duration: float = 2.0,
    samples: int | None = None,
    params: Mapping[str, float] | None = None,
    step: float = DEFAULT_STEP,
) -> dict[str, Any]:
    """Jog E at the velocity (vx, vy, vz in m/s, ωz in rad/s, R0): q̇ = J⁻¹ V, by RK4.

    The reduced Jacobian (rows vx, vy, vz, ωz) is inverted at each step; near θ2 → 0
    the joint speeds it asks for blow up, so they are scaled down together to the
    i600's limits: ``saturating`` names the joint at its limit
    at each sample, ``v_achieved`` is the E velocity actually obtained (J q̇). A joint
    reaching its range stops the motion there (``stopped_by``). q̈ is the derivative of
    the sampled q̇; τ = H q̈ + B [q̇²] + C [q̇ᵢq̇ⱼ] + G the efforts this motion needs.
    """
    qv = np.array(vector4(q0, "q0"))
    v = np.array(vector4(velocity, "resolved_rate.velocity"))
    if not (math.isfinite(duration) and duration > 0):
        raise ValueError(f"duration: expected a positive time (s), got {duration!r}")
    n = _grid(duration, samples)
    if not all(_LOWER <= qv) or not all(qv <= _UPPER):
        raise ValueError("q0: outside the i600's joint ranges")
    stopped: dict[str, Any] | None = None

    p = param_values(params)
    vl = v.tolist()
    top = _MAX_SPEED.tolist()

    def rate(q: Sequence[float]) -> tuple[list[float], float, int | None]:
        """(q̇, s, joint): J⁻¹ V scaled by s ∈ (0, 1] so that the fastest joint, relative to
        its limit, is at it (all joints together: E keeps its direction); that joint."""
        try:
            raw = gen.joint_rates(*q, *vl, *p)  # J⁻¹ V, generated from the derivation
        except ZeroDivisionError:  # θ2 = 0 exactly: J⁻¹ V is unbounded along J's null vector
            jac = _reduced_jacobian(np.asarray(evaluate(list(q), params=params)["J_R0"]))
            null = np.linalg.svd(jac)[2][-1]
            return [0.0, 0.0, 0.0, 0.0], 0.0, int(np.argmax(np.abs(null) / _MAX_SPEED))
        ratios = [abs(x) / m for x, m in zip(raw, top, strict=True)]
        worst = max(range(4), key=ratios.__getitem__)
        if ratios[worst] > 1.0:
            scale = 1.0 / ratios[worst]
            return [x * scale for x in raw], scale, worst
        return list(raw), 1.0, None

    n_steps = max(1, math.ceil(duration / step - 1e-9))
    h = duration / n_steps
    grid = np.linspace(0.0, duration, n)
    qs = np.empty((n, 4))
    q = qv.tolist()
    qs[0] = q
    filled = 1
    lower, upper = _LOWER.tolist(), _UPPER.tolist()
    for i in range(n_steps):
        t_next = (i + 1) * h
        if stopped is None:
            k1 = rate(q)[0]
            k2 = rate([a + h / 2 * b for a, b in zip(q, k1, strict=True)])[0]
            k3 = rate([a + h / 2 * b for a, b in zip(q, k2, strict=True)])[0]
            k4 = rate([a + h * b for a, b in zip(q, k3, strict=True)])[0]
            new = [
                a + h / 6 * (b + 2 * c + 2 * d + e)
                for a, b, c, d, e in zip(q, k1, k2, k3, k4, strict=True)
            ]
            beyond = [j for j in range(4) if not lower[j] <= new[j] <= upper[j]]
            if beyond:
                stopped = {"joint": JOINTS[beyond[0]].name, "t": t_next}
                new = [min(max(x, lo), hi) for x, lo, hi in zip(new, lower, upper, strict=True)]
            q = new
        while filled < n and grid[filled] <= t_next + 1e-12:
            qs[filled] = q
            filled += 1
    qds = np.zeros((n, 4))
    scales = np.zeros(n)
    saturating: list[str | None] = []
    stop_index = n
    if stopped is not None:
        stop_index = int(np.searchsorted(grid, stopped["t"] - 1e-12))
    for k in range(n):  # the saturation at each sample
        if k >= stop_index:
            saturating.append(None)
            continue
        qd, scale, worst = rate(qs[k].tolist())
        qds[k], scales[k] = qd, scale
        saturating.append(JOINTS[worst].name if worst is not None else None)
    qdds = np.gradient(qds, grid, axis=0) if n > 2 else np.zeros_like(qds)
    batch = evaluate_batch(qs, qds, qdds, params)
    achieved = np.einsum("nij,nj->ni", _reduced_jacobian(batch["J_R0"]), qds)
    return {
        "t": grid,
        "q": qs,
        "qd": qds,
        "qdd": qdds,
        "tau": batch["tau"],
        "tau_terms": batch["tau_terms"],
        "T": batch["T"],
        "V": batch["V"],
        "v_command": v,
        "v_achieved": achieved,
        "scale": scales,
        "saturating": saturating,
        "speed_ratio": np.abs(qds) / _MAX_SPEED,
        "singularity_index": batch["singularity_index"],
        "stopped_by": stopped,
        "integration": {"method": "rk4", "step": h, "of": "q̇ = J⁻¹ V (kinematic)"},
    }
