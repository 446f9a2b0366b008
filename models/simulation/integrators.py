"""Integrating the dynamic model, with the i600's joint ranges as hard stops.

The state is ``y = (q, q̇, W)`` with ``W = ∫ τ·q̇ dt`` the work of the applied efforts
(so that the energy balance ``ΔT + ΔV = W − E_lost`` can be checked to the
integrator's own accuracy, without a quadrature of sampled data).

Two integrators, both reporting what they did (:class:`IntegrationReport`):

* ``"DOP853"`` (default) or ``"RK45"``: scipy's adaptive ``solve_ivp`` with relative and
  absolute tolerances, each stop contact found by an event; the samples come from the
  solver's dense output at a regular grid;
* ``"rk4"``: the classical fixed-step Runge–Kutta of order 4, for controllers run at a
  fixed rate (the step of a 1 kHz controller); its error is estimated by running the
  same motion at twice the step (Richardson: ``|y_h − y_2h| / 15``).

**Stops** (model of the contact): each joint's range (:data:`models.derivation.robot.JOINTS`) is
a rigid stop. Reaching it is a perfectly plastic impact (:func:`models.numeric.dynamics.
inelastic_impact`): an impulse along that joint alone stops it, the other joints
keep the momentum the coupling leaves them, and the kinetic energy this destroys is
reported (``energy_lost``, each contact in ``contacts``). The joint then stays at its
stop, held by the stop's reaction λ, until λ would have to pull, when it is released.
"""

from __future__ import annotations

import itertools
import math
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field
from typing import Any

import numpy as np
import numpy.typing as npt

from models.derivation.robot import JOINTS, LOWER, UPPER
from models.numeric import _generated_dynamics as gen
from models.numeric.dynamics import constrained_accelerations, inelastic_impact

FloatArray = npt.NDArray[np.float64]

#: ``torque(t, q, qd) -> τ`` (4 floats, SI).
TorqueLaw = Callable[[float, Sequence[float], Sequence[float]], Sequence[float]]

METHODS: tuple[str, ...] = ("DOP853", "RK45", "rk4")
#: Default tolerances of the adaptive methods (relative and absolute, SI).
DEFAULT_RTOL = 1e-10
DEFAULT_ATOL = 1e-10
#: Default step of the fixed-step method (s): a 1 kHz controller.
DEFAULT_STEP = 1e-3
#: Most stop contacts and releases in one run; beyond, the joints stay where they are.
MAX_CONTACTS = 200

#: How close to a stop (rad or m) a joint moving into it counts as touching it.
_CONTACT_TOLERANCE = 1e-9
#: Rounding allowed on a stop's push or a free joint's acceleration when sorting the stops.
_LCP_SLACK = 1e-9

_LOWER, _UPPER = LOWER, UPPER


@dataclass(frozen=True)
class Contact:
    """A joint reaching (or leaving) its stop."""

    t: float
    joint: str
    side: str  # "lower" or "upper"
    kind: str  # "impact" or "release"
    energy_lost: float  # J, 0 for a release


@dataclass
class IntegrationReport:
    """How a run was integrated, and how accurate it is."""

    method: str
    rtol: float | None = None
    atol: float | None = None
    step: float | None = None
    evaluations: int = 0
    error_estimate: float | None = None  # largest |Δy| (SI) of the Richardson estimate (rk4)
    stops: bool = True
    contacts: list[Contact] = field(default_factory=list)

    def as_dict(self) -> dict[str, Any]:
        return {
            "method": self.method,
            "rtol": self.rtol,
            "atol": self.atol,
            "step": self.step,
            "evaluations": self.evaluations,
            "error_estimate": self.error_estimate,
            "stops": self.stops,
            "contacts": [c.__dict__ for c in self.contacts],
        }


@dataclass
class Run:
    """Samples of an integrated motion on the regular grid ``t``."""

    t: FloatArray
    q: FloatArray
    qd: FloatArray
    qdd: FloatArray
    tau: FloatArray  # the applied efforts
    tau_stop: FloatArray  # the stops' reaction λ (zero where no joint is locked)
    work: FloatArray  # ∫ τ·q̇ dt of the applied efforts (J)
    energy_lost: FloatArray  # cumulated kinetic energy lost at the stops (J)
    report: IntegrationReport


