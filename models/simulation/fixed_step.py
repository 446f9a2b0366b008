"""The fixed-step integration: the classical RK4 (:mod:`models.simulation.rk4`) at a
controller's rate. A step in which a joint reaches its stop is cut at the contact (Newton on
the stop distance), the contact handled there, and the step finished.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Sequence

import numpy as np
import numpy.typing as npt

from models.simulation import contact
from models.simulation.budget import Budget, Stopped
from models.simulation.plant import (
    IntegrationReport,
    Plant,
    Recorder,
    Run,
    TorqueLaw,
    diverged,
    start,
    stopped,
)
from models.simulation.rk4 import TIME_TOLERANCE, rk4_step, step_count

FloatArray = npt.NDArray[np.float64]


def rk4(
    torque: TorqueLaw,
    q0: Sequence[float],
    qd0: Sequence[float],
    grid: FloatArray,
    params: tuple[float, ...],
    step: float,
    stops: bool,
    budget: Budget,
) -> Run:
    plant = Plant(torque, params, stops, budget)
    report = IntegrationReport(method="rk4", step=step, stops=stops)
    recorder = Recorder(grid)
    y, lost_total = start(plant, q0, qd0, report)
    duration = float(grid[-1])
    n_steps, h = step_count(duration, step)
    report.step = h
    recorder.record(y[None, :], plant.locked, lost_total)
    f = plant.rhs
    yl = y.tolist()
    t = 0.0
    try:
        for i in range(n_steps):
            t = i * h
            t_next = (i + 1) * h
            y_next = rk4_step(f, t, yl, h)
            if stops and _crosses(plant, y_next):
                y_next, lost_now = _contact_step(plant, report, f, t, yl, y_next, h)
                lost_total += lost_now
            elif plant.locked:
                arr, _ = plant.handle(t_next, np.array(y_next), report)  # releases only
                y_next = arr.tolist()
            if not math.isfinite(math.fsum(y_next)):
                raise diverged(t_next)
            # Samples inside (t, t_next]: the grid is finer or coarser than the step.
            pending = recorder.pending(t_next)
            if len(pending):
                states = [
                    y_next if s >= t_next - TIME_TOLERANCE else rk4_step(f, t, yl, s - t)
                    for s in pending.tolist()
                ]
                recorder.record(np.array(states), plant.locked, lost_total)
            yl = y_next
        report.t_reached = duration
    except Stopped as exc:
        stopped(report, exc, t)
    return recorder.run(plant, report)


def _contact_step(
    plant: Plant,
    report: IntegrationReport,
    f: Callable[[float, Sequence[float]], list[float]],
    t: float,
    yl: list[float],
    y_next: list[float],
    h: float,
) -> tuple[list[float], float]:
    """A step in which a joint reaches its stop: find the contact inside the step (Newton
    on the stop distance), handle it there, finish the step."""
    joint, frac = _contact_fraction(plant, yl, y_next)
    part = rk4_step(f, t, yl, frac * h)
    for _ in range(3):
        low, high = contact.LOWER[joint], contact.UPPER[joint]
        bound = low if y_next[joint] < low else high
        speed = part[4 + joint]
        if speed == 0:
            break
        frac = min(1.0, max(0.0, frac - (part[joint] - bound) / (speed * h)))
        part = rk4_step(f, t, yl, frac * h)
    arr, lost = plant.handle(t + frac * h, np.array(part), report, arrived=[joint])
    out = rk4_step(f, t + frac * h, arr.tolist(), (1 - frac) * h)
    if _crosses(plant, out):  # a second joint in the same step: clamp it there
        arr, more = plant.handle(t + h, np.array(out), report)
        lost += more
        out = arr.tolist()
    return out, lost


def _crosses(plant: Plant, y: Sequence[float]) -> bool:
    return any(
        j not in plant.locked and not contact.LOWER[j] <= y[j] <= contact.UPPER[j] for j in range(4)
    )


def _contact_fraction(plant: Plant, y0: Sequence[float], y1: Sequence[float]) -> tuple[int, float]:
    """The free joint that reaches its stop first in the step, and when (linear guess)."""
    best, first = 1.0, 0
    for j in range(4):
        if j in plant.locked:
            continue
        for bound in (contact.LOWER[j], contact.UPPER[j]):
            a, b = y0[j] - bound, y1[j] - bound
            if (a * b < 0 or (b == 0 and a != 0)) and a / (a - b) <= best:
                best, first = a / (a - b), j
    return first, max(0.0, min(1.0, best))
