"""The robot integrated with its stops, and what a run reports: the right-hand side with the
current locks, the stop functions and the events (impacts, releases) through
:mod:`models.simulation.contact`, the sample recorder shared by both integrators, and the
report and samples a run returns.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field
from typing import Any

import numpy as np
import numpy.typing as npt

from models.derivation.robot import JOINTS
from models.numeric import _generated_dynamics as gen
from models.numeric.dynamics import constrained_accelerations
from models.simulation import contact
from models.simulation.budget import Budget, Stopped
from models.simulation.inputs import FieldError
from models.simulation.rk4 import TIME_TOLERANCE

FloatArray = npt.NDArray[np.float64]

#: ``torque(t, q, qd) -> τ`` (4 floats, SI).
TorqueLaw = Callable[[float, Sequence[float], Sequence[float]], Sequence[float]]

#: Most stop contacts and releases in one run; beyond, the joints stay where they are.
MAX_CONTACTS = 200
#: How far beyond a stop (rad or m) a start pose may be: the rounding of a typed value.
START_TOLERANCE = 1e-12


@dataclass(frozen=True)
class Contact:
    """A joint reaching (or leaving) its stop."""

    t: float
    joint: str
    side: str  # "lower" or "upper"
    kind: str  # "impact" or "release"
    energy_lost: float  # J, 0 for a release
    impulse: float = 0.0  # the stop's impulse on the joint (N·m·s, N·s on d3), 0 for a release


@dataclass
class IntegrationReport:
    """How a run was integrated, how far it went and how accurate it is."""

    method: str
    rtol: float | None = None
    atol: float | None = None
    step: float | None = None
    evaluations: int = 0
    stops: bool = True
    contacts: list[Contact] = field(default_factory=list)
    completed: bool = True
    t_reached: float = 0.0
    stopped: dict[str, str] | None = None  # {"reason", "message"} when not completed
    error_estimate: float | None = None  # largest |Δy| (SI) of the error of y (rk4)
    error_method: str | None = None  # how error_estimate was obtained, or why it is missing
    error_order: float | None = None  # the observed order of convergence (three steps)
    stable_step: float | None = None  # longest stable RK4 step of the linearised loop (s)
    energy_residual: float | None = None  # largest |ΔT + ΔV − W + E_lost| (J)
    warning: str | None = None  # a step beyond RK4's stability that has not diverged (yet)

    def as_dict(self) -> dict[str, Any]:
        return {
            "method": self.method,
            "rtol": self.rtol,
            "atol": self.atol,
            "step": self.step,
            "evaluations": self.evaluations,
            "completed": self.completed,
            "t_reached": self.t_reached,
            "stopped": self.stopped,
            "error_estimate": self.error_estimate,
            "error_method": self.error_method,
            "error_order": self.error_order,
            "stable_step": self.stable_step,
            "energy_residual": self.energy_residual,
            "warning": self.warning,
            "stops": self.stops,
            "contacts": [c.__dict__ for c in self.contacts],
        }


@dataclass
class Run:
    """Samples of an integrated motion on the regular grid ``t`` (cut where it stopped)."""

    t: FloatArray
    q: FloatArray
    qd: FloatArray
    qdd: FloatArray
    tau: FloatArray  # the applied efforts
    tau_stop: FloatArray  # the stops' reaction λ (zero where no joint is locked)
    work: FloatArray  # ∫ τ·q̇ dt of the applied efforts (J)
    energy_lost: FloatArray  # cumulated kinetic energy lost at the stops (J)
    report: IntegrationReport

    def state(self) -> FloatArray:
        """(q, q̇) at each sample, (N, 8)."""
        return np.concatenate([self.q, self.qd], axis=1)


class Plant:
    """The robot with its stops: right-hand side, stop functions, impacts and releases."""

    def __init__(
        self, torque: TorqueLaw, params: tuple[float, ...], stops: bool, budget: Budget
    ) -> None:
        self.torque = torque
        self.p = params
        self.stops = stops
        self.budget = budget
        self.locked: dict[int, str] = {}  # joint -> "lower" | "upper"
        self.evaluations = 0
        self.reached = 0.0  # the last time the integration got to (s)

    def accelerations(
        self, t: float, y: Sequence[float]
    ) -> tuple[tuple[float, ...], tuple[float, ...], tuple[float, ...]]:
        """(q̈, τ, λ) at (t, y) with the current locks."""
        self.budget.tick()
        self.evaluations += 1
        q = y[0], y[1], y[2], y[3]
        qd = y[4], y[5], y[6], y[7]
        try:
            tau = tuple(self.torque(t, q, qd))
            if not self.locked:
                return gen.forward(*q, *qd, *tau, *self.p), tau, (0.0, 0.0, 0.0, 0.0)
            if len(self.locked) == 1:
                return self._one_lock(q, qd, tau)
        except (ArithmeticError, ValueError):  # overflow, or math.sin(inf): a diverged state
            raise diverged(t) from None
        h, b = self.mass_and_bias(q, qd)
        accel, stop = constrained_accelerations(h, b, np.array(tau), self.locked)
        return tuple(accel.tolist()), tau, tuple(stop.tolist())

    def _one_lock(
        self, q: Sequence[float], qd: Sequence[float], tau: tuple[float, ...]
    ) -> tuple[tuple[float, ...], tuple[float, ...], tuple[float, ...]]:
        # q̈ is affine in τ: q̈(τ + λ e_j) = a + λ c with c = q̈(τ + e_j) − a = (H⁻¹)_{·j},
        # c_j > 0 (H positive definite); the stop's λ makes q̈_j = 0. Two calls of the
        # generated solve, no matrix in Python.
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

    def mass_and_bias(self, q: Any, qd: Any) -> tuple[FloatArray, FloatArray]:
        flat = gen.mass_and_bias(*q, *qd, *self.p)
        return np.array(flat[:16]).reshape(4, 4), np.array(flat[16:])

    def rhs(self, t: float, y: Sequence[float]) -> list[float]:
        if isinstance(y, np.ndarray):  # from scipy: numpy scalars are slow in the math
            y = y.tolist()
        if not math.isfinite(math.fsum(y)):
            raise diverged(t)
        qdd, tau, _ = self.accelerations(t, y)
        power = tau[0] * y[4] + tau[1] * y[5] + tau[2] * y[6] + tau[3] * y[7]
        return [y[4], y[5], y[6], y[7], *qdd, power]

    # ---- stops ----------------------------------------------------------------------------
    def stop_values(self, t: float, y: Sequence[float] | FloatArray) -> list[float]:
        """One value per joint, positive while nothing happens, crossing zero at an event:
        the distance to a stop for a free joint, the stop's push for a locked one."""
        values: Sequence[float] = y.tolist() if isinstance(y, np.ndarray) else y
        out = []
        reaction: tuple[float, ...] | None = None
        for j in range(4):
            side = self.locked.get(j)
            if side is None:
                out.append(min(values[j] - contact.LOWER[j], contact.UPPER[j] - values[j]))
            else:
                if reaction is None:
                    reaction = self.accelerations(t, values)[2]
                out.append(contact.sign(side) * reaction[j] + contact.COMPLEMENTARITY_SLACK)
        return out

    def handle(
        self,
        t: float,
        y: FloatArray,
        report: IntegrationReport,
        released: Sequence[int] = (),
        arrived: Sequence[int] = (),
    ) -> tuple[FloatArray, float]:
        """At an event: the impact of the joints moving into their stops, then the stops
        that hold the joints at rest (:mod:`models.simulation.contact`). ``released`` are
        the held joints whose push reached zero here (tried free first), ``arrived`` the
        free joints whose stop was located here (touching it, whatever the rounding).
        Returns the new state and the kinetic energy lost."""
        if not self.stops or len(report.contacts) >= MAX_CONTACTS:
            return y, 0.0
        y = y.copy()
        q, qd = y[:4], y[4:8]
        touching = contact.touching(q, self.locked)
        for j in arrived:
            middle = (contact.LOWER[j] + contact.UPPER[j]) / 2
            touching.setdefault(j, "lower" if q[j] < middle else "upper")
        if not touching and not self.locked:
            return y, 0.0
        for j, side in touching.items():
            q[j] = contact.stop_value(j, side)
        before = dict(self.locked)
        entering = {j for j, side in touching.items() if contact.sign(side) * qd[j] < 0}
        h, b = self.mass_and_bias(q, qd)
        lost = 0.0
        if entering:
            shock = contact.impact(h, qd, touching)
            before.update(shock.locked)  # stopped by the impulse: "released" if not held
            qd[:] = shock.qd
            lost = shock.energy_lost
            share = lost / len(entering)
            for j in sorted(entering):
                report.contacts.append(
                    Contact(
                        float(t),
                        JOINTS[j].name,
                        touching[j],
                        "impact",
                        share,
                        float(shock.impulse[j]),
                    )
                )
        resting = {j: side for j, side in touching.items() if qd[j] == 0.0}
        tau = np.array(self.torque(t, q.tolist(), qd.tolist()), dtype=float)
        prefer = {j: s for j, s in before.items() if j in resting and j not in released}
        self.locked = contact.hold(h, b, tau, resting, prefer).locked
        for j, side in sorted(before.items()):
            if j not in self.locked:
                report.contacts.append(Contact(float(t), JOINTS[j].name, side, "release", 0.0))
        return y, lost

    def checkstart(self, y: FloatArray) -> None:
        if not self.stops:
            return
        for j, joint in enumerate(JOINTS):
            low, high = contact.LOWER[j], contact.UPPER[j]
            if not low - START_TOLERANCE <= y[j] <= high + START_TOLERANCE:
                raise FieldError(
                    "q0",
                    f"q0: {joint.name} = {y[j]:g} {joint.unit} is beyond its stop "
                    f"[{joint.lower:g}, {joint.upper:g}] (or turn the stops off)",
                )


