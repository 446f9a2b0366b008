"""The workspace: the vectorised IGM equals the scalar one, reach, limits, the singular circle."""

from __future__ import annotations

import math

import numpy as np
import pytest

from models import evaluate_batch
from models.derivation.robot import DEFAULT_PARAMS, JOINTS
from models.motion.inverse_geometric_model import ELBOWS, inverse_geometric_model
from models.motion.workspace import (
    inverse_geometric_model_batch,
    workspace_boundary,
    workspace_grid,
)

A1, A2 = DEFAULT_PARAMS["a1"], DEFAULT_PARAMS["a2"]
OUTER, INNER = A1 + A2, abs(A1 - A2)
#: The hole the J2 range leaves: θ2 = ±150° at most.
R_MIN = math.sqrt(A1**2 + A2**2 + 2 * A1 * A2 * math.cos(JOINTS[1].upper))
Z = -0.12  # d3 = 100 mm


@pytest.fixture(scope="module")
def grid():
    return workspace_grid(Z, n=121)


def test_grid_agrees_with_the_scalar_inverse_geometric_model(grid):
    rng = np.random.default_rng(3)
    rows = rng.integers(0, grid.X.shape[0], 400)
    cols = rng.integers(0, grid.X.shape[1], 400)
    kinds = grid.elbows[:, rows, cols]
    # The sample holds points reachable by both elbows, by one only, and in reach by neither.
    assert (kinds.all(axis=0)).any() and (kinds[0] & ~kinds[1]).any()
    assert (~kinds[0] & kinds[1]).any() and (grid.in_reach[rows, cols] & ~kinds.any(0)).any()
    for iy, ix in zip(rows, cols, strict=True):
        x, y = float(grid.X[iy, ix]), float(grid.Y[iy, ix])
        result = inverse_geometric_model(x, y, Z)
        assert bool(grid.in_reach[iy, ix]) == bool(result.solutions)
        assert bool(grid.reachable[iy, ix]) == bool(result.feasible)
        for e, elbow in enumerate(ELBOWS):
            sol = result.solution(elbow)
            assert bool(grid.elbows[e, iy, ix]) == (sol is not None and sol.within_limits)
            assert bool(grid.elbow(elbow)[iy, ix]) == bool(grid.elbows[e, iy, ix])
            if sol is None:
                assert np.isnan(grid.q[e, iy, ix]).all()
            else:
                assert np.allclose(grid.q[e, iy, ix], sol.q, rtol=0, atol=1e-12)
        if result.feasible:
            s2 = abs(math.sin(result.feasible[0].q[1]))
            assert math.isclose(grid.singularity_index[iy, ix], s2, abs_tol=1e-12)
        else:
            assert np.isnan(grid.abs_det_J_R2[iy, ix])


def test_batch_igm_agrees_with_the_scalar_one_off_the_grid_and_broadcasts():
    rng = np.random.default_rng(11)
    x = rng.uniform(-0.65, 0.65, 300)
    y = rng.uniform(-0.65, 0.65, 300)
    z = rng.uniform(-0.25, 0.02, 300)  # some outside the stroke
    phi = rng.uniform(-4, 4, 300)
    batch = inverse_geometric_model_batch(x, y, z, phi)
    assert batch.q.shape == (2, 300, 4) and batch.within_limits.shape == (2, 300)
    for n in range(300):
        result = inverse_geometric_model(x[n], y[n], z[n], phi[n])
        assert bool(batch.reachable[n]) == bool(result.feasible)
        for e, elbow in enumerate(ELBOWS):
            sol = result.solution(elbow)
            if sol is None:
                assert not batch.in_reach[n] and not batch.outside_limits[e, n].any()
                continue
            assert np.allclose(batch.q[e, n], sol.q, rtol=0, atol=1e-12)
            names = [
                j.name for j, bad in zip(JOINTS, batch.outside_limits[e, n], strict=True) if bad
            ]
            assert tuple(names) == sol.outside_limits
    assert inverse_geometric_model_batch(0.4, np.zeros((3, 5)), -0.1).q.shape == (2, 3, 5, 4)
    with pytest.raises(ValueError, match="finite"):
        inverse_geometric_model_batch([0.3, np.nan], 0.0, -0.1)


def test_points_beyond_the_reach_or_inside_the_hole_are_unreachable(grid):
    r = np.hypot(grid.X, grid.Y)
    assert (r > OUTER + 1e-9).any() and (r < INNER).any()
    assert not grid.reachable[r > OUTER + 1e-12].any()
    assert not grid.in_reach[r > OUTER + 1e-12].any()
    assert not grid.reachable[r < INNER - 1e-12].any()
    assert not grid.in_reach[r < INNER - 1e-12].any()
    # The J2 range widens the hole to R_MIN ≈ 162.6 mm: in reach of the links, not allowed.
    ring = (r > INNER + 1e-3) & (r < R_MIN - 1e-3)
    assert ring.any() and grid.in_reach[ring].all() and not grid.reachable[ring].any()
    assert math.isclose(R_MIN, 0.162628, abs_tol=1e-6)
    # The scalar IGM's reasons for the same kinds of points.
    assert inverse_geometric_model(OUTER + 0.01, 0.0, Z).reason.startswith("out of reach")
    assert "inside |a1 - a2|" in inverse_geometric_model(0.02, 0.01, Z).reason
    assert inverse_geometric_model(0.1, 0.0, Z).reason == "outside joint limits: theta2"
    # Behind the robot, θ1 is the limit: at (-0.5, 0) both elbows need |θ1| > 105°.
    assert not workspace_grid(Z, n=3, half_width=0.5).reachable[1, 0]


