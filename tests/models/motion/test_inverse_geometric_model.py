"""The inverse geometric model: round trips for both elbows, and the reasons for no solution."""

from __future__ import annotations

import math

import numpy as np
from hypothesis import assume, given

from models.motion.inverse_geometric_model import inverse_geometric_model
from models.numeric.evaluate import evaluate
from tests.conftest import joint_values


@given(joint_values())
def test_inverse_of_forward_is_identity_for_both_elbows(q):
    assume(abs(math.sin(q[1])) > 1e-4)
    a04 = evaluate(q)["A04"]
    x, y, z = a04[:3, 3]
    phi = math.atan2(a04[1, 0], a04[0, 0])
    result = inverse_geometric_model(x, y, z, phi)
    assert result.reason is None or result.reason.startswith("outside")
    assert {s.elbow for s in result.solutions} == {"right", "left"}
    elbow = "right" if q[1] > 0 else "left"
    same = result.solution(elbow)
    assert same is not None
    assert np.allclose(same.q[:3], q[:3], atol=1e-8)
    assert math.isclose(math.remainder(same.q[3] - q[3], 2 * math.pi), 0, abs_tol=1e-8)
    for sol in result.solutions:
        assert np.allclose(evaluate(sol.q)["A04"], a04, atol=1e-9)


def test_targets_out_of_reach_give_the_reason():
    far = inverse_geometric_model(0.7, 0.0, -0.1)
    assert (
        far.solutions == () and far.reason.startswith("out of reach") and "600.0 mm" in far.reason
    )
    near = inverse_geometric_model(0.01, 0.0, -0.1)
    assert near.solutions == () and "50.0 mm" in near.reason


def test_targets_outside_joint_limits_give_the_joint():
    high = inverse_geometric_model(0.3, 0.2, 0.1)  # above O0 by more than the stroke allows
    assert len(high.solutions) == 2 and high.feasible == ()
    assert high.reason == "outside joint limits: d3"
    behind = inverse_geometric_model(-0.5, -0.01, -0.1)
    assert "theta1" in behind.reason or behind.feasible
