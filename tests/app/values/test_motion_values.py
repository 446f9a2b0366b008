"""The motion panel values: gizmo targets, the workspace drawing and the cycle's plot data."""

from __future__ import annotations

import math

import numpy as np

from app.values.motion import cycle_state, cycle_values, gizmo_target, workspace_values
from models import evaluate, evaluate_batch
from models.motion.inverse_geometric_model import inverse_geometric_model


def test_a_reachable_gizmo_target_gives_joint_values_that_reach_it():
    result = gizmo_target(0.35, 0.2, -0.12, 0.4, "right", None)
    assert result["ok"] and result["elbow"] == "right"
    a04 = evaluate(result["q"])["A04"]
    assert np.allclose(a04[:3, 3], [0.35, 0.2, -0.12], atol=1e-12)
    assert math.isclose(math.atan2(a04[1, 0], a04[0, 0]), 0.4, abs_tol=1e-12)
    assert result["q"][1] > 0  # the right elbow has θ2 > 0


def test_an_unreachable_target_says_why_and_gives_no_pose():
    far = gizmo_target(0.7, 0.0, -0.1, 0.0, "left", None)
    assert far == {"ok": False, "reason": far["reason"], "notice": far["notice"]}
    assert far["reason"].startswith("out of reach")
    assert far["notice"] == {
        "key": "motion_unreachable_beyond",
        "values": {"distance": "700.0", "bound": "600.0"},
    }
    high = gizmo_target(0.35, 0.2, 0.05, 0.0, "right", None)  # above the top of the stroke
    assert not high["ok"] and "d3" in high["reason"]


def test_an_elbow_outside_its_limits_names_the_other_elbow():
    # Behind and to the side: only one elbow keeps θ1 within ±105°.
    for x, y in ((-0.2, 0.35), (-0.2, -0.35)):
        res = inverse_geometric_model(x, y, -0.1, 0.0)
        feasible = {s.elbow for s in res.feasible}
        if len(feasible) == 1:
            other = ({"right", "left"} - feasible).pop()
            result = gizmo_target(x, y, -0.1, 0.0, other, None)
            assert not result["ok"]
            assert f"the {feasible.pop()} elbow reaches it" in result["reason"]
            return
    raise AssertionError("no target with exactly one feasible elbow found")


def test_workspace_points_are_reachable_and_coloured_by_det_j():
    ws = workspace_values(-0.12, n=41)
    pts = ws["points"]
    assert len(pts) > 100 and ws["colours"].shape == (len(pts), 3)
    for x, y, z in pts[:: max(1, len(pts) // 40)]:
        assert inverse_geometric_model(x, y, z).feasible
    assert np.all(ws["abs_det_J_R2"] <= 0.325 * 0.275 + 1e-12)
    outer = np.argmax(np.hypot(pts[:, 0], pts[:, 1]))
    inner = np.argmin(np.abs(np.hypot(pts[:, 0], pts[:, 1]) - 0.45))
    assert ws["colours"][outer][0] > ws["colours"][outer][1]  # red near the stretched arm
    assert ws["colours"][inner][1] > ws["colours"][inner][0]  # green well inside


def test_workspace_outside_the_stroke_is_empty_with_a_reason():
    ws = workspace_values(0.1, n=21)
    assert len(ws["points"]) == 0 and ws["reason"]


def test_cycle_plot_data_are_the_batch_evaluation_of_the_trajectory():
    data = cycle_values()
    traj = data["trajectory"]
    batch = evaluate_batch(traj.q, traj.qd, traj.qdd)
    assert np.array_equal(data["tau"], batch["tau"])
    assert np.array_equal(data["T"], batch["T"])
    assert np.allclose(data["q_display"][:, 2], traj.q[:, 2] * 1000)
    assert data["cycle_time"] == traj.cycle_time > 0


def test_scrubbing_returns_the_exact_state_of_the_cycle():
    data = cycle_values()
    traj = data["trajectory"]
    q, qd, qdd = cycle_state(None, float(traj.t[17]))
    assert np.allclose(q, traj.q[17], atol=1e-12) and np.allclose(qd, traj.qd[17], atol=1e-9)
    assert np.allclose(qdd, traj.qdd[17], atol=1e-6)
