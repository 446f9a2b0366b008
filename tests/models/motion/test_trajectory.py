"""The pick-and-place cycle: limits, continuity, one evaluate_batch call, the energy balance."""

from __future__ import annotations

import math

import numpy as np
import pytest

import models.motion.trajectory as trajectory_module
from models import evaluate, evaluate_batch
from models.derivation.robot import DEFAULT_PARAMS, JOINTS
from models.motion.adept_cycle import ACROSS, LIFT, PICK, Cycle
from models.motion.quintic import LIMIT_FRACTION, MAX_ACCELERATION, MAX_SPEED, quintic_duration
from models.motion.trajectory import plan_pick_and_place, sample_cycle

LOWER = np.array([j.lower for j in JOINTS])
UPPER = np.array([j.upper for j in JOINTS])
SPEED = np.array(MAX_SPEED)
ACCEL = np.array(MAX_ACCELERATION)


@pytest.fixture(scope="module")
def cycle():
    return plan_pick_and_place(dt=0.001)


#: A crossing away from the symmetric default, so that θ2 moves as well and the
#: centrifugal and Coriolis terms do work (in the default cycle θ2 is constant).
OBLIQUE = Cycle(pick=(0.22, -0.30, -0.17), direction=(1.0, 0.8))


@pytest.fixture(scope="module")
def fine():
    """A fine sampling (≤ 0.1 ms) of the same plan, and its plot data."""
    c = plan_pick_and_place(dt=1e-4)
    return c, c.evaluate()


@pytest.fixture(scope="module", params=["centred", "oblique"])
def fine_any(request, fine):
    """The default cycle and the oblique one, finely sampled, with their plot data."""
    if request.param == "centred":
        return fine
    c = plan_pick_and_place(OBLIQUE, dt=1e-4)
    return c, c.evaluate()


def simpson(f, h):
    """Composite Simpson over an even number of uniform intervals of width h (axis 0)."""
    n = len(f) - 1
    assert n % 2 == 0 and n >= 2
    return h / 3 * (f[0] + f[-1] + 4 * f[1:-1:2].sum(axis=0) + 2 * f[2:-1:2].sum(axis=0))


def test_every_sample_is_within_the_position_speed_and_acceleration_limits(cycle, fine):
    for c in (cycle, fine[0]):
        assert ((c.q >= LOWER) & (c.q <= UPPER)).all()
        assert (np.abs(c.qd) <= LIMIT_FRACTION * SPEED * (1 + 1e-12)).all()
        assert (np.abs(c.qdd) <= LIMIT_FRACTION * ACCEL * (1 + 1e-12)).all()
    data = fine[1]
    assert not data.batch["outside_limits"].any() and not data.batch["over_speed_limits"].any()
    # Each segment's duration is the least the limits allow: some joint peaks at 95 % of one.
    c = fine[0]
    for seg, i0, i1 in zip(
        c.segments, c.boundary_indices[:-1], c.boundary_indices[1:], strict=True
    ):
        sampled = max(
            (np.abs(c.qd[i0 : i1 + 1]) / SPEED).max(), (np.abs(c.qdd[i0 : i1 + 1]) / ACCEL).max()
        )
        _, qd_peak, _ = seg.state(0.5)  # where p' peaks
        _, _, qdd_peak = seg.state((3 - math.sqrt(3)) / 6)  # where |p''| peaks
        peak = max((np.abs(qd_peak) / SPEED).max(), (np.abs(qdd_peak) / ACCEL).max())
        assert peak == pytest.approx(LIMIT_FRACTION, rel=1e-12)
        assert sampled == pytest.approx(LIMIT_FRACTION, rel=1e-5) and sampled <= peak
        assert seg.duration == quintic_duration(seg.dq)


def test_the_cycle_starts_and_ends_at_rest_at_the_same_pose(cycle):
    assert np.array_equal(cycle.q[0], cycle.q[-1])
    for a in (cycle.qd, cycle.qdd):
        assert np.array_equal(a[0], np.zeros(4)) and np.array_equal(a[-1], np.zeros(4))
    # At rest at every waypoint too (rest-to-rest segments).
    assert np.allclose(cycle.qd[cycle.boundary_indices], 0, atol=1e-15)
    assert cycle.waypoints[0].q == cycle.waypoints[-1].q