class _Plant:
    """The robot with its stops: right-hand side, stop functions, impacts and releases."""

    def __init__(self, torque: TorqueLaw, params: tuple[float, ...], stops: bool) -> None:
        self.torque = torque
        self.p = params
        self.stops = stops
        self.locked: dict[int, str] = {}  # joint -> "lower" | "upper"
        self.evaluations = 0

    def accelerations(
        self, t: float, y: Sequence[float]
    ) -> tuple[tuple[float, ...], tuple[float, ...], tuple[float, ...]]:
        """(q̈, τ, λ) at (t, y) with the current locks."""
        q = y[0], y[1], y[2], y[3]
        qd = y[4], y[5], y[6], y[7]
        tau = tuple(self.torque(t, q, qd))
        self.evaluations += 1
        if not self.locked:
            return gen.forward(*q, *qd, *tau, *self.p), tau, (0.0, 0.0, 0.0, 0.0)
        if len(self.locked) == 1:
            # q̈ is affine in τ: q̈(τ + λ e_j) = a + λ c with c = q̈(τ + e_j) − a; the stop's
            # λ makes q̈_j = 0. Two calls of the generated solve, no matrix in Python.
            (j,) = self.locked
            a = gen.forward(*q, *qd, *tau, *self.p)
            pushed = list(tau)
            pushed[j] += 1.0
            c = [x - y for x, y in zip(gen.forward(*q, *qd, *pushed, *self.p), a, strict=True)]
            lam = -a[j] / c[j]
            qdd = [x + lam * y for x, y in zip(a, c, strict=True)]
            qdd[j] = 0.0
            reaction = [0.0, 0.0, 0.0, 0.0]
            reaction[j] = lam
            return tuple(qdd), tau, tuple(reaction)
        h, b = self._mass_and_bias(q, qd)
        accel, stop = constrained_accelerations(h, b, np.array(tau), self.locked)
        return tuple(accel.tolist()), tau, tuple(stop.tolist())

    def _mass_and_bias(self, q: Any, qd: Any) -> tuple[FloatArray, FloatArray]:
        flat = gen.mass_and_bias(*q, *qd, *self.p)
        return np.array(flat[:16]).reshape(4, 4), np.array(flat[16:])

    def rhs(self, t: float, y: Sequence[float]) -> list[float]:
        if isinstance(y, np.ndarray):  # from solve_ivp: numpy scalars are slow in the math
            y = y.tolist()
        qdd, tau, _ = self.accelerations(t, y)
        power = tau[0] * y[4] + tau[1] * y[5] + tau[2] * y[6] + tau[3] * y[7]
        return [y[4], y[5], y[6], y[7], *qdd, power]

    # ---- stops ----------------------------------------------------------------------------
    def stop_values(self, t: float, y: Sequence[float]) -> list[float]:
        """One value per joint, positive while nothing happens, crossing zero at an event:
        the distance to a stop for a free joint, the stop's push for a locked one."""
        if isinstance(y, np.ndarray):
            y = y.tolist()
        out = []
        reaction: tuple[float, ...] | None = None
        for j in range(4):
            side = self.locked.get(j)
            if side is None:
                out.append(min(y[j] - _LOWER[j], _UPPER[j] - y[j]))
            else:
                if reaction is None:
                    reaction = self.accelerations(t, y)[2]
                push = reaction[j] if side == "lower" else -reaction[j]
                out.append(push + _LCP_SLACK)
        return out

    def energy(self, q: Sequence[float], qd: FloatArray) -> float:
        h, _ = self._mass_and_bias(q, (0.0, 0.0, 0.0, 0.0))
        return 0.5 * float(qd @ h @ qd)

    def handle(
        self,
        t: float,
        y: FloatArray,
        report: IntegrationReport,
        triggered: Sequence[int] = (),
    ) -> tuple[FloatArray, float]:
        """Lock the joints at (or beyond) a stop that move into it, release those whose stop
        would pull; returns the new state and the kinetic energy lost. ``triggered`` are
        the joints whose event the adaptive solver located here."""
        if not self.stops or len(report.contacts) >= MAX_CONTACTS:
            return y, 0.0
        y = y.copy()
        q, qd = y[:4], y[4:8]
        hitting = {}
        released = {j: self.locked.pop(j) for j in triggered if j in self.locked}
        for j in range(4):
            if j in self.locked or j in released:
                continue
            near = _CONTACT_TOLERANCE if j not in triggered else math.inf
            nearer_lower = q[j] - _LOWER[j] < _UPPER[j] - q[j]
            if q[j] <= _LOWER[j] + near and qd[j] <= 0 and nearer_lower:
                hitting[j] = "lower"
            elif q[j] >= _UPPER[j] - near and qd[j] >= 0 and not nearer_lower:
                hitting[j] = "upper"
        lost = 0.0
        resting = {j for j in hitting if qd[j] == 0.0}  # at rest on a stop: no impact to report
        if hitting:
            for j, side in hitting.items():
                q[j] = _LOWER[j] if side == "lower" else _UPPER[j]
            self.locked.update(hitting)
            h, _ = self._mass_and_bias(q, qd)
            before = 0.5 * float(qd @ h @ qd)
            qd[:] = inelastic_impact(h, qd, self.locked)
            lost = before - 0.5 * float(qd @ h @ qd)
            share = lost / max(1, len(hitting) - len(resting))
            for j, side in hitting.items():
                if j not in resting:
                    report.contacts.append(Contact(float(t), JOINTS[j].name, side, "impact", share))
        before_locks = {**self.locked, **released}
        self.locked = self._consistent_locks(t, y, dict(self.locked), released)
        for j, side in before_locks.items():
            if j not in self.locked and j not in resting:
                report.contacts.append(Contact(float(t), JOINTS[j].name, side, "release", 0.0))
        return y, lost

    def _consistent_locks(
        self, t: float, y: FloatArray, held: dict[int, str], released: dict[int, str]
    ) -> dict[int, str]:
        """The joints the stops hold: each pushed (never pulled) by its stop, and each
        joint at a stop left free accelerating away from it. H being positive definite,
        exactly one such set exists (a linear complementarity problem); with at most four
        stops it is found by trying the subsets, largest first. ``released`` (a stop
        whose push just reached zero) are tried free first."""
        touching = {**held, **released}
        yl = y.tolist()

        def valid(locks: dict[int, str], slack: float) -> bool:
            self.locked = locks
            qdd, _, reaction = self.accelerations(t, yl)
            for j, side in touching.items():
                sign = 1.0 if side == "lower" else -1.0
                value = reaction[j] if j in locks else qdd[j]
                if sign * value < -slack:
                    return False
            return True

        if valid(dict(held), _LCP_SLACK):
            return dict(held)
        items = sorted(touching.items())
        for size in range(len(items) - 1, -1, -1):
            for subset in itertools.combinations(items, size):
                if valid(dict(subset), _LCP_SLACK):
                    return dict(subset)
        return {}

    def check_start(self, y: FloatArray) -> None:
        if not self.stops:
            return
        for j, joint in enumerate(JOINTS):
            if not _LOWER[j] - 1e-12 <= y[j] <= _UPPER[j] + 1e-12:
                raise ValueError(
                    f"q0: {joint.name} = {y[j]:g} {joint.unit} is beyond its stop "
                    f"[{joint.lower:g}, {joint.upper:g}] (or turn the stops off)"
                )


