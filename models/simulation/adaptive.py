"""The adaptive integration: scipy's DOP853 or RK45, driven step by step here so that each
step counts against the budget. Each stop contact is located by a root of the stop
functions on the step's dense output, and the samples come from that dense output.
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

import numpy as np
import numpy.typing as npt

from models.simulation.budget import Budget, Stopped
from models.simulation.plant import (
    MAX_CONTACTS,
    IntegrationReport,
    Plant,
    Recorder,
    Run,
    TorqueLaw,
    start,
    stopped,
)
from models.simulation.rk4 import TIME_TOLERANCE

FloatArray = npt.NDArray[np.float64]

#: Tolerance of the event's root, as scipy's own event location (4 ulp).
_ROOT_TOL = 4 * float(np.finfo(float).eps)


def adaptive(
    torque: TorqueLaw,
    q0: Sequence[float],
    qd0: Sequence[float],
    grid: FloatArray,
    params: tuple[float, ...],
    method: str,
    rtol: float,
    atol: float,
    stops: bool,
    breakpoints: Sequence[float],
    budget: Budget,
) -> Run:
    from scipy.integrate import DOP853, RK45

    solver_class = DOP853 if method == "DOP853" else RK45
    plant = Plant(torque, params, stops, budget)
    report = IntegrationReport(method=method, rtol=rtol, atol=atol, stops=stops)
    recorder = Recorder(grid)
    y, lost_total = start(plant, q0, qd0, report)
    duration = float(grid[-1])
    recorder.record(y[None, :], plant.locked, lost_total)
    cuts = sorted(b for b in breakpoints if 0 < b < duration)
    t = 0.0
    try:
        while t < duration - TIME_TOLERANCE:
            end = next((b for b in cuts if b > t + TIME_TOLERANCE), duration)
            t, y, lost_now = _segment(
                solver_class, plant, report, recorder, t, y, end, rtol, atol, lost_total
            )
            lost_total += lost_now
            if len(report.contacts) >= MAX_CONTACTS:
                plant.stops = False
        report.t_reached = duration
    except Stopped as exc:
        stopped(report, exc, max(t, plant.reached))
    return recorder.run(plant, report)


def _segment(
    solver_class: Any,
    plant: Plant,
    report: IntegrationReport,
    recorder: Recorder,
    t: float,
    y: FloatArray,
    end: float,
    rtol: float,
    atol: float,
    lost: float,
) -> tuple[float, FloatArray, float]:
    """Step from (t, y) to ``end`` or to the first stop event; returns (t, y, energy lost)."""
    from scipy.optimize import brentq

    solver = solver_class(plant.rhs, t, y, end, rtol=rtol, atol=atol)
    events = plant.stops
    g_old = plant.stop_values(t, y) if events else []
    while solver.status == "running":
        plant.reached = float(solver.t)
        message = solver.step()
        if solver.status == "failed":
            raise Stopped("diverged", f"the integrator failed at t = {solver.t:.4g} s: {message}")
        t_old, t_new = float(solver.t_old), float(solver.t)
        dense = None
        root, triggered = t_new, []
        if events:
            g_new = plant.stop_values(t_new, solver.y)
            crossed = [j for j in range(4) if g_old[j] >= 0 >= g_new[j] and g_old[j] != g_new[j]]
            if crossed:
                dense = solver.dense_output()
                times = {}
                for j in crossed:

                    def value(s: float, j: int = j, dense: Any = dense) -> float:
                        return plant.stop_values(s, dense(s))[j]

                    try:
                        times[j] = brentq(value, t_old, t_new, xtol=_ROOT_TOL, rtol=_ROOT_TOL)
                    except ValueError:  # rounding at an end of the step: the step's end
                        times[j] = t_new
                root = min(times.values())
                triggered = [j for j, s in times.items() if s <= root + TIME_TOLERANCE]
            g_old = g_new
        pending = recorder.pending(root)
        if len(pending):
            dense = dense or solver.dense_output()
            recorder.record(np.atleast_2d(dense(pending).T), plant.locked, lost)
        if triggered:
            state = np.asarray(dense(root), dtype=float) if dense is not None else solver.y
            held = [j for j in triggered if j in plant.locked]
            free = [j for j in triggered if j not in plant.locked]
            new, lost_now = plant.handle(root, state, report, held, free)
            return root, new, lost_now
    return float(solver.t), np.asarray(solver.y, dtype=float), 0.0
