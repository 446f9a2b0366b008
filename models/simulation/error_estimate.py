"""The error of a fixed-step run, estimated by reruns at other steps."""

from __future__ import annotations

import math
from collections.abc import Sequence

import numpy as np
import numpy.typing as npt

from models.simulation.budget import Budget, Stopped
from models.simulation.fixed_step import rk4
from models.simulation.plant import Run, TorqueLaw

FloatArray = npt.NDArray[np.float64]

#: The observed order is trusted from this up (below: the runs do not converge).
MIN_OBSERVED_ORDER = 0.5
#: RK4's order: an observed order above it is rounding, not accuracy.
RK4_ORDER = 4.0


def estimate_error_of(
    run: Run,
    torque: TorqueLaw,
    q0: Sequence[float],
    qd0: Sequence[float],
    grid: FloatArray,
    params: tuple[float, ...],
    stops: bool,
    budget: Budget,
    started: float,
) -> None:
    """Fill ``run.report.error_estimate`` and say how it was obtained (``error_method``).

    * Reruns at 2h and 4h (cost: 0.75 of the run): the observed order
      ``p = log₂(|y_2h − y_4h| / |y_h − y_2h|)`` and the error of y_h,
      ``|y_h − y_2h| / (2^p − 1)`` (p at most 4, RK4's order). The control runs converge at
      about first order (the reference's jerk jumps), which a fixed 4 would miss.
    * When 2h is beyond the stable step, or diverges: a rerun at h/2 (cost: 2× the run),
      reported as ``|y_h − y_h/2|`` as it is.
    * Otherwise, or past the budget, or when the run itself did not complete: none, with
      the reason.
    """
    report = run.report
    h = report.step
    assert h is not None  # a fixed-step run reports its step
    if not report.completed:
        report.error_method = "unavailable: the run did not complete"
        return
    cost = budget.spent() - started
    limit = report.stable_step if report.stable_step is not None else math.inf
    fine = run.state()

    def rerun(step: float, factor: float) -> FloatArray | None:
        if budget.left() < factor * cost:
            return None
        try:
            other = rk4(torque, q0, qd0, grid, params, step, stops, budget)
        except Stopped:
            return None
        if not other.report.completed or len(other.t) != len(run.t):
            return None
        return other.state()

    diverged = "unavailable: the rerun at {} ms diverged or would exceed the budget"
    if 2 * h <= limit:
        coarse = rerun(2 * h, 0.5)
        if coarse is not None:
            d1 = float(np.max(np.abs(fine - coarse)))
            coarser = rerun(4 * h, 0.25) if 4 * h <= limit else None
            if coarser is not None:
                d2 = float(np.max(np.abs(coarse - coarser)))
                if d1 > 0 and d2 > 0 and math.log2(d2 / d1) >= MIN_OBSERVED_ORDER:
                    order = math.log2(d2 / d1)
                    report.error_order = order
                    report.error_estimate = d1 / (2 ** min(order, RK4_ORDER) - 1)
                    report.error_method = (
                        f"|y_h − y_2h| / (2^p − 1), p = {order:.2f} observed at h, 2h, 4h"
                    )
                    return
                if d1 == 0:
                    report.error_estimate = 0.0
                    report.error_method = "|y_h − y_2h| = 0"
                    return
            report.error_estimate = d1
            report.error_method = (
                "|y_h − y_2h| as it is (4h unstable, not converging or over budget)"
            )
            return
    finer = rerun(h / 2, 2.0)
    if finer is not None:
        report.error_estimate = float(np.max(np.abs(fine - finer)))
        report.error_method = "|y_h − y_h/2| as it is (2h is beyond RK4's stable step)"
        return
    report.error_method = diverged.format(f"{2 * h * 1000:g} and {h / 2 * 1000:g}")
