"""Question 2: ω, V_E, the Jacobian in R0 and R2, its determinant and the singular set."""

from __future__ import annotations

import math

import numpy as np
import sympy as sp
from hypothesis import given

from models.derivation import symbols as s
from models.numeric.evaluate import evaluate
from tests.conftest import joint_speeds, joint_values


def test_angular_velocity_is_the_sum_about_z0(derivation):
    assert derivation.omega_4 == sp.Matrix([0, 0, s.theta1_d + s.theta2_d + s.theta4_d])


def test_jacobian_in_R2_is_the_exercise_matrix(derivation):
    expected = sp.Matrix(
        [
            [s.a1 * sp.sin(s.theta2), 0, 0, 0],
            [-s.a1 * sp.cos(s.theta2) - s.a2, -s.a2, 0, 0],
            [0, 0, 1, 0],
            [0, 0, 0, 0],
            [0, 0, 0, 0],
            [-1, -1, 0, -1],
        ]
    )
    assert sp.simplify(derivation.J_R2 - expected) == sp.zeros(6, 4)


def test_determinants_differ_in_sign_between_frames(derivation):
    assert derivation.det_J_R2 == s.a1 * s.a2 * sp.sin(s.theta2)
    assert derivation.det_J_R0 == -s.a1 * s.a2 * sp.sin(s.theta2)


def test_singular_set_is_theta2_zero_mod_pi(derivation):
    assert derivation.singular_theta2 == sp.FiniteSet(-sp.pi, 0, sp.pi)


@given(joint_values(), joint_speeds())
def test_jacobian_equals_finite_difference_of_the_pose(q, qd):
    """J q̇ equals the derivative of E's position and orientation (central differences)."""
    h = 1e-6
    q = np.array(q)
    qd = np.array(qd) / 10.0
    plus = evaluate(q + h * qd)["A04"]
    minus = evaluate(q - h * qd)["A04"]
    v_fd = (plus[:3, 3] - minus[:3, 3]) / (2 * h)
    r_dot = (plus[:3, :3] - minus[:3, :3]) / (2 * h)
    w_hat = r_dot @ evaluate(q)["A04"][:3, :3].T
    w_fd = np.array([w_hat[2, 1], w_hat[0, 2], w_hat[1, 0]])
    r = evaluate(q, qd)
    assert np.allclose(r["J_R0"] @ qd, np.concatenate([v_fd, w_fd]), atol=1e-6)
    assert np.allclose(r["v_E"], v_fd, atol=1e-6)
    assert np.allclose(r["omega_4"], w_fd, atol=1e-6)


@given(joint_values())
def test_jacobian_in_R2_is_R0_rotated(q):
    r = evaluate(q)
    r02 = (r["A"][0] @ r["A"][1])[:3, :3]
    assert np.allclose(r["J_R2"][:3], r02.T @ r["J_R0"][:3], atol=1e-12)
    assert np.allclose(r["J_R2"][3:], r02.T @ r["J_R0"][3:], atol=1e-12)
    reduced = r["J_R2"][[0, 1, 2, 5]]
    assert math.isclose(np.linalg.det(reduced), r["det_J_R2"], abs_tol=1e-12)
    assert math.isclose(r["det_J_R2"], -r["det_J_R0"], abs_tol=1e-15)


def test_stretched_arm_is_flagged_singular():
    assert evaluate([0.3, 0.0, 0.1, 0.2])["singular"] is True
    assert evaluate([0.3, 0.2, 0.1, 0.2])["singular"] is False
    assert evaluate([0.3, math.pi, 0.1, 0.2])["singular"] is True
