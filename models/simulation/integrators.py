"""Integrating the dynamic model, with the i600's joint ranges as hard stops.

The state is ``y = (q, q̇, W)`` with ``W = ∫ τ·q̇ dt`` the work of the applied efforts
(so that the energy balance ``ΔT + ΔV = W − E_lost`` can be checked to the
integrator's own accuracy, without a quadrature of sampled data).

Two integrators, both reporting what they did (:class:`IntegrationReport`):

* ``"DOP853"`` (default) or ``"RK45"``: scipy's adaptive solvers with relative and
  absolute tolerances, driven step by step here so that each step is counted against the
  budget; each stop contact is located by a root of the stop functions on the step's
  dense output; the samples come from that dense output at a regular grid;
* ``"rk4"``: the classical fixed-step Runge–Kutta of order 4 (:mod:`models.simulation.rk4`),
  for controllers run at a fixed rate (the step of a 1 kHz controller). Its error is
  estimated by reruns (:mod:`models.simulation.error_estimate`).

Every run is bounded (:mod:`models.simulation.budget`): past its CPU budget, when its
``should_stop`` hook says so, or when the state diverges (not finite, or overflowing),
it ends with ``completed = False``, the time it reached and the reason, and returns the
samples it has. The robot with its stops and the sample recorder are in
:mod:`models.simulation.plant`, the contact model in :mod:`models.simulation.contact`.
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, replace

import numpy as np

from models.simulation.adaptive import adaptive
from models.simulation.budget import Budget, Stopped
from models.simulation.error_estimate import estimate_error_of
from models.simulation.fixed_step import rk4
from models.simulation.inputs import FieldError
from models.simulation.plant import Contact, IntegrationReport, Run, TorqueLaw

METHODS: tuple[str, ...] = ("DOP853", "RK45", "rk4")
#: Default tolerances of the adaptive methods (relative and absolute, SI).
DEFAULT_RTOL = 1e-10
DEFAULT_ATOL = 1e-10
#: Default step of the fixed-step method (s): a 1 kHz controller.
DEFAULT_STEP = 1e-3


@dataclass(frozen=True)
class Options:
    """How to integrate a scenario: its output samples, the model's parameters, the
    method and its settings, the stops, and the work allowed.

    Parameters
    ----------
    samples : output samples on a regular grid (default: 200 per second, 2 to 2,001).
    params : overrides of the model's parameters (SI).
    method : ``"DOP853"``, ``"RK45"`` or ``"rk4"`` (the control and resolved-rate
        scenarios always run rk4).
    rtol, atol : tolerances of the adaptive methods.
    step : the fixed step of rk4 (s).
    stops : the joint ranges are rigid stops.
    estimate_error : rk4: rerun to estimate the error (:func:`estimate_error_of`).
    budget : the work allowed (2 s of CPU by default, made when the run starts).
    """

    samples: int | None = None
    params: Mapping[str, float] | None = None
    method: str = "DOP853"
    rtol: float = DEFAULT_RTOL
    atol: float = DEFAULT_ATOL
    step: float = DEFAULT_STEP
    stops: bool = True
    estimate_error: bool = True
    budget: Budget | None = None

    def sample_count(self, duration: float) -> int:
        """The samples asked for, or 200 per second of motion (2 to 2,001)."""
        if self.samples is None:
            return max(2, min(2001, round(duration * 200) + 1))
        return self.samples

    def with_budget(self) -> Options:
        """These options, with a fresh default budget when none is given."""
        return self if self.budget is not None else replace(self, budget=Budget())


def integrate(
    torque: TorqueLaw,
    q0: Sequence[float],
    qd0: Sequence[float],
    duration: float,
    params: tuple[float, ...],
    options: Options,
    breakpoints: Sequence[float] = (),
    stable_step: float | None = None,
) -> Run:
    """Integrate from (q0, q̇0) for ``duration`` s under ``torque``, with the model's
    parameter values ``params`` (in :data:`models.derivation.robot.PARAMETERS` order).

    Parameters
    ----------
    options : the samples, method, stops and budget (:class:`Options`).
    breakpoints : times where the torque jumps (a step's start): the adaptive methods
        restart there.
    stable_step : rk4 only: the longest stable step, when known in advance (a
        controller's closed loop); reruns beyond it are not tried.

    Returns
    -------
    Run
        whose ``report.completed`` is False, with the reason, when the budget ran out,
        the hook asked to stop or the state diverged; the samples then end there.
    """
    method = options.method
    if method not in METHODS:
        raise FieldError("method", f"method: expected one of {', '.join(METHODS)}, got {method!r}")
    if not (math.isfinite(duration) and duration > 0):
        raise FieldError("duration", f"duration: expected a positive time (s), got {duration!r}")
    samples = options.sample_count(duration)
    if samples < 2:
        raise FieldError("samples", f"samples: at least 2, got {samples}")
    budget = options.with_budget().budget
    assert budget is not None
    grid = np.linspace(0.0, duration, samples)
    stops = options.stops
    # A diverging state overflows on the way: each integrator catches it as non-finite and
    # answers "diverged", so numpy's warnings would only fill a server's log.
    with np.errstate(all="ignore"):
        if method == "rk4":
            start = budget.spent()
            run = rk4(torque, q0, qd0, grid, params, options.step, stops, budget)
            run.report.stable_step = stable_step
            if options.estimate_error:
                estimate_error_of(run, torque, q0, qd0, grid, params, stops, budget, start)
            return run
        return adaptive(
            torque,
            q0,
            qd0,
            grid,
            params,
            method,
            options.rtol,
            options.atol,
            stops,
            breakpoints,
            budget,
        )


__all__ = [
    "DEFAULT_ATOL",
    "DEFAULT_RTOL",
    "DEFAULT_STEP",
    "METHODS",
    "Budget",
    "Contact",
    "IntegrationReport",
    "Options",
    "Run",
    "Stopped",
    "integrate",
]
