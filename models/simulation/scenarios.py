"""The dynamic model run: five scenarios, each returning its samples in SI.

Every scenario returns a dict with ``t`` (N,), ``q``, ``qd``, ``qdd``, ``tau`` (N, 4),
``tau_terms`` (``inertial``, ``centrifugal``, ``coriolis``, ``gravity``, each (N, 4),
from :func:`models.evaluate_batch` at the sampled states: they sum to ``tau`` plus
the stops' reaction ``tau_stop``), ``T`` and ``V`` (N,), ``integration`` (method,
tolerances or step, error estimate, stop contacts, whether the run completed) and its
own fields:

1. :func:`free` — τ = 0 from a given state;
2. :func:`torque` — a step or a pulse of effort on one joint;
3. :func:`control` — the pick-and-place cycle tracked by a PD (with or without gravity
   compensation) or by computed torque (:mod:`models.simulation.controllers`), with a
   controller model that may be wrong (an unknown payload);
4. :func:`statics` — τ = Jᵀ F for a wrench F at E;
5. :func:`resolved_rate` — E jogged at a velocity command
   (:mod:`models.simulation.resolved_rate`).

How each is integrated is an :class:`models.simulation.integrators.Options`; every run is
bounded by its budget (:mod:`models.simulation.budget`).
"""

from __future__ import annotations

import math
from collections.abc import Callable, Mapping, Sequence
from dataclasses import replace
from typing import Any

import numpy as np
import numpy.typing as npt

from models.derivation.robot import JOINTS, PARAMETERS
from models.motion.trajectory import plan_pick_and_place
from models.numeric.evaluate import evaluate, evaluate_batch
from models.numeric.validate import param_values, resolve_params, vector4
from models.simulation import controllers
from models.simulation.controllers import gains
from models.simulation.inputs import (
    CONTROL,
    CONTROLLERS,
    PROFILES,
    SCENARIOS,
    TORQUE,
    ControlDefaults,
    FieldError,
    TorqueDefaults,
)
from models.simulation.integrators import Options, Run, integrate
from models.simulation.resolved_rate import resolved_rate
from models.simulation.rk4 import dominant, stable_step, step_count

FloatArray = npt.NDArray[np.float64]

#: A time within this (s) of a stage time k·h/2 reads the reference's table.
STAGE_TOLERANCE = 1e-9
#: The energy balance ΔT + ΔV − W + E_lost may be off by this fraction of the energy that
#: moved before a run counts as diverged (a sound run is off by less than 1e-6).
ENERGY_DIVERGENCE = 0.05

__all__ = [
    "CONTROLLERS",
    "PROFILES",
    "SCENARIOS",
    "Options",
    "control",
    "free",
    "gains",
    "resolved_rate",
    "statics",
    "torque",
    "torque_profile",
]


def _joint(value: Any, field: str) -> int:
    """A joint by index 1…4 or by name (theta1, theta2, d3, theta4) → 0…3."""
    names = [j.name for j in JOINTS]
    if isinstance(value, str) and value in names:
        return names.index(value)
    if isinstance(value, int) and not isinstance(value, bool) and 1 <= value <= 4:
        return value - 1
    raise FieldError(field, f"{field}: expected 1 to 4 or one of {', '.join(names)}, got {value!r}")


def _finish(
    run: Run,
    params: Mapping[str, float] | None,
    extra: dict[str, Any],
    explain: Callable[[Run], None] | None = None,
) -> dict[str, Any]:
    """The common fields: samples, τ's four terms, T and V from one evaluate_batch, and
    the energy balance, whose blow-up marks a diverged run (then ``explain`` says why)."""
    with np.errstate(all="ignore"):  # a diverged run's last samples may overflow
        batch = evaluate_batch(run.q, run.qd, run.qdd, params)
        _check_energy(run, batch["T"], batch["V"])
    if explain is not None:
        explain(run)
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


def _check_energy(run: Run, kinetic: FloatArray, potential: FloatArray) -> None:
    """ΔT + ΔV = W − E_lost holds to the integrator's accuracy; far off, the run diverged."""
    if len(run.t) < 2:
        return
    energy = kinetic + potential
    residual = energy - energy[0] - run.work + run.energy_lost
    # The energy that moved: kinetic, potential change, work and losses (J); 1 mJ at least,
    # so that the rounding of a motion at rest is not a blow-up.
    moved = (
        kinetic
        + np.abs(potential - potential[0])
        + np.abs(run.work)
        + run.energy_lost
        + kinetic[0]
        + 1e-3
    )
    scale = np.maximum.accumulate(moved)
    bad = np.flatnonzero(~np.isfinite(residual) | (np.abs(residual) > ENERGY_DIVERGENCE * scale))
    report = run.report
    report.energy_residual = float(np.max(np.abs(residual)))
    if len(bad) and report.completed:
        t = float(run.t[bad[0]])
        report.completed = False
        report.t_reached = t
        report.stopped = {
            "reason": "diverged",
            "message": (
                f"the energy balance is off by {abs(residual[bad[0]]):.3g} J at t = {t:.4g} s: "
                "the integration diverged (take a shorter step)"
            ),
        }