def integrate(
    torque: TorqueLaw,
    q0: Sequence[float],
    qd0: Sequence[float],
    duration: float,
    samples: int,
    params: tuple[float, ...],
    method: str = "DOP853",
    rtol: float = DEFAULT_RTOL,
    atol: float = DEFAULT_ATOL,
    step: float = DEFAULT_STEP,
    stops: bool = True,
    breakpoints: Sequence[float] = (),
    estimate_error: bool = True,
) -> Run:
    """Integrate from (q0, q̇0) for ``duration`` s under ``torque``; ``samples`` on a
    regular grid from 0 to ``duration``. ``breakpoints`` are times where the torque
    jumps (a step's start): the adaptive methods restart there."""
    if method not in METHODS:
        raise ValueError(f"method: expected one of {', '.join(METHODS)}, got {method!r}")
    if not (math.isfinite(duration) and duration > 0):
        raise ValueError(f"duration: expected a positive time (s), got {duration!r}")
    if samples < 2:
        raise ValueError(f"samples: at least 2, got {samples}")
    grid = np.linspace(0.0, duration, samples)
    if method == "rk4":
        run = _rk4(torque, q0, qd0, grid, params, step, stops)
        if estimate_error:
            coarse = _rk4(torque, q0, qd0, grid, params, 2 * step, stops)
            fine = np.concatenate([run.q, run.qd], axis=1)
            rough = np.concatenate([coarse.q, coarse.qd], axis=1)
            run.report.error_estimate = float(np.max(np.abs(fine - rough))) / 15.0
        return run
    return _adaptive(torque, q0, qd0, grid, params, method, rtol, atol, stops, breakpoints)


