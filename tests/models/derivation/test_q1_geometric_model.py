"""Question 1: the DH transforms, their products, the q = 0 check and the θ3 remark."""

from __future__ import annotations

import numpy as np
import sympy as sp

from models.derivation import symbols as s
from models.derivation.derive import derive
from models.derivation.q1_geometric_model import dh_transform, rot_x, rot_z, trans
from models.derivation.robot import DEFAULT_PARAMS, dh_table
from models.numeric.evaluate import evaluate


def test_each_A_i_follows_the_standard_dh_formula(derivation):
    for row, a in zip(dh_table(), derivation.A, strict=True):
        formula = rot_z(row.theta) * trans(z=row.d) * trans(x=row.a) * rot_x(row.alpha)
        assert sp.simplify(a - formula) == sp.zeros(4, 4)


def test_A04_is_the_product_written_with_sums_of_angles(derivation):
    expected = sp.Matrix(
        [
            [
                sp.cos(s.theta1 + s.theta2 + s.theta4),
                sp.sin(s.theta1 + s.theta2 + s.theta4),
                0,
                s.a1 * sp.cos(s.theta1) + s.a2 * sp.cos(s.theta1 + s.theta2),
            ],
            [
                sp.sin(s.theta1 + s.theta2 + s.theta4),
                -sp.cos(s.theta1 + s.theta2 + s.theta4),
                0,
                s.a1 * sp.sin(s.theta1) + s.a2 * sp.sin(s.theta1 + s.theta2),
            ],
            [0, 0, -1, s.d4 - s.d3],
            [0, 0, 0, 1],
        ]
    )
    assert derivation.A04 == expected
    product = derivation.A[0] * derivation.A[1] * derivation.A[2] * derivation.A[3]
    assert sp.simplify(product - expected) == sp.zeros(4, 4)


def test_configuration_zero_gives_the_exercise_check(derivation):
    """Question 1(b): at q = 0 the gripper is at (a1 + a2, 0, d4), x4 = x0, z4 = -z0."""
    at_zero = derivation.A04.subs({x: 0 for x in s.q})
    assert at_zero == sp.Matrix(
        [[1, 0, 0, s.a1 + s.a2], [0, -1, 0, 0], [0, 0, -1, s.d4], [0, 0, 0, 1]]
    )
    numeric = evaluate([0.0, 0.0, 0.0, 0.0])["A04"]
    assert np.allclose(numeric[:3, 3], [0.600, 0.0, -0.020], atol=1e-15)
    assert DEFAULT_PARAMS["d4"] * 1000 == -20


def test_theta3_half_pi_redraws_R3_but_leaves_A04_unchanged():
    zero, half = derive(0), derive(sp.pi / 2)
    assert sp.simplify(half.A04 - zero.A04) == sp.zeros(4, 4)
    # x3 is now collinear with y2, as the NB says.
    x3_in_r2 = half.A[2][:3, 0]
    assert x3_in_r2 == sp.Matrix([0, 1, 0])
    assert half.A0[2] != zero.A0[2]


def test_dh_transform_rejects_nothing_symbolic_and_is_rigid(derivation):
    for a in derivation.A:
        r = a[:3, :3]
        assert sp.simplify(r.T * r) == sp.eye(3)
        assert sp.simplify(r.det()) == 1
    assert dh_transform(dh_table()[0])[3, :] == sp.Matrix([[0, 0, 0, 1]])