def free(
    q0: Sequence[float],
    qd0: Sequence[float] | None = None,
    duration: float = 2.0,
    options: Options | None = None,
) -> dict[str, Any]:
    """τ = 0 from (q0, q̇0): the arm coasts, the quill falls to its stop under gravity.

    Without a stop reached, T + V is conserved to the integrator's accuracy."""
    options = options or Options()
    qv, qdv = vector4(q0, "q0"), vector4(qd0, "qd0")
    p = param_values(options.params)
    run = integrate(lambda t, q, qd: (0.0, 0.0, 0.0, 0.0), qv, qdv, duration, p, options)
    return _finish(run, options.params, {})


def torque_profile(
    joint: int, profile: str, amplitude: float, start: float, width: float
) -> tuple[Any, list[float]]:
    """(τ(t, q, q̇), breakpoints): ``amplitude`` on ``joint`` (0…3) from ``start`` (s), for
    ``width`` s if a pulse."""
    if profile not in PROFILES:
        raise FieldError(
            "torque.profile",
            f"torque.profile: expected one of {', '.join(PROFILES)}, got {profile!r}",
        )
    for name, value in (("amplitude", amplitude), ("start", start), ("width", width)):
        if not math.isfinite(value):
            raise FieldError(f"torque.{name}", f"torque.{name}: must be finite, got {value}")
    if start < 0:
        raise FieldError(
            "torque.start", f"torque.start: must be zero or positive (s), got {start:g}"
        )
    if profile == "pulse" and width <= 0:
        raise FieldError(
            "torque.width", f"torque.width: a pulse lasts a positive time (s), got {width:g}"
        )
    end = start + width if profile == "pulse" else math.inf

    def law(t: float, q: Sequence[float], qd: Sequence[float]) -> tuple[float, ...]:
        value = amplitude if start <= t < end else 0.0
        return tuple(value if k == joint else 0.0 for k in range(4))

    return law, [start] + ([end] if profile == "pulse" else [])


def torque(
    q0: Sequence[float],
    qd0: Sequence[float] | None = None,
    duration: float = 2.0,
    effort: TorqueDefaults = TORQUE,
    options: Options | None = None,
) -> dict[str, Any]:
    """A step or pulse of effort (N·m, or N on d3) on one joint (``effort``: which, its
    shape, amplitude, start and width); the others react through H₁₂, H₁₄, B and C."""
    options = options or Options()
    j = _joint(effort.joint, "torque.joint")
    law, breaks = torque_profile(
        j, effort.profile, float(effort.amplitude), float(effort.start), float(effort.width)
    )
    qv, qdv = vector4(q0, "q0"), vector4(qd0, "qd0")
    p = param_values(options.params)
    run = integrate(law, qv, qdv, duration, p, options, breakpoints=breaks)
    return _finish(run, options.params, {"joint": JOINTS[j].name})


def _reference(plan: Any, total: float, step: float) -> Any:
    """q_d(t), q̇_d(t), q̈_d(t) of the cycle (repeated), read from a table at the RK4 stage
    times k·h/2 and computed between them (a sample time)."""
    n_steps, h = step_count(total, step)
    times = np.arange(2 * n_steps + 1) * (h / 2)
    q_all, qd_all, qdd_all = plan.state_at(times, wrap=True)
    half_steps_per_second = 2.0 / h
    table = {
        round(float(x) / (h / 2)): (a.tolist(), b.tolist(), c.tolist())
        for x, a, b, c in zip(times, q_all, qd_all, qdd_all, strict=True)
    }

    def reference(t: float) -> tuple[list[float], list[float], list[float]]:
        key = round(t * half_steps_per_second)
        hit = table.get(key)
        if hit is not None and abs(key * h / 2 - t) < STAGE_TOLERANCE:
            return hit
        a, b, c = plan.state_at(t, wrap=True)
        return a.tolist(), b.tolist(), c.tolist()

    return reference


