"""A pick-and-place cycle of the Cobra i600, planned in joint space, and its plot data.

The cycle is the industry's "Adept cycle": from the pick point P, 25 mm up, 305 mm
across, 25 mm down to the place point Q, and back the same way. By default P and Q
lie in front of the robot, symmetric about the x0 axis: P = (0.400, -0.1525, -0.170) m,
Q = (0.400, +0.1525, -0.170) m, 400 mm out along x0 (between the hole of radius
≈ 163 mm and the reach of 600 mm, far from the stretched-arm singularity) with the
prismatic joint at d3 = 150 mm at P and Q and 125 mm after the lift (the stroke is
0 to 210 mm). The gripper keeps its angle φ = 0 in R0, as when carrying a part.

Each of the six segments joins the inverse geometric model's solutions (one elbow,
``"right"`` by default, for every waypoint) of its two waypoints by a rest-to-rest
quintic (minimum-jerk) profile in joint space,

    q(t) = q0 + (q1 - q0) p(s),  p(s) = 10 s³ - 15 s⁴ + 6 s⁵,  s = (t - t0) / D,

so q, q̇ and q̈ are continuous everywhere (q̇ = q̈ = 0 at each waypoint; the jerk
jumps there). The path of E is therefore **not** the straight line of the Adept
cycle: the lifts and descents are vertical (only d3 moves), but each 305 mm
crossing is the image of a straight line in joint space. For the default P and Q,
θ2 is the same at both, so the crossing is an arc about z0 of radius 428 mm, 28 mm
outside the 400 mm of the chord at its middle, and only θ1 and θ4 (which holds φ)
move. Each p(s) is monotonic, so every joint stays between its two waypoint values,
inside its range.

Durations: each segment is the shortest quintic within 95 % of every joint's top speed and
acceleration (:mod:`models.motion.quintic`); stopping at each waypoint is slower than a
real controller's blended "arch".

:meth:`Trajectory.evaluate` sends all samples to :func:`models.evaluate_batch` in
one call; :meth:`Trajectory.state_at` gives the exact state at any time (scrubbing).

Examples
--------
>>> cycle = plan_pick_and_place(dt=0.01)
>>> [s.name for s in cycle.segments][:3]
['up at pick', 'across to place', 'down at place']
>>> round(cycle.cycle_time, 3)
0.983
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from types import MappingProxyType
from typing import Any, TypeVar

import numpy as np
import numpy.typing as npt

from models.errors import FieldError
from models.motion.adept_cycle import ADEPT_CYCLE, Cycle, Waypoint, cycle_waypoints
from models.motion.quintic import (
    LIMIT_FRACTION,
    MAX_ACCELERATION,
    MAX_SPEED,
    quintic,
    quintic_duration,
)
from models.numeric.evaluate import Evaluation, evaluate, evaluate_batch
from models.numeric.validate import resolve_params

FloatArray = npt.NDArray[np.float64]

_Array = TypeVar("_Array", bound=npt.NDArray[Any])


def _frozen(array: _Array) -> _Array:
    array.setflags(write=False)
    return array


@dataclass(frozen=True, eq=False)
class Segment:
    """One rest-to-rest quintic from ``start`` to ``end``, over [t0, t0 + duration] (s)."""

    name: str
    start: Waypoint
    end: Waypoint
    t0: float
    duration: float

    @property
    def t1(self) -> float:
        return self.t0 + self.duration

    @property
    def dq(self) -> FloatArray:
        """q1 - q0, shape (4,)."""
        return np.subtract(self.end.q, self.start.q)

    def state(self, s: npt.ArrayLike) -> tuple[FloatArray, FloatArray, FloatArray]:
        """q, q̇, q̈ at the normalised times ``s`` (shape S, in [0, 1]), each (*S, 4)."""
        sv = np.asarray(s, dtype=float)
        p, dp, ddp = quintic(sv)
        dq = self.dq
        q0 = np.asarray(self.start.q)
        d = self.duration
        return (
            q0 + p[..., None] * dq,
            (dp / d)[..., None] * dq,
            (ddp / (d * d))[..., None] * dq,
        )


@dataclass(frozen=True, eq=False)
class CycleData:
    """The plot data of a sampled cycle, from one :func:`models.evaluate_batch` call.

    Attributes
    ----------
    t : ndarray, shape (N,)
        Sample times (s).
    q, qd, qdd : ndarray, shape (N, 4)
        Joint values, speeds and accelerations (SI).
    tau : ndarray, shape (N, 4)
        Joint efforts (N·m, N·m, N, N·m).
    tau_terms : mapping of str to ndarray, shape (N, 4)
        ``inertial``, ``centrifugal``, ``coriolis``, ``gravity``; they sum to ``tau``.
    det_J_R2, singularity_index : ndarray, shape (N,)
        a1 a2 sin θ2 (m²) and |sin θ2|.
    T, V : ndarray, shape (N,)
        Kinetic and potential energy (J).
    power : ndarray, shape (N, 4)
        Joint powers τ_i q̇_i (W).
    E : ndarray, shape (N, 3)
        E's path in R0 (m).
    boundaries : ndarray, shape (K + 1,)
        Segment boundary times (s), from 0 to ``cycle_time``.
    cycle_time : float
        Seconds.
    batch : mapping
        Everything :func:`models.evaluate_batch` returned (``A04`` for animation…).
    """

    t: FloatArray
    q: FloatArray
    qd: FloatArray
    qdd: FloatArray
    tau: FloatArray
    tau_terms: Mapping[str, FloatArray]
    det_J_R2: FloatArray
    singularity_index: FloatArray
    T: FloatArray
    V: FloatArray
    power: FloatArray
    E: FloatArray
    boundaries: FloatArray
    cycle_time: float
    batch: Mapping[str, Any]


@dataclass(frozen=True, eq=False)
class Trajectory:
    """A planned cycle and its samples.

    Attributes
    ----------
    t : ndarray, shape (N,)
        Sample times (s). Every segment boundary is a sample; within segment k the
        step is uniform, ``duration_k / n_k`` ≤ ``dt``, with ``n_k`` even (so that
        Simpson's rule applies segment by segment).
    q, qd, qdd : ndarray, shape (N, 4)
        The exact profile at ``t`` (SI).
    segments : tuple of Segment
        In order; ``segments[k].t0 == boundaries[k]``.
    waypoints : tuple of Waypoint
        K + 1 poses; the last equals the first.
    boundaries : ndarray, shape (K + 1,)
        Segment boundary times (s).
    boundary_indices : ndarray of int, shape (K + 1,)
        ``t[boundary_indices] == boundaries``.
    cycle_time : float
        The sum of the segments' durations (s).
    elbow : str
        ``"right"`` or ``"left"``, the same for every waypoint.
    dt : float
        The largest sample step asked for (s).
    params : mapping
        The parameters the cycle was planned with (all of them, SI).
    max_speed, max_acceleration : tuple of float
        The limits the planning respected (at ``fraction`` of each).
    fraction : float
        The fraction of the limits the peaks may use.
    """

    t: FloatArray
    q: FloatArray
    qd: FloatArray
    qdd: FloatArray
    segments: tuple[Segment, ...]
    waypoints: tuple[Waypoint, ...]
    boundaries: FloatArray
    boundary_indices: npt.NDArray[np.intp]
    cycle_time: float
    elbow: str
    dt: float
    params: Mapping[str, float]
    max_speed: tuple[float, ...]
    max_acceleration: tuple[float, ...]
    fraction: float

    @property
    def n_samples(self) -> int:
        return int(self.t.shape[0])

    def state_at(
        self, t: npt.ArrayLike, wrap: bool = False
    ) -> tuple[FloatArray, FloatArray, FloatArray]:
        """The exact q, q̇, q̈ at any time(s), for scrubbing: each of shape (*S, 4).

        Parameters
        ----------
        t : array_like, shape S
            Times (s). Outside [0, cycle_time] the robot is at rest at the start
            pose, or, with ``wrap``, the cycle repeats (t modulo the cycle time).
        """
        return sample_cycle(self, t, wrap)

    def evaluate_at(
        self, t: float, params: Mapping[str, float] | None = None, wrap: bool = False
    ) -> Evaluation:
        """:func:`models.evaluate` of the exact state at time ``t`` (s), for scrubbing."""
        q, qd, qdd = self.state_at(float(t), wrap)
        return evaluate(q.tolist(), qd.tolist(), qdd.tolist(), self._params(params))

    def _params(self, params: Mapping[str, float] | None) -> dict[str, float]:
        return {**self.params, **(params or {})}

    def evaluate(self, params: Mapping[str, float] | None = None) -> CycleData:
        """The plot data of every sample, from a single :func:`models.evaluate_batch` call.

        Parameters
        ----------
        params : mapping, optional
            Overrides (e.g. of the masses) merged over the parameters the cycle was
            planned with. Changing a1, a2 or d4 here moves E off the planned waypoints.
        """
        batch = evaluate_batch(self.q, self.qd, self.qdd, self._params(params))
        return CycleData(
            t=self.t,
            q=self.q,
            qd=self.qd,
            qdd=self.qdd,
            tau=batch["tau"],
            tau_terms=MappingProxyType(batch["tau_terms"]),
            det_J_R2=batch["det_J_R2"],
            singularity_index=batch["singularity_index"],
            T=batch["T"],
            V=batch["V"],
            power=batch["power"],
            E=batch["A04"][:, :3, 3],
            boundaries=self.boundaries,
            cycle_time=self.cycle_time,
            batch=MappingProxyType(batch),
        )


def sample_cycle(
    trajectory: Trajectory, t: npt.ArrayLike, wrap: bool = False
) -> tuple[FloatArray, FloatArray, FloatArray]:
    """Return the exact q, q̇, q̈ of ``trajectory`` at times ``t`` (s, shape S), each (*S, 4).

    Each time is located in its segment by a binary search; at a boundary both neighbouring
    segments give the same state (rest at a waypoint). With ``wrap``, times beyond the cycle
    wrap around (else they are clipped to it).
    """
    tv = np.asarray(t, dtype=float)
    if not np.isfinite(tv).all():
        raise FieldError("t", "t: every entry must be finite")
    period = trajectory.cycle_time
    tv = np.mod(tv, period) if wrap else np.clip(tv, 0.0, period)
    starts = trajectory.boundaries[:-1]
    k = np.clip(np.searchsorted(starts, tv, side="right") - 1, 0, len(starts) - 1)
    q = np.empty((*tv.shape, 4))
    qd = np.empty_like(q)
    qdd = np.empty_like(q)
    for i, seg in enumerate(trajectory.segments):  # K segments, not a loop over samples
        mask = k == i
        if mask.any():
            s = np.clip((tv[mask] - seg.t0) / seg.duration, 0.0, 1.0)
            q[mask], qd[mask], qdd[mask] = seg.state(s)
    return q, qd, qdd


_SEGMENT_NAMES = (
    "up at pick",
    "across to place",
    "down at place",
    "up at place",
    "back to pick",
    "down at pick",
)


def plan_pick_and_place(
    cycle: Cycle = ADEPT_CYCLE,
    dt: float = 0.002,
    params: Mapping[str, float] | None = None,
    max_speed: Sequence[float] = MAX_SPEED,
    max_acceleration: Sequence[float] = MAX_ACCELERATION,
    fraction: float = LIMIT_FRACTION,
) -> Trajectory:
    """Plan and sample the Adept cycle: up, across, down at the place point, and back.

    Parameters
    ----------
    cycle : Cycle
        Where the cycle goes (P, lift, crossing, direction, gripper angle, elbow).
    dt : float
        The largest sample step (s).
    params : mapping, optional
        Overrides of :data:`models.derivation.robot.DEFAULT_PARAMS`; a1, a2, d4 set the IGM.
    max_speed, max_acceleration : sequence of 4 floats
        Joint limits (SI); default the i600's speeds and :data:`MAX_ACCELERATION`.
    fraction : float
        Fraction of each limit the profile's peaks may reach, in (0, 1].

    Returns
    -------
    Trajectory
        Six rest-to-rest quintic segments, each of the shortest duration the limits allow.
    """
    if not (0 < fraction <= 1):
        raise FieldError("fraction", f"fraction: expected a number in (0, 1], got {fraction!r}")
    speeds = tuple(float(v) for v in max_speed)
    accelerations = tuple(float(a) for a in max_acceleration)
    for name, values in (("max_speed", speeds), ("max_acceleration", accelerations)):
        if len(values) != 4 or not all(math.isfinite(v) and v > 0 for v in values):
            raise FieldError(name, f"{name}: expected 4 positive numbers, got {values!r}")
    resolved = resolve_params(params)
    waypoints = cycle_waypoints(cycle, resolved)
    segments: list[Segment] = []
    t0 = 0.0
    for name, a, b in zip(_SEGMENT_NAMES, waypoints[:-1], waypoints[1:], strict=True):
        duration = quintic_duration(np.subtract(b.q, a.q), speeds, accelerations, fraction)
        if duration <= 0:
            raise FieldError(name, f"{name}: the two waypoints have the same joint values")
        segments.append(Segment(name, a, b, t0, duration))
        t0 = t0 + duration
    return _sample(
        tuple(segments), waypoints, cycle.elbow, dt, resolved, speeds, accelerations, fraction
    )


def _sample(
    segments: tuple[Segment, ...],
    waypoints: tuple[Waypoint, ...],
    elbow: str,
    dt: float,
    params: Mapping[str, float],
    max_speed: tuple[float, ...],
    max_acceleration: tuple[float, ...],
    fraction: float,
) -> Trajectory:
    if not (math.isfinite(dt) and dt > 0):
        raise FieldError("dt", f"dt: expected a positive step (s), got {dt!r}")
    ts, qs, qds, qdds = [], [], [], []
    indices = [0]
    for k, seg in enumerate(segments):
        n = max(2, 2 * math.ceil(seg.duration / (2 * dt) - 1e-9))
        s = np.arange(n + 1) / n
        if k > 0:
            s = s[1:]  # the boundary sample belongs to the previous segment
        q, qd, qdd = seg.state(s)
        t = seg.t0 + seg.duration * s
        t[-1] = seg.t1
        ts.append(t)
        qs.append(q)
        qds.append(qd)
        qdds.append(qdd)
        indices.append(indices[-1] + n)
    boundaries = np.array([seg.t0 for seg in segments] + [segments[-1].t1])
    return Trajectory(
        t=_frozen(np.concatenate(ts)),
        q=_frozen(np.concatenate(qs)),
        qd=_frozen(np.concatenate(qds)),
        qdd=_frozen(np.concatenate(qdds)),
        segments=segments,
        waypoints=waypoints,
        boundaries=_frozen(boundaries),
        boundary_indices=_frozen(np.array(indices, dtype=np.intp)),
        cycle_time=float(boundaries[-1]),
        elbow=elbow,
        dt=float(dt),
        params=MappingProxyType(dict(params)),
        max_speed=max_speed,
        max_acceleration=max_acceleration,
        fraction=fraction,
    )
