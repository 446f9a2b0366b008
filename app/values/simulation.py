"""Simulation values: one request of ``POST /api/simulate`` → plain JSON data (SI).

A pure function like :mod:`app.values.panels`: the API, the CLI and the GUI's "Simulation"
tab all call :func:`simulate`. The numbers come from :mod:`models.simulation.scenarios`.
"""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Callable
from typing import Any, TypeVar

import numpy as np
from pydantic import BaseModel

from app.requests import MAX_STEPS, SimulateRequest
from models.simulation import scenarios
from models.simulation.budget import DEFAULT_CPU_SECONDS, DEFAULT_WALL_SECONDS, Budget
from models.simulation.inputs import (
    CONTROL,
    DEFAULT_DURATION,
    RESOLVED_RATE,
    STATICS,
    TORQUE,
    ControlDefaults,
    TorqueDefaults,
)
from models.simulation.inputs import FieldError as FieldError
from models.simulation.integrators import DEFAULT_STEP, Options

_Settings = TypeVar("_Settings", TorqueDefaults, ControlDefaults)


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


def _duration(request: SimulateRequest) -> float:
    """The simulated time (s) the request asks, or the default."""
    return request.duration if request.duration is not None else DEFAULT_DURATION


def _given(given: BaseModel | None, defaults: _Settings) -> _Settings:
    """A scenario's settings: ``defaults`` (a dataclass of :mod:`models.simulation.inputs`)
    with the fields the request gives (its model has the dataclass's fields, by name)."""
    return defaults if given is None else dataclasses.replace(defaults, **given.model_dump())


def _fixed_step_only(request: SimulateRequest, why: str) -> None:
    """A scenario that runs at a fixed step takes no other method than rk4."""
    if request.method not in (None, "rk4"):
        raise FieldError("method", f"method: {why} at a fixed step (rk4)")


def _free(request: SimulateRequest, options: Options) -> dict[str, Any]:
    """No effort: the arm falls and swings from ``q0``, ``qd0``."""
    _check_steps(options.step, _duration(request), options.method == "rk4")
    return scenarios.free(request.q0, request.qd0, _duration(request), options)


def _torque(request: SimulateRequest, options: Options) -> dict[str, Any]:
    """A step or pulse of effort on one joint (``request.torque``)."""
    _check_steps(options.step, _duration(request), options.method == "rk4")
    effort = _given(request.torque, TORQUE)
    return scenarios.torque(request.q0, request.qd0, _duration(request), effort, options)


def _control(request: SimulateRequest, options: Options) -> dict[str, Any]:
    """The cycle tracked by a controller (``request.control``), at a fixed step."""
    _fixed_step_only(request, "the control scenario runs its controller")
    _check_steps(options.step, request.duration or 1.0, True)
    return scenarios.control(request.duration, _given(request.control, CONTROL), options)


def _statics(request: SimulateRequest, options: Options) -> dict[str, Any]:
    """The torques that hold ``q0`` against gravity and a wrench (``request.statics``)."""
    st = request.statics or STATICS
    return scenarios.statics(request.q0, st.force, st.moment, params=options.params)


def _resolved_rate(request: SimulateRequest, options: Options) -> dict[str, Any]:
    """E driven at a velocity command (``request.resolved_rate``), at a fixed step."""
    _fixed_step_only(request, "resolved rate integrates its joint rates")
    _check_steps(options.step, _duration(request), True)
    rr = request.resolved_rate or RESOLVED_RATE
    return scenarios.resolved_rate(
        request.q0,
        rr.velocity,
        _duration(request),
        samples=request.samples,
        params=options.params,
        step=options.step,
        budget=options.budget,
    )


#: How each scenario of a request is run (its fields, checked, to the model's function).
_RUNS: dict[str, Callable[[SimulateRequest, Options], dict[str, Any]]] = {
    "free": _free,
    "torque": _torque,
    "control": _control,
    "statics": _statics,
    "resolved_rate": _resolved_rate,
}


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
    options = Options(
        samples=request.samples,
        params=request.params.overrides() if request.params else None,
        method=request.method or "DOP853",
        rtol=request.rtol,
        atol=request.atol,
        step=request.step or DEFAULT_STEP,
        stops=request.stops,
        budget=budget,
    )
    out = _RUNS[request.scenario](request, options)
    result = _plain(out)
    result["scenario"] = request.scenario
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