def control(
    duration: float | None = None,
    tracking: ControlDefaults = CONTROL,
    options: Options | None = None,
) -> dict[str, Any]:
    """The pick-and-place cycle (:func:`models.motion.trajectory.plan_pick_and_place`)
    tracked from its start pose at rest, by RK4 at ``options.step`` (the controller's
    rate), with a law of :mod:`models.simulation.controllers`.

    Ĥ, b̂ are the controller's model (``options.params``); the true robot carries
    ``payload`` kg more on m3, which the controller does not know. Before the run, the
    loop's modes at the start pose give the longest stable step (``stable_step``); a
    longer step is run all the same, and its divergence reported with what to change.
    ``tracking``: the controller, its bandwidth (Hz) and damping, and the payload (kg).
    """
    controller, payload = tracking.controller, tracking.payload
    bandwidth, damping = tracking.bandwidth, tracking.damping
    options = replace(options or Options(), method="rk4")
    controllers.check_controller(controller)
    if not (math.isfinite(payload) and 0 <= payload):
        raise FieldError(
            "control.payload", f"control.payload: zero or positive (kg), got {payload!r}"
        )
    model = resolve_params(options.params)
    true = dict(model)
    true["m3"] = model["m3"] + payload
    if true["m3"] > PARAMETERS["m3"].maximum:
        raise FieldError(
            "control.payload",
            f"control.payload: m3 + payload at most {PARAMETERS['m3'].maximum:g} kg",
        )
    kp, kv = gains(bandwidth, damping)
    try:
        plan = plan_pick_and_place(params=model, dt=0.004)
    except ValueError as exc:  # the cycle's waypoints out of reach of these lengths
        raise FieldError("params", f"params: the cycle cannot be planned: {exc}") from None
    total = plan.cycle_time if duration is None else duration
    pm = tuple(model[n] for n in PARAMETERS)
    pt = tuple(true[n] for n in PARAMETERS)
    q_start = plan.q[0].tolist()
    reference = _reference(plan, total, options.step)
    inertia = np.diag(controllers.mass_matrix(q_start, pm)).tolist()
    if controller == "computed_torque":
        law = controllers.computed_torque_law(reference, kp, kv, pm)
    else:
        law = controllers.pd_law(
            reference, kp, kv, inertia, pm if controller == "pd_gravity" else None
        )
    rates = controllers.closed_loop_rates(controller, q_start, kp, kv, pm, pt)
    longest = stable_step(rates)
    run = integrate(law, q_start, (0.0, 0.0, 0.0, 0.0), total, pt, options, stable_step=longest)
    q_ref, qd_ref, _ = plan.state_at(run.t, wrap=True)
    error = q_ref - run.q
    extra = {
        "controller": controller,
        "controller_law": controllers.DESCRIPTIONS[controller],
        "gravity_compensation": controller != "pd",
        "static_offset": controllers.static_offset(controller, q_start, kp, pm, pt),
        "gains": {"Kp": kp, "Kv": kv, "bandwidth": bandwidth, "damping": damping},
        "payload": payload,
        "q_desired": q_ref,
        "qd_desired": qd_ref,
        "tracking_error": error,
        "tracking_error_max": np.max(np.abs(error), axis=0),
        "tracking_error_rms": np.sqrt(np.mean(error**2, axis=0)),
        "tracking_error_E_max": _position_error(q_ref, run.q, true),
    }
    return _finish(
        run,
        true,
        extra,
        lambda r: _explain_instability(r, options.step, longest, rates, bandwidth, damping),
    )


def _position_error(q_ref: FloatArray, q: FloatArray, params: Mapping[str, float]) -> float:
    """The largest distance (m) between E on the reference and E on the run: the tracking
    error of all joints in one unit."""
    if len(q) == 0:
        return 0.0
    zeros = np.zeros_like(q)
    want = evaluate_batch(q_ref, zeros, zeros, params)["A04"][:, :3, 3]
    got = evaluate_batch(q, zeros, zeros, params)["A04"][:, :3, 3]
    return float(np.max(np.linalg.norm(want - got, axis=1)))


def _explain_instability(
    run: Run,
    step: float,
    longest: float,
    rates: list[complex],
    bandwidth: float,
    damping: float,
) -> None:
    """Say what to change when the step is beyond RK4's stability for this loop."""
    report = run.report
    h = report.step or step
    if h <= longest:
        return
    fastest = abs(dominant(rates))
    advice = (
        f"a step of {h * 1000:.3g} ms is too long for {bandwidth:g} Hz of bandwidth with "
        f"ζ = {damping:g}: the fastest mode of the loop, {fastest:.0f} s⁻¹, needs a step of "
        f"at most {longest * 1000:.3g} ms for RK4: take a shorter step, or a lower bandwidth "
        "or damping"
    )
    if report.stopped is not None and report.stopped["reason"] == "diverged":
        report.stopped = {"reason": "diverged", "message": advice}
    else:  # not diverged yet: the run is told, not cut
        report.warning = advice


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
        raise FieldError(name, f"{name}: expected 3 numbers (x, y, z in R0)") from None
    if not all(math.isfinite(x) for x in out):
        raise FieldError(name, f"{name}: every entry must be finite")
    return out