def _start(
    plant: _Plant, q0: Sequence[float], qd0: Sequence[float], report: IntegrationReport
) -> tuple[FloatArray, float]:
    y = np.array([*q0, *qd0, 0.0], dtype=float)
    plant.check_start(y)
    return plant.handle(0.0, y, report)


def _samples(
    plant: _Plant,
    grid: FloatArray,
    ys: FloatArray,
    locks: list[dict[int, str]],
    lost: FloatArray,
    report: IntegrationReport,
) -> Run:
    """q̈, τ and λ at each sample, with the locks that held there."""
    n = len(grid)
    qdd = np.empty((n, 4))
    tau = np.empty((n, 4))
    reaction = np.empty((n, 4))
    saved = plant.locked
    for k in range(n):  # the torque law is a Python callable: one call per sample
        plant.locked = locks[k]
        a, t, r = plant.accelerations(float(grid[k]), ys[k].tolist())
        qdd[k], tau[k], reaction[k] = a, t, r
    plant.locked = saved
    report.evaluations = plant.evaluations
    return Run(
        t=grid,
        q=ys[:, :4].copy(),
        qd=ys[:, 4:8].copy(),
        qdd=qdd,
        tau=tau,
        tau_stop=reaction,
        work=ys[:, 8].copy(),
        energy_lost=lost,
        report=report,
    )


def _adaptive(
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
) -> Run:
    from scipy.integrate import solve_ivp

    plant = _Plant(torque, params, stops)
    report = IntegrationReport(method=method, rtol=rtol, atol=atol, stops=stops)
    y, lost_total = _start(plant, q0, qd0, report)
    duration = float(grid[-1])
    n = len(grid)
    ys = np.empty((n, 9))
    locks: list[dict[int, str]] = [{}] * n
    lost = np.zeros(n)
    filled = 0
    t = 0.0
    if grid[0] <= t:
        ys[0], locks[0], lost[0] = y, dict(plant.locked), lost_total
        filled = 1
    cuts = sorted(b for b in breakpoints if 0 < b < duration)

    def make_event(j: int) -> Callable[[float, Any], float]:
        def event(t: float, yy: Any) -> float:
            return plant.stop_values(t, yy)[j]

        event.terminal = True  # type: ignore[attr-defined]
        event.direction = -1  # type: ignore[attr-defined]
        return event

    events = [make_event(j) for j in range(4)] if stops else None
    while t < duration and filled < n:
        end = next((b for b in cuts if b > t + 1e-12), duration)
        sol = solve_ivp(
            plant.rhs,
            (t, end),
            y,
            method=method,
            rtol=rtol,
            atol=atol,
            dense_output=True,
            events=events,
        )
        if sol.status < 0:
            raise ValueError(f"method: the integrator failed: {sol.message}")
        t_stop = float(sol.t[-1])
        last = n if t_stop >= duration else int(np.searchsorted(grid, t_stop, side="right"))
        if last > filled:
            ys[filled:last] = sol.sol(grid[filled:last]).T
            for k in range(filled, last):
                locks[k] = dict(plant.locked)
                lost[k] = lost_total
            filled = last
        y = sol.y[:, -1].copy()
        t = t_stop
        if sol.status == 1:  # an event: a stop reached, or a stop that would pull
            triggered = [j for j, times in enumerate(sol.t_events) if len(times)]
            y, lost_now = plant.handle(t, y, report, triggered)
            lost_total += lost_now
            if len(report.contacts) >= MAX_CONTACTS:
                plant.stops = False
                events = None
    return _samples(plant, grid, ys, locks, lost, report)