def test_the_cycle_time_is_the_sum_of_the_segments(cycle):
    durations = [s.duration for s in cycle.segments]
    assert math.isclose(cycle.cycle_time, math.fsum(durations), rel_tol=1e-15)
    assert cycle.t[0] == 0.0 and cycle.t[-1] == cycle.cycle_time
    assert np.array_equal(cycle.t[cycle.boundary_indices], cycle.boundaries)
    assert [s.t0 for s in cycle.segments] == list(cycle.boundaries[:-1])
    assert np.all(np.diff(cycle.t) > 0) and np.diff(cycle.t).max() <= 0.001 * (1 + 1e-9)
    assert len(cycle.segments) == 6 and cycle.n_samples == len(cycle.t)
    # The two crossings take the same time, and so do the four vertical moves.
    assert math.isclose(durations[1], durations[4], rel_tol=1e-12)
    assert np.allclose(durations[::3] + durations[2:4] + durations[5:], durations[0])
    assert 0.5 < cycle.cycle_time < 1.5


def test_the_waypoints_are_the_adept_cycle(cycle):
    ends = np.array([evaluate(w.q)["A04"][:3, 3] for w in cycle.waypoints])
    pick = np.array(PICK)
    assert np.allclose(ends[0], pick, atol=1e-12) and np.allclose(ends[-1], pick, atol=1e-12)
    steps = np.diff(ends, axis=0)
    assert np.allclose(steps[0], [0, 0, LIFT], atol=1e-12)
    assert np.allclose(steps[1], [0, ACROSS, 0], atol=1e-12)
    assert np.allclose(steps[2], [0, 0, -LIFT], atol=1e-12)
    assert np.allclose(steps[3:], -steps[2::-1], atol=1e-12)
    assert all(w.q[1] > 0 for w in cycle.waypoints)  # the right elbow throughout
    # The gripper keeps φ = 0 in R0 at every waypoint.
    for w in cycle.waypoints:
        a04 = evaluate(w.q)["A04"]
        assert math.isclose(math.atan2(a04[1, 0], a04[0, 0]), 0.0, abs_tol=1e-12)


def test_the_lifts_are_vertical_and_the_crossing_stays_in_the_workspace(fine):
    c, data = fine
    for k in (0, 2, 3, 5):
        i0, i1 = c.boundary_indices[k], c.boundary_indices[k + 1]
        assert np.allclose(data.E[i0 : i1 + 1, :2], data.E[i0, :2], atol=1e-12)
    r = np.hypot(data.E[:, 0], data.E[:, 1])
    assert r.min() > 0.39 and r.max() < 0.45  # joint-space path: an arc, not the chord
    assert np.abs(data.det_J_R2).min() > 0.9 * DEFAULT_PARAMS["a1"] * DEFAULT_PARAMS["a2"]


