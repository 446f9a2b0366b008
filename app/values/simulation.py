"""Simulation values: one request of ``POST /api/simulate`` → plain JSON data (SI).

A pure function like :mod:`app.values.panels`: the API, the CLI and the GUI's "Simulation"
tab all call :func:`simulate`. The numbers come from :mod:`models.simulation.scenarios`.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from typing import Any

import numpy as np

from app.requests import MAX_STEPS, SimulateRequest
from models.simulation import scenarios
from models.simulation.budget import DEFAULT_CPU_SECONDS, DEFAULT_WALL_SECONDS, Budget
from models.simulation.inputs import CONTROL, DEFAULT_DURATION, RESOLVED_RATE, STATICS, TORQUE
from models.simulation.inputs import FieldError as FieldError
from models.simulation.integrators import DEFAULT_STEP, Options


def _plain(value: Any) -> Any:
    """numpy arrays and scalars → lists and floats, recursively; inf and NaN → None."""
    if isinstance(value, np.ndarray):
        if value.dtype.kind == "f" and not np.all(np.isfinite(value)):
            # A diverged run's last samples: null in JSON, which has no inf or NaN.
            return [_plain(v) for v in value.tolist()] if value.ndim else None
        return value.tolist()
    if isinstance(value, np.generic):
        value = value.item()
    if isinstance(value, float) and not math.isfinite(value):
        return None
    if isinstance(value, dict):
        return {k: _plain(v) for k, v in value.items()}
    if isinstance(value, list | tuple):
        return [_plain(v) for v in value]
    return value


def _check_steps(step: float, duration: float, fixed: bool) -> None:
    if fixed and duration / step > MAX_STEPS:
        raise FieldError(
            "step",
            f"step: duration / step = {duration / step:.0f} steps, at most "
            f"{MAX_STEPS:,}: take a longer step or a shorter duration",
        )


def simulate(
    request: SimulateRequest,
    should_stop: Callable[[], bool] | None = None,
    cpu_seconds: float = DEFAULT_CPU_SECONDS,
    wall_seconds: float | None = DEFAULT_WALL_SECONDS,
) -> dict[str, Any]:
    """Run the request's scenario; every array as nested lists, SI units.

    Parameters
    ----------
    should_stop : checked while the run goes on; ``True`` ends it (``completed: false``,
        reason ``"cancelled"``): a server passes a flag it sets when the client leaves.
    cpu_seconds, wall_seconds : the run's budget of CPU time and its wall-clock limit
        (:mod:`models.simulation.budget`).

    Raises
    ------
    FieldError
        (a ``ValueError``) naming the field it is about (``.field``).
    """
    budget = Budget(cpu_seconds, should_stop=should_stop, wall_seconds=wall_seconds)
    params = request.params.overrides() if request.params else None
    duration = request.duration if request.duration is not None else DEFAULT_DURATION
    method = request.method
    scenario = request.scenario
    step = request.step or DEFAULT_STEP
    options = Options(
        samples=request.samples,
        params=params,
        method=method or "DOP853",
        rtol=request.rtol,
        atol=request.atol,
        step=step,
        stops=request.stops,
        budget=budget,
    )
    if scenario in ("free", "torque"):
        _check_steps(step, duration, options.method == "rk4")
        if scenario == "free":
            out = scenarios.free(request.q0, request.qd0, duration, options)
        else:
            t = request.torque or TORQUE
            out = scenarios.torque(
                request.q0,
                request.qd0,
                duration,
                joint=t.joint,
                profile=t.profile,
                amplitude=t.amplitude,
                start=t.start,
                width=t.width,
                options=options,
            )
    elif scenario == "control":
        if method not in (None, "rk4"):
            raise FieldError(
                "method", "method: the control scenario runs its controller at a fixed step (rk4)"
            )
        c = request.control or CONTROL
        _check_steps(step, request.duration or 1.0, True)
        out = scenarios.control(
            request.duration,
            controller=c.controller,
            bandwidth=c.bandwidth,
            damping=c.damping,
            payload=c.payload,
            options=options,
        )
    elif scenario == "statics":
        st = request.statics or STATICS
        out = scenarios.statics(request.q0, st.force, st.moment, params=params)
    else:
        if method not in (None, "rk4"):
            raise FieldError(
                "method", "method: resolved rate integrates its joint rates at a fixed step (rk4)"
            )
        _check_steps(step, duration, True)
        rr = request.resolved_rate or RESOLVED_RATE
        out = scenarios.resolved_rate(
            request.q0,
            rr.velocity,
            duration,
            samples=request.samples,
            params=params,
            step=step,
            budget=budget,
        )
    result = _plain(out)
    result["scenario"] = scenario
    result["units"] = UNITS
    result["budget"] = {
        "cpu_seconds": cpu_seconds,
        "wall_seconds": wall_seconds,
        "spent": round(budget.spent(), 3),
    }
    return result


#: The unit of each field of the result.
UNITS: dict[str, str] = {
    "t": "s",
    "q": "rad, rad, m, rad",
    "qd": "rad/s, rad/s, m/s, rad/s",
    "qdd": "rad/s², rad/s², m/s², rad/s²",
    "tau": "N·m, N·m, N, N·m",
    "tau_stop": "N·m, N·m, N, N·m (the stops' reaction λ: terms = tau + tau_stop)",
    "static_offset": "rad, rad, m, rad (the error at rest against gravity)",
    "tracking_error_E_max": "m",
    "damping": "m (λ of the damped least squares)",
    "tau_terms": "N·m, N·m, N, N·m",
    "T": "J",
    "V": "J",
    "work": "J (∫ τ·q̇ dt)",
    "energy_lost": "J (at the stops, cumulated)",
    "tracking_error": "rad, rad, m, rad (desired − actual)",
    "v_achieved": "m/s, m/s, m/s, rad/s",
    "tau_F": "N·m, N·m, N, N·m",
}