def _rk4(
    torque: TorqueLaw,
    q0: Sequence[float],
    qd0: Sequence[float],
    grid: FloatArray,
    params: tuple[float, ...],
    step: float,
    stops: bool,
) -> Run:
    plant = _Plant(torque, params, stops)
    report = IntegrationReport(method="rk4", step=step, stops=stops)
    y, lost_total = _start(plant, q0, qd0, report)
    duration = float(grid[-1])
    n_steps = max(1, math.ceil(duration / step - 1e-9))
    h = duration / n_steps
    report.step = h
    n = len(grid)
    ys = np.empty((n, 9))
    locks: list[dict[int, str]] = [{}] * n
    lost = np.zeros(n)
    ys[0], locks[0], lost[0] = y, dict(plant.locked), lost_total
    filled = 1
    f = plant.rhs
    yl = y.tolist()
    for i in range(n_steps):
        t = i * h
        t_next = (i + 1) * h
        y_next = _rk4_step(f, t, yl, h)
        if stops and _crosses(plant, y_next):
            # Find the contact inside the step (Newton on the stop distance), stop there.
            joint, frac = _contact_fraction(plant, yl, y_next)
            part = _rk4_step(f, t, yl, frac * h)
            for _ in range(3):
                bound = _LOWER[joint] if y_next[joint] < _LOWER[joint] else _UPPER[joint]
                speed = part[4 + joint]
                if speed == 0:
                    break
                frac = min(1.0, max(0.0, frac - (part[joint] - bound) / (speed * h)))
                part = _rk4_step(f, t, yl, frac * h)
            arr, lost_now = plant.handle(t + frac * h, np.array(part), report, [joint])
            lost_total += lost_now
            y_next = _rk4_step(f, t + frac * h, arr.tolist(), (1 - frac) * h)
            if _crosses(plant, y_next):  # a second joint in the same step: clamp it there
                arr, lost_now = plant.handle(t_next, np.array(y_next), report)
                lost_total += lost_now
                y_next = arr.tolist()
        elif plant.locked:
            arr, _ = plant.handle(t_next, np.array(y_next), report)  # releases only
            y_next = arr.tolist()
        # Samples inside (t, t_next]: the grid is finer or coarser than the step.
        while filled < n and grid[filled] <= t_next + 1e-12:
            s = float(grid[filled])
            ys[filled] = y_next if s >= t_next - 1e-12 else _rk4_step(f, t, yl, s - t)
            locks[filled] = dict(plant.locked)
            lost[filled] = lost_total
            filled += 1
        yl = list(y_next)
    return _samples(plant, grid, ys, locks, lost, report)


def _rk4_step(
    f: Callable[[float, Sequence[float]], list[float]], t: float, y: Sequence[float], h: float
) -> list[float]:
    k1 = f(t, y)
    k2 = f(t + h / 2, [a + h / 2 * b for a, b in zip(y, k1, strict=True)])
    k3 = f(t + h / 2, [a + h / 2 * b for a, b in zip(y, k2, strict=True)])
    k4 = f(t + h, [a + h * b for a, b in zip(y, k3, strict=True)])
    return [
        a + h / 6 * (b + 2 * c + 2 * d + e) for a, b, c, d, e in zip(y, k1, k2, k3, k4, strict=True)
    ]


def _crosses(plant: _Plant, y: Sequence[float]) -> bool:
    return any(j not in plant.locked and not _LOWER[j] <= y[j] <= _UPPER[j] for j in range(4))


def _contact_fraction(plant: _Plant, y0: Sequence[float], y1: Sequence[float]) -> tuple[int, float]:
    """The free joint that reaches its stop first in the step, and when (linear guess)."""
    best, first = 1.0, 0
    for j in range(4):
        if j in plant.locked:
            continue
        for bound in (_LOWER[j], _UPPER[j]):
            a, b = y0[j] - bound, y1[j] - bound
            if (a * b < 0 or (b == 0 and a != 0)) and a / (a - b) <= best:
                best, first = a / (a - b), j
    return first, max(0.0, min(1.0, best))
