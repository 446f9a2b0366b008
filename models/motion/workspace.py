"""The workspace of E in a horizontal plane, with the Cobra i600's real joint limits.

The plane z = const fixes the prismatic joint, d3 = d4 - z (⁰A₄, question 1(b)), so
the plane is either wholly out of J3's stroke or cut by the planar arm (θ1, θ2) alone;
θ4 (±360°) reaches every gripper angle φ and limits nothing. A point at distance r
from the axis z0 is in reach of the two links when |a1 - a2| ≤ r ≤ a1 + a2; it is in
the workspace when one elbow's solution keeps θ1 and θ2 inside their ranges. With
θ2 ∈ ±150° the arm never folds fully, so the hole round the axis is wider than
|a1 - a2|: r ≥ √(a1² + a2² + 2 a1 a2 cos 150°) ≈ 162.6 mm for the i600.

The colour of the workspace is |det J_R2| = a1 a2 |sin θ2| (question 2, the reduced
Jacobian projected in R2), equal for both elbows since they have opposite θ2. It is
zero on the outer circle r = a1 + a2, the stretched-arm singularity, the only one the
real J2 range reaches.

:func:`inverse_geometric_model_batch` is :func:`models.motion.inverse_geometric_model.
inverse_geometric_model` over arrays of targets, without a Python loop; the tests
compare the two point by point.

Examples
--------
>>> grid = workspace_grid(-0.12, n=61)
>>> grid.reachable.shape, bool(grid.reachable.any())
((61, 61), True)
>>> workspace_grid(0.3, n=11).reason
'outside joint limits: d3 = -320.0 mm, outside the stroke 0.0 to 210.0 mm'
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass
from typing import Any, TypeVar

import numpy as np
import numpy.typing as npt

from models.derivation.robot import JOINTS, LOWER, UPPER
from models.errors import FieldError
from models.motion.inverse_geometric_model import ELBOWS
from models.numeric.evaluate import evaluate_batch
from models.numeric.validate import resolve_params

FloatArray = npt.NDArray[np.float64]
BoolArray = npt.NDArray[np.bool_]

#: Distance (m) beyond a1 + a2, or inside |a1 - a2|, still taken as in reach (as the scalar IGM).
REACH_TOLERANCE = 1e-12

_Array = TypeVar("_Array", bound=npt.NDArray[Any])
_LOWER, _UPPER = LOWER, UPPER
_TWO_PI = 2.0 * math.pi


def _remainder_2pi(angle: FloatArray) -> FloatArray:
    """``math.remainder(angle, 2π)`` elementwise: the representative in [-π, π]."""
    out: FloatArray = angle - _TWO_PI * np.round(angle / _TWO_PI)
    return out


def _frozen(array: _Array) -> _Array:
    array.setflags(write=False)
    return array


@dataclass(frozen=True, eq=False)
class BatchIGM:
    """Both elbows' solutions for an array of targets of shape S (the broadcast shape).

    Attributes
    ----------
    q : ndarray, shape (2, *S, 4)
        [θ1, θ2, d3, θ4] (rad, rad, m, rad) for each elbow of
        :data:`models.motion.inverse_geometric_model.ELBOWS` (``"right"`` first); NaN where
        the target is out of the links' reach.
    in_reach : ndarray of bool, shape S
        |a1 - a2| ≤ r ≤ a1 + a2 (to :data:`REACH_TOLERANCE`), limits ignored.
    outside_limits : ndarray of bool, shape (2, *S, 4)
        For each elbow, the joints the solution puts outside the i600's ranges
        (all False where out of reach, where there is no solution to judge).
    within_limits : ndarray of bool, shape (2, *S)
        In reach and no joint outside its range, per elbow.
    """

    q: FloatArray
    in_reach: BoolArray
    outside_limits: BoolArray
    within_limits: BoolArray

    @property
    def reachable(self) -> BoolArray:
        """Shape S: within limits by at least one elbow."""
        return np.asarray(self.within_limits.any(axis=0))


def inverse_geometric_model_batch(
    x: npt.ArrayLike,
    y: npt.ArrayLike,
    z: npt.ArrayLike,
    phi: npt.ArrayLike = 0.0,
    params: Mapping[str, float] | None = None,
) -> BatchIGM:
    """The inverse geometric model over arrays of targets E = (x, y, z) (m), angle φ (rad).

    The same formulas, clamp and tolerance as the scalar
    :func:`~models.motion.inverse_geometric_model.inverse_geometric_model`, vectorised:

    * d3 = d4 - z;
    * c2 = (x² + y² - a1² - a2²) / (2 a1 a2), clipped to [-1, 1], θ2 = ±acos(c2);
    * θ1 = atan2(y, x) - atan2(a2 s2, a1 + a2 c2), wrapped to [-π, π];
    * θ4 = φ - θ1 - θ2 wrapped to [-π, π] (J4 spans ±360°).

    Parameters
    ----------
    x, y, z, phi : array_like
        Broadcast together to a shape S.
    params : mapping, optional
        Overrides of a1, a2, d4 (and the rest) of :data:`models.derivation.robot.DEFAULT_PARAMS`.

    Returns
    -------
    BatchIGM
        ``q`` of shape (2, *S, 4), elbows in :data:`ELBOWS` order.
    """
    p = resolve_params(params)
    a1, a2, d4 = p["a1"], p["a2"], p["d4"]
    xb, yb, zb, phib = np.broadcast_arrays(*(np.asarray(v, dtype=float) for v in (x, y, z, phi)))
    if not all(np.isfinite(v).all() for v in (xb, yb, zb, phib)):
        raise ValueError("x, y, z, phi: every entry must be finite")
    r2 = xb * xb + yb * yb
    r = np.sqrt(r2)
    in_reach = (r <= a1 + a2 + REACH_TOLERANCE) & (r >= abs(a1 - a2) - REACH_TOLERANCE)
    c2 = np.clip((r2 - a1 * a1 - a2 * a2) / (2 * a1 * a2), -1.0, 1.0)
    d3 = d4 - zb
    base = np.arctan2(yb, xb)
    qs = []
    for sign in (1.0, -1.0):  # ELBOWS order: right (θ2 ≥ 0), left (θ2 ≤ 0)
        theta2 = sign * np.arccos(c2)
        s2 = np.sin(theta2)
        theta1 = _remainder_2pi(base - np.arctan2(a2 * s2, a1 + a2 * c2))
        theta4 = _remainder_2pi(phib - theta1 - theta2)
        qs.append(np.stack([theta1, theta2, d3, theta4], axis=-1))
    q = np.stack(qs)
    q[:, ~in_reach] = np.nan
    with np.errstate(invalid="ignore"):
        outside = ((q < _LOWER) | (q > _UPPER)) & in_reach[..., None]
    within = in_reach & ~outside.any(axis=-1)
    return BatchIGM(
        q=_frozen(q),
        in_reach=_frozen(in_reach),
        outside_limits=_frozen(outside),
        within_limits=_frozen(within),
    )


def _stroke_reason(d3: float) -> str | None:
    j3 = JOINTS[2]
    if j3.lower <= d3 <= j3.upper:
        return None
    return (
        f"outside joint limits: d3 = {d3 * 1000:.1f} mm, outside the stroke "
        f"{j3.lower * 1000:.1f} to {j3.upper * 1000:.1f} mm"
    )


@dataclass(frozen=True, eq=False)
class WorkspaceGrid:
    """The workspace on a square grid of the plane z, with |det J_R2| where reachable.

    Arrays of shape (n, n) are indexed ``[iy, ix]`` (``np.meshgrid`` "xy" order): row
    ``iy`` is ``y[iy]``, column ``ix`` is ``x[ix]``, so ``X[iy, ix] = x[ix]``.

    Attributes
    ----------
    z : float
        Height of the plane (m, in R0).
    d3 : float
        The prismatic joint value the plane needs, d4 - z (m).
    x, y : ndarray, shape (n,)
        Grid coordinates (m).
    X, Y : ndarray, shape (n, n)
        The grid, ``np.meshgrid(x, y)``.
    in_reach : ndarray of bool, shape (n, n)
        |a1 - a2| ≤ r ≤ a1 + a2: the links reach, limits ignored.
    elbows : ndarray of bool, shape (2, n, n)
        Reachable within every joint limit by that elbow, :data:`ELBOWS` order.
    reachable : ndarray of bool, shape (n, n)
        Reachable within the limits by at least one elbow.
    q : ndarray, shape (2, n, n, 4)
        Both elbows' joint values (NaN out of reach), as :class:`BatchIGM`.
    abs_det_J_R2 : ndarray, shape (n, n)
        a1 a2 |sin θ2| (m²) where reachable, NaN elsewhere.
    singularity_index : ndarray, shape (n, n)
        |sin θ2| where reachable, NaN elsewhere.
    reason : str or None
        Why nothing is reachable when the plane is outside J3's stroke.
    """

    z: float
    d3: float
    x: FloatArray
    y: FloatArray
    X: FloatArray
    Y: FloatArray
    in_reach: BoolArray
    elbows: BoolArray
    reachable: BoolArray
    q: FloatArray
    abs_det_J_R2: FloatArray
    singularity_index: FloatArray
    reason: str | None

    def elbow(self, name: str) -> BoolArray:
        """Shape (n, n): reachable within the limits by the elbow ``"right"`` or ``"left"``."""
        return self.elbows[ELBOWS.index(name)]


def workspace_grid(
    z: float,
    params: Mapping[str, float] | None = None,
    n: int = 201,
    half_width: float | None = None,
    phi: float = 0.0,
) -> WorkspaceGrid:
    """The reachable region of the plane z on an n × n grid, coloured by |det J_R2|.

    Parameters
    ----------
    z : float
        Height of E (m, in R0); E at ``q = 0`` is at z = d4 = -0.020 m.
    params : mapping, optional
        Overrides of :data:`models.derivation.robot.DEFAULT_PARAMS` (a1, a2, d4 matter).
    n : int
        Points per axis, at least 2.
    half_width : float, optional
        The grid spans [-half_width, half_width]² (m); default 1.05 (a1 + a2).
    phi : float
        Gripper angle (rad) used for θ4; any φ is reachable, so it changes only ``q``.

    Returns
    -------
    WorkspaceGrid
        Arrays of shape (n, n) (``q``: (2, n, n, 4)).
    """
    if isinstance(n, bool) or not isinstance(n, int) or n < 2:
        raise FieldError("n", f"n: expected an integer ≥ 2, got {n!r}")
    if not math.isfinite(z):
        raise FieldError("z", f"z: expected a finite number, got {z!r}")
    p = resolve_params(params)
    a1, a2 = p["a1"], p["a2"]
    half = 1.05 * (a1 + a2) if half_width is None else float(half_width)
    if not (math.isfinite(half) and half > 0):
        raise FieldError(
            "half_width", f"half_width: expected a positive number, got {half_width!r}"
        )
    x = np.linspace(-half, half, n)
    y = np.linspace(-half, half, n)
    X, Y = np.meshgrid(x, y)
    igm = inverse_geometric_model_batch(X, Y, z, phi, p)
    reachable = igm.reachable
    # |det J| from the generated evaluator (the derivation's own expression), at the
    # reachable points only; both elbows have the same |det J| (opposite θ2).
    sin2 = np.full(X.shape, np.nan)
    abs_det = np.full(X.shape, np.nan)
    if reachable.any():
        elbow = np.where(igm.within_limits[0], 0, 1)
        q_pts = np.take_along_axis(igm.q, elbow[None, ..., None], axis=0)[0][reachable]
        values = evaluate_batch(q_pts, params=params)
        sin2[reachable] = values["singularity_index"]
        abs_det[reachable] = np.abs(values["det_J_R2"])
    d3 = p["d4"] - float(z)
    for a in (x, y, X, Y, sin2):
        a.setflags(write=False)
    return WorkspaceGrid(
        z=float(z),
        d3=d3,
        x=x,
        y=y,
        X=X,
        Y=Y,
        in_reach=igm.in_reach,
        elbows=igm.within_limits,
        reachable=reachable,
        q=igm.q,
        abs_det_J_R2=_frozen(abs_det),
        singularity_index=sin2,
        reason=_stroke_reason(d3),
    )


@dataclass(frozen=True, eq=False)
class WorkspaceBoundary:
    """Outlines of the workspace in the plane z, as closed polylines (first point = last).

    Attributes
    ----------
    z : float
        Height of the plane (m).
    outline : ndarray, shape (k, 3), or None
        The union of both elbows' regions, counter-clockwise seen from above (the
        region on the left): the outer arc r = a1 + a2, the edge θ1 = θ1max of the
        right elbow, the inner arc θ2 = ±θ2max, the edge θ1 = θ1min of the left elbow.
        None when the plane is outside J3's stroke, or when the region is not such a
        simple sector (possible only for other link lengths or asymmetric θ2 limits;
        draw ``elbows`` then).
    elbows : dict of str to ndarray, shape (k, 3)
        Each elbow's own region: the image of its rectangle of (θ1, θ2) ranges.
    singular_arc : ndarray, shape (m, 3), or None
        The reachable part of the circle r = a1 + a2 (θ2 = 0), where det J = 0.
    reason : str or None
        Why there is no outline.
    """

    z: float
    outline: FloatArray | None
    elbows: dict[str, FloatArray]
    singular_arc: FloatArray | None
    reason: str | None


def _planar(theta1: FloatArray, theta2: FloatArray, a1: float, a2: float, z: float) -> FloatArray:
    """E in the plane z for joint angles (θ1, θ2): the position column of ⁰A₄."""
    q = np.column_stack([theta1, theta2, np.zeros_like(theta1), np.zeros_like(theta1)])
    e = evaluate_batch(q, params={"a1": a1, "a2": a2})["A04"][:, :3, 3]
    out: FloatArray = np.column_stack([e[:, 0], e[:, 1], np.full(len(e), z)])
    return out


def _sector_outline(
    z: float,
    a1: float,
    a2: float,
    range1: tuple[float, float],
    range2: tuple[float, float],
    n: int,
) -> FloatArray | None:
    """The outline of both elbows together when the region is a simple sector (θ2's range
    symmetric about 0, the two elbows' sectors overlapping without wrapping), else None."""
    lo1, hi1 = range1
    lo2, hi2 = range2
    u_max = min(hi2, -lo2)
    u = np.linspace(0.0, u_max, n)
    beta = np.arctan2(a2 * np.sin(u), a1 + a2 * np.cos(u))
    span = hi1 - lo1
    simple = (
        math.isclose(hi2, -lo2)
        and lo2 < 0.0 < hi2
        and bool(np.all(2 * beta <= span))
        and bool(np.all(span + 2 * beta < 2 * math.pi))
    )
    if simple:
        # r and α = polar angle; the right elbow has α = θ1 + β, the left α = θ1 - β.
        r = np.sqrt(a1 * a1 + a2 * a2 + 2 * a1 * a2 * np.cos(u))
        alpha_hi = hi1 + beta  # the right elbow at θ1max
        alpha_lo = lo1 - beta  # the left elbow at θ1min
        inner = np.linspace(alpha_hi[-1], alpha_lo[-1], n)
        outer = np.linspace(lo1, hi1, n)
        alpha = np.concatenate([outer, alpha_hi[1:], inner[1:], alpha_lo[::-1][1:]])
        radius = np.concatenate([np.full(n, r[0]), r[1:], np.full(n - 1, r[-1]), r[::-1][1:]])
        return _frozen(
            np.column_stack(
                [radius * np.cos(alpha), radius * np.sin(alpha), np.full_like(alpha, z)]
            )
        )
    return None


def workspace_boundary(
    z: float, params: Mapping[str, float] | None = None, n: int = 128
) -> WorkspaceBoundary:
    """Closed polylines of the workspace's outline in the plane z, for drawing.

    Computed from the joint ranges, not from a grid: each piece of the outline is
    the image of an edge of the (θ1, θ2) rectangle, with ``n`` points per piece.

    Parameters
    ----------
    z : float
        Height of E (m, in R0).
    params : mapping, optional
        Overrides of :data:`models.derivation.robot.DEFAULT_PARAMS`.
    n : int
        Points per piece (at least 2); a closed outline has about 4 n points.

    Returns
    -------
    WorkspaceBoundary
        Polylines of shape (k, 3), in m.
    """
    if isinstance(n, bool) or not isinstance(n, int) or n < 2:
        raise FieldError("n", f"n: expected an integer ≥ 2, got {n!r}")
    p = resolve_params(params)
    a1, a2 = p["a1"], p["a2"]
    z = float(z)
    reason = _stroke_reason(p["d4"] - z)
    if reason is not None:
        return WorkspaceBoundary(z, None, {}, None, reason)
    lo1, hi1 = JOINTS[0].lower, JOINTS[0].upper
    lo2, hi2 = max(JOINTS[1].lower, -math.pi), min(JOINTS[1].upper, math.pi)
    elbows: dict[str, FloatArray] = {}
    for name, (u0, u1) in zip(ELBOWS, ((max(lo2, 0.0), hi2), (min(hi2, 0.0), lo2)), strict=True):
        t1 = np.linspace(lo1, hi1, n)
        t2 = np.linspace(u0, u1, n)
        th1 = np.concatenate([t1, np.full(n, hi1), t1[::-1], np.full(n, lo1)])
        th2 = np.concatenate([np.full(n, u0), t2, np.full(n, u1), t2[::-1]])
        elbows[name] = _frozen(_planar(th1, th2, a1, a2, z))
    singular_arc = None
    if lo2 <= 0.0 <= hi2:
        singular_arc = _frozen(_planar(np.linspace(lo1, hi1, n), np.zeros(n), a1, a2, z))
    outline = _sector_outline(z, a1, a2, (lo1, hi1), (lo2, hi2), n)
    if outline is None:
        reason = "the region is not a simple sector: draw each elbow's outline"
    return WorkspaceBoundary(z, outline, elbows, singular_arc, reason)
