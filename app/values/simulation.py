"""Simulation values: one request of ``POST /api/simulate`` → plain JSON data (SI).

A pure function like :mod:`app.values.panels`: the API, the CLI and the GUI's "Simulation"
tab all call :func:`simulate`. The numbers come from :mod:`models.simulation.scenarios`.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from app.requests import MAX_STEPS, SimulateRequest
from models.simulation import scenarios
from models.simulation.integrators import DEFAULT_STEP

#: Duration (s) when the request gives none (control: one cycle).
DEFAULT_DURATION = 2.0


def _plain(value: Any) -> Any:
    """numpy arrays and scalars → lists and floats, recursively."""
    if isinstance(value, np.ndarray):
        return value.tolist()
    if isinstance(value, np.generic):
        return value.item()
    if isinstance(value, dict):
        return {k: _plain(v) for k, v in value.items()}
    if isinstance(value, list | tuple):
        return [_plain(v) for v in value]
    return value


def _check_steps(step: float, duration: float, fixed: bool) -> None:
    if fixed and duration / step > MAX_STEPS:
        raise ValueError(
            f"step: duration / step = {duration / step:.0f} steps, at most "
            f"{MAX_STEPS:,}: take a longer step or a shorter duration"
        )


def simulate(request: SimulateRequest) -> dict[str, Any]:
    """Run the request's scenario; every array as nested lists, SI units.

    Raises ``ValueError`` whose message starts with the field it is about."""
    params = request.params.overrides() if request.params else None
    duration = request.duration if request.duration is not None else DEFAULT_DURATION
    method = request.method
    common: dict[str, Any] = {"samples": request.samples, "params": params}
    scenario = request.scenario
    step = request.step or DEFAULT_STEP
    if scenario in ("free", "torque"):
        method = method or "DOP853"
        _check_steps(step, duration, method == "rk4")
        integration: dict[str, Any] = {
            "method": method,
            "rtol": request.rtol,
            "atol": request.atol,
            "step": step,
            "stops": request.stops,
        }
        if scenario == "free":
            out = scenarios.free(request.q0, request.qd0, duration, **common, **integration)
        else:
            t = request.torque or _default("torque")
            out = scenarios.torque(
                request.q0,
                request.qd0,
                duration,
                joint=t.joint,
                profile=t.profile,
                amplitude=t.amplitude,
                start=t.start,
                width=t.width,
                **common,
                **integration,
            )
    elif scenario == "control":
        if method not in (None, "rk4"):
            raise ValueError(
                "method: the control scenario runs its controller at a fixed step (rk4)"
            )
        c = request.control or _default("control")
        _check_steps(step, request.duration or 1.0, True)
        out = scenarios.control(
            request.duration,
            controller=c.controller,
            bandwidth=c.bandwidth,
            damping=c.damping,
            payload=c.payload,
            step=step,
            stops=request.stops,
            **common,
        )
    elif scenario == "statics":
        st = request.statics or _default("statics")
        out = scenarios.statics(request.q0, st.force, st.moment, params=params)
    else:
        if method not in (None, "rk4"):
            raise ValueError("method: resolved rate integrates q̇ = J⁻¹ V at a fixed step (rk4)")
        _check_steps(step, duration, True)
        rr = request.resolved_rate or _default("resolved_rate")
        out = scenarios.resolved_rate(request.q0, rr.velocity, duration, step=step, **common)
    result = _plain(out)
    result["scenario"] = scenario
    result["units"] = UNITS
    return result


def _default(name: str) -> Any:
    from app import requests as s

    return {
        "torque": s.TorqueInput,
        "control": s.ControlInput,
        "statics": s.StaticsInput,
        "resolved_rate": s.ResolvedRateInput,
    }[name]()


#: The unit of each field of the result.
UNITS: dict[str, str] = {
    "t": "s",
    "q": "rad, rad, m, rad",
    "qd": "rad/s, rad/s, m/s, rad/s",
    "qdd": "rad/s², rad/s², m/s², rad/s²",
    "tau": "N·m, N·m, N, N·m",
    "tau_stop": "N·m, N·m, N, N·m (the stops' reaction)",
    "tau_terms": "N·m, N·m, N, N·m",
    "T": "J",
    "V": "J",
    "work": "J (∫ τ·q̇ dt)",
    "energy_lost": "J (at the stops, cumulated)",
    "tracking_error": "rad, rad, m, rad (desired − actual)",
    "v_achieved": "m/s, m/s, m/s, rad/s",
    "tau_F": "N·m, N·m, N, N·m",
}