def diverged(t: float) -> Stopped:
    return Stopped(
        "diverged",
        f"the state stopped being finite at t = {t:.4g} s: the integration diverged "
        "(take a shorter step, or a smaller effort or speed)",
    )


class Recorder:
    """The samples on the regular grid, filled as the integration passes them: the state,
    the locks and the energy lost that held at each. Shared by both integrators."""

    def __init__(self, grid: FloatArray) -> None:
        self.grid = grid
        n = len(grid)
        self.ys = np.empty((n, 9))
        self.locks: list[dict[int, str]] = [{}] * n
        self.lost = np.zeros(n)
        self.filled = 0

    def pending(self, until: float) -> FloatArray:
        """The grid times not yet sampled, up to ``until`` (included)."""
        last = int(np.searchsorted(self.grid, until + TIME_TOLERANCE, side="right"))
        return self.grid[self.filled : max(last, self.filled)]

    def record(self, states: FloatArray, locks: dict[int, str], lost: float) -> None:
        """Store the states (k, 9) of the next k grid times."""
        k = len(states)
        if k == 0:
            return
        self.ys[self.filled : self.filled + k] = states
        for i in range(self.filled, self.filled + k):
            self.locks[i] = dict(locks)
            self.lost[i] = lost
        self.filled += k

    def run(self, plant: Plant, report: IntegrationReport) -> Run:
        """q̈, τ and λ at each sample filled, with the locks that held there."""
        n = self.filled
        qdd = np.zeros((n, 4))
        tau = np.zeros((n, 4))
        reaction = np.zeros((n, 4))
        saved = plant.locked
        plant.budget = Budget(math.inf)  # the samples are few (≤ MAX_SAMPLES): always drawn
        try:
            for k in range(n):  # the torque law is a Python callable: one call per sample
                plant.locked = self.locks[k]
                a, t, r = plant.accelerations(float(self.grid[k]), self.ys[k].tolist())
                qdd[k], tau[k], reaction[k] = a, t, r
        except Stopped:  # a diverged last sample: keep the ones before it
            n = k
            qdd, tau, reaction = qdd[:n], tau[:n], reaction[:n]
        plant.locked = saved
        report.evaluations = plant.evaluations
        ys = self.ys[:n]
        return Run(
            t=self.grid[:n].copy(),
            q=ys[:, :4].copy(),
            qd=ys[:, 4:8].copy(),
            qdd=qdd,
            tau=tau,
            tau_stop=reaction,
            work=ys[:, 8].copy(),
            energy_lost=self.lost[:n].copy(),
            report=report,
        )


def start(
    plant: Plant, q0: Sequence[float], qd0: Sequence[float], report: IntegrationReport
) -> tuple[FloatArray, float]:
    y = np.array([*q0, *qd0, 0.0], dtype=float)
    plant.checkstart(y)
    return plant.handle(0.0, y, report)


def stopped(report: IntegrationReport, exc: Stopped, t: float) -> None:
    report.completed = False
    report.t_reached = float(t)
    report.stopped = {"reason": exc.reason, "message": exc.message}