def test_q_and_qd_are_continuous(cycle):
    # Across every boundary, the exact profile has no jump in q, q̇ or q̈.
    for tb in cycle.boundaries[1:-1]:
        before = sample_cycle(cycle, tb - 1e-9)
        after = sample_cycle(cycle, tb + 1e-9)
        at = cycle.state_at(tb)
        for b, a, x, scale in zip(before, after, at, (1e-9, 1e-6, 1e-3), strict=True):
            assert np.allclose(b, x, atol=scale) and np.allclose(a, x, atol=scale)
    # On the samples: central differences of q give q̇, of q̇ give q̈. Inside a segment
    # (equal steps h) the error is at most h²/6 · max|f'''|; at a boundary, where the
    # steps differ and the jerk jumps, at most max(hl, hr)/2 · max|f''|.
    dq = np.abs([seg.dq for seg in cycle.segments])
    d = np.array([seg.duration for seg in cycle.segments])[:, None]
    jerk = (60 * dq / d**3).max(axis=0)  # |p'''| ≤ 60
    snap = (360 * dq / d**4).max(axis=0)  # |p''''| ≤ 360
    h = np.diff(cycle.t)
    hl, hr = h[:-1, None], h[1:, None]
    at_boundary = np.isin(np.arange(1, cycle.n_samples - 1), cycle.boundary_indices)[:, None]
    speed = (15 / 8 * dq / d).max(axis=0)  # |p'| ≤ 15/8
    accel = (10 / math.sqrt(3) * dq / d**2).max(axis=0)  # |p''| ≤ 10/√3
    for f, df, f1, f2, f3 in (
        (cycle.q, cycle.qd, speed, accel, jerk),
        (cycle.qd, cycle.qdd, accel, jerk, snap),
    ):
        central = (f[2:] - f[:-2]) / (hl + hr)
        bound = np.where(at_boundary, 0.5 * np.maximum(hl, hr) * f2, hl * hr / 6 * f3)
        assert (np.abs(central - df[1:-1]) <= bound + 1e-12).all()
        # No sample-to-sample jump larger than the derivative allows.
        assert (np.abs(np.diff(f, axis=0)) <= f1 * h[:, None] + 1e-15).all()


def test_state_at_is_exact_and_equals_the_samples(cycle):
    q, qd, qdd = cycle.state_at(cycle.t)
    assert np.allclose(q, cycle.q, rtol=0, atol=1e-14)
    assert np.allclose(qd, cycle.qd, rtol=0, atol=1e-12)
    assert np.allclose(qdd, cycle.qdd, rtol=0, atol=1e-9)
    assert cycle.state_at(0.3)[0].shape == (4,) and cycle.state_at([[0.1, 0.2]])[0].shape == (
        1,
        2,
        4,
    )
    assert np.array_equal(cycle.state_at(-1.0)[0], cycle.q[0])
    assert np.array_equal(cycle.state_at(cycle.cycle_time + 1)[0], cycle.q[-1])
    t = 0.3
    wrapped = cycle.state_at(t + 2 * cycle.cycle_time, wrap=True)
    assert all(
        np.allclose(w, x, atol=1e-9) for w, x in zip(wrapped, cycle.state_at(t), strict=True)
    )
    one = cycle.evaluate_at(t)
    ref = evaluate(*(a.tolist() for a in cycle.state_at(t)))
    assert np.array_equal(one["tau"], ref["tau"])


def test_plot_data_equal_one_evaluate_batch_call(cycle, monkeypatch):
    calls = []
    real = trajectory_module.evaluate_batch

    def counting(*args, **kwargs):
        calls.append(np.asarray(args[0]).shape)
        return real(*args, **kwargs)

    monkeypatch.setattr(trajectory_module, "evaluate_batch", counting)
    data = cycle.evaluate({"m3": 4.0})
    assert calls == [(cycle.n_samples, 4)]
    ref = evaluate_batch(cycle.q, cycle.qd, cycle.qdd, {**DEFAULT_PARAMS, "m3": 4.0})
    assert np.array_equal(data.t, cycle.t) and np.array_equal(data.q, cycle.q)
    assert np.array_equal(data.qd, cycle.qd) and np.array_equal(data.qdd, cycle.qdd)
    for name in ("tau", "det_J_R2", "singularity_index", "T", "V", "power"):
        assert np.array_equal(getattr(data, name), ref[name]), name
    for term in ("inertial", "centrifugal", "coriolis", "gravity"):
        assert np.array_equal(data.tau_terms[term], ref["tau_terms"][term]), term
    assert np.array_equal(data.E, ref["A04"][:, :3, 3])
    assert np.allclose(sum(data.tau_terms.values()), data.tau, atol=1e-12)
    assert np.array_equal(data.boundaries, cycle.boundaries)
    assert data.cycle_time == cycle.cycle_time
    assert data.q.shape == data.tau.shape == data.power.shape == (cycle.n_samples, 4)
    assert data.T.shape == data.det_J_R2.shape == (cycle.n_samples,)