def test_the_singular_boundary_is_the_outer_circle(grid):
    reach = grid.reachable
    r = np.hypot(grid.X, grid.Y)[reach]
    det = grid.abs_det_J_R2[reach]
    assert np.allclose(det, A1 * A2 * grid.singularity_index[reach])
    # |det J| decreases to 0 as r → a1 + a2 (beyond θ2 = 90°, r = √(a1² + a2²)).
    order = np.argsort(r)
    outer_part = r[order] > math.hypot(A1, A2)
    assert np.all(np.diff(det[order][outer_part]) <= 1e-12)
    assert det.min() < 0.05 * A1 * A2 and r[det.argmin()] > OUTER - 0.01
    small = det < 0.2 * A1 * A2
    assert (r[small] > 0.97 * OUTER).all()
    # The inner edge (θ2 = ±150°) is not singular: |sin θ2| = 1/2 there.
    assert np.isclose(det[r < R_MIN + 0.005].min(), 0.5 * A1 * A2, rtol=0.05)
    # On the circle itself, every reachable point has det J = 0 (the generated model agrees).
    alpha = np.linspace(JOINTS[0].lower, JOINTS[0].upper, 50)
    batch = inverse_geometric_model_batch(OUTER * np.cos(alpha), OUTER * np.sin(alpha), Z)
    assert batch.within_limits.all()
    q = batch.q[0]
    ev = evaluate_batch(q)
    # acos near 1 turns the rounding of r into |θ2| ~ 1e-8, hence the tolerance.
    assert (ev["singularity_index"] < 1e-7).all()
    assert np.allclose(ev["det_J_R2"], 0.0, atol=1e-8)
    # And the grid's colour is the generated |det J_R2| of the reachable solution.
    q_grid = grid.q[0][reach]
    assert np.allclose(np.abs(evaluate_batch(q_grid)["det_J_R2"]), det, rtol=0, atol=1e-15)


def test_planes_outside_the_stroke_are_empty_and_say_why():
    for z, depth in ((0.05, "-70.0"), (-0.25, "230.0")):
        g = workspace_grid(z, n=21)
        assert not g.reachable.any() and g.in_reach.any()
        assert g.reason is not None and f"d3 = {depth} mm" in g.reason
        b = workspace_boundary(z)
        assert b.outline is None and b.elbows == {} and b.reason == g.reason
    assert workspace_grid(-0.02, n=5).reason is None  # d3 = 0, the top of the stroke
    with pytest.raises(ValueError, match="n:"):
        workspace_grid(Z, n=1)


def test_boundary_outline_encloses_the_reachable_region():
    b = workspace_boundary(Z, n=200)
    out = b.outline
    assert out is not None and b.reason is None
    assert np.array_equal(out[0], out[-1]) and np.allclose(out[:, 2], Z)
    x, y = out[:, 0], out[:, 1]
    area = 0.5 * np.sum(x[:-1] * y[1:] - x[1:] * y[:-1])
    assert area > 0  # counter-clockwise
    # The area from polar integration: at radius r the angle spans θ1 range + 2 β(r).
    u = np.linspace(0, JOINTS[1].upper, 20001)
    r = np.sqrt(A1**2 + A2**2 + 2 * A1 * A2 * np.cos(u))
    beta = np.arctan2(A2 * np.sin(u), A1 + A2 * np.cos(u))
    f = (JOINTS[0].upper - JOINTS[0].lower + 2 * beta) * r * np.gradient(r, u)
    exact = -np.sum(0.5 * (f[1:] + f[:-1]) * np.diff(u))
    assert math.isclose(area, exact, rel_tol=2e-3)
    # A fine grid covers the same area.
    g = workspace_grid(Z, n=401)
    cell = (g.x[1] - g.x[0]) * (g.y[1] - g.y[0])
    assert math.isclose(g.reachable.sum() * cell, exact, rel_tol=0.01)
    # Just inside each edge is reachable, just outside is not (skipping the corners).
    d = np.diff(out[:, :2], axis=0)
    mid = 0.5 * (out[1:, :2] + out[:-1, :2])
    normal = np.column_stack([d[:, 1], -d[:, 0]]) / np.hypot(d[:, 0], d[:, 1])[:, None]
    near_corner = np.zeros(len(d), bool)
    corners = np.flatnonzero(np.linalg.norm(np.diff(normal, axis=0), axis=1) > 0.2)
    for c in corners:
        near_corner[max(c - 2, 0) : c + 4] = True
    near_corner[:3] = near_corner[-3:] = True
    eps = 2e-4
    inside = inverse_geometric_model_batch(*(mid - eps * normal).T, Z).reachable
    outside = inverse_geometric_model_batch(*(mid + eps * normal).T, Z).reachable
    assert inside[~near_corner].all() and not outside[~near_corner].any()
    # The singular arc is on the outer circle; each elbow's outline is closed and reachable.
    assert np.allclose(np.hypot(*b.singular_arc[:, :2].T), OUTER)
    for e, elbow in enumerate(ELBOWS):
        poly = b.elbows[elbow]
        assert np.allclose(poly[0], poly[-1])
        q = inverse_geometric_model_batch(*poly[:, :2].T, Z).q[e]
        for j in (0, 1):  # on the edge of that elbow's ranges, to rounding
            assert (q[:, j] >= JOINTS[j].lower - 1e-6).all()
            assert (q[:, j] <= JOINTS[j].upper + 1e-6).all()