def test_energy_balance_over_each_segment_and_the_whole_cycle(fine_any):
    c, data = fine_any
    power = data.power.sum(axis=1)
    energy = data.T + data.V
    total_work = total_abs = 0.0
    vertical_checked = 0
    for seg, i0, i1 in zip(
        c.segments, c.boundary_indices[:-1], c.boundary_indices[1:], strict=True
    ):
        h = seg.duration / (i1 - i0)
        work = simpson(power[i0 : i1 + 1], h)
        gross = simpson(np.abs(power[i0 : i1 + 1]), h)
        change = energy[i1] - energy[i0]
        total_work += work
        total_abs += gross
        assert abs(work - change) <= 1e-6 * max(abs(change), gross), seg.name
        if abs(change) > 0.1:  # the vertical moves: ΔV = ∓ m3 g · 25 mm
            vertical_checked += 1
            assert math.isclose(work, change, rel_tol=1e-6)
            assert math.isclose(
                abs(change), DEFAULT_PARAMS["m3"] * DEFAULT_PARAMS["g"] * LIFT, rel_tol=1e-9
            )
    assert vertical_checked == 4
    # Over the whole cycle ΔT + ΔV = 0 (same pose, at rest): normalised by ∫|τ·q̇| dt.
    assert energy[-1] - energy[0] == pytest.approx(0.0, abs=1e-12)
    assert abs(total_work) <= 1e-6 * total_abs


def test_energy_balance_mid_segment_where_the_kinetic_energy_peaks(fine_any):
    # From rest to the middle of each segment, ΔT ≠ 0: the exact profile on its own grid.
    c = fine_any[0]
    for seg in c.segments:
        t = seg.t0 + np.linspace(0.0, 0.5 * seg.duration, 1001)
        q, qd, qdd = c.state_at(t)
        ev = evaluate_batch(q, qd, qdd, c.params)
        work = simpson(ev["power"].sum(axis=1), t[1] - t[0])
        change = ev["T"][-1] + ev["V"][-1] - ev["T"][0] - ev["V"][0]
        assert ev["T"][-1] > 1e-3
        assert math.isclose(work, change, rel_tol=1e-6), seg.name
    if c.waypoints[0].position != PICK:  # the oblique cycle exercises the whole model
        assert np.ptp(c.q[:, 1]) > 0.3
        terms = fine_any[1].tau_terms
        assert np.abs(terms["coriolis"]).max() > 1 and np.abs(terms["centrifugal"]).max() > 1


def test_unreachable_picks_give_the_reason():
    with pytest.raises(ValueError, match=r"out of reach: .* beyond a1 \+ a2"):
        plan_pick_and_place(Cycle(pick=(0.7, 0.0, -0.17)))
    with pytest.raises(ValueError, match=r"out of reach: .* inside \|a1 - a2\|"):
        plan_pick_and_place(Cycle(pick=(0.02, -0.01, -0.17), across=0.02, direction=(1, 0)))
    with pytest.raises(ValueError, match="d3"):
        plan_pick_and_place(Cycle(pick=(0.4, -0.15, 0.0)))  # above the top of the stroke
    with pytest.raises(ValueError, match=r"above place at .*: the right elbow .*theta1"):
        plan_pick_and_place(Cycle(pick=(0.3, -0.3, -0.17), direction=(-1, 0), across=0.6))
    for cycle in (Cycle(elbow="up"), Cycle(lift=0.0)):
        with pytest.raises(ValueError):
            plan_pick_and_place(cycle)
    for bad in ({"dt": 0.0}, {"fraction": 1.5}):
        with pytest.raises(ValueError):
            plan_pick_and_place(**bad)


def test_the_left_elbow_mirrors_the_right(cycle):
    left = plan_pick_and_place(
        Cycle(elbow="left", pick=(0.4, 0.1525, -0.17), direction=(0, -1)), dt=0.001
    )
    assert all(w.q[1] < 0 for w in left.waypoints)
    assert math.isclose(left.cycle_time, cycle.cycle_time, rel_tol=1e-12)
    assert np.allclose(left.q[:, 0], -cycle.q[:, 0]) and np.allclose(left.q[:, 1], -cycle.q[:, 1])
