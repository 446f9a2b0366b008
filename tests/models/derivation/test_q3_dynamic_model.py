"""Question 3: energies, H, gravity, Lagrange's τ and the course's B and C."""

from __future__ import annotations

import numpy as np
import sympy as sp
from hypothesis import given
from hypothesis import strategies as st

from models.derivation import symbols as s
from models.numeric.evaluate import evaluate
from tests.conftest import joint_speeds, joint_values

h = s.a1 * (s.m2 * s.lG2 + s.m3 * s.a2)


def test_kinetic_energies_of_each_body(derivation):
    t1, t2, t3, t4 = derivation.twice_T_bodies
    c2 = sp.cos(s.theta2)
    assert sp.expand(t1 - s.m1 * s.lG1**2 * s.theta1_d**2) == 0
    assert (
        sp.expand(
            t2
            - (
                s.m2 * (s.a1**2 + s.lG2**2 + 2 * s.a1 * s.lG2 * c2) * s.theta1_d**2
                + s.m2 * s.lG2**2 * s.theta2_d**2
                + 2 * s.m2 * (s.lG2**2 + s.a1 * s.lG2 * c2) * s.theta1_d * s.theta2_d
            )
        )
        == 0
    )
    assert (
        sp.expand(
            t3
            - (
                s.m3 * (s.a1**2 + s.a2**2 + 2 * s.a1 * s.a2 * c2) * s.theta1_d**2
                + s.m3 * s.a2**2 * s.theta2_d**2
                + s.m3 * s.d3_d**2
                + 2 * s.m3 * (s.a2**2 + s.a1 * s.a2 * c2) * s.theta1_d * s.theta2_d
            )
        )
        == 0
    )
    assert sp.expand(t4 - s.I4 * (s.theta1_d + s.theta2_d + s.theta4_d) ** 2) == 0


def test_H_is_the_hessian_of_T_and_depends_on_theta2_only(derivation):
    assert sp.expand(derivation.twice_T - (s.qd.T * derivation.H * s.qd)[0, 0]) == 0
    assert derivation.H.free_symbols & {s.theta1, s.d3, s.theta4} == set()
    assert derivation.H == derivation.H.T


def test_gravity_acts_on_d3_only(derivation):
    assert derivation.V == -s.m3 * s.g * s.d3
    assert derivation.G == sp.Matrix([0, 0, -s.m3 * s.g, 0])


def test_course_B_and_C(derivation):
    """B multiplies q̇_j² (centrifugal), C the products q̇_i q̇_j, i < j (Coriolis)."""
    sin2 = sp.sin(s.theta2)
    expected_b = sp.zeros(4, 4)
    expected_b[0, 1] = -h * sin2
    expected_b[1, 0] = h * sin2
    expected_c = sp.zeros(4, 6)
    expected_c[0, 0] = -2 * h * sin2
    assert sp.simplify(derivation.B - expected_b) == sp.zeros(4, 4)
    assert sp.simplify(derivation.C - expected_c) == sp.zeros(4, 6)


def test_tau_is_the_course_form(derivation):
    d = derivation
    rebuilt = d.H * s.qdd + d.B * d.qd_squared + d.C * d.qd_products + d.G
    assert sp.simplify(d.tau - rebuilt) == sp.zeros(4, 1)


def christoffel_velocity_matrix(H: sp.Matrix) -> sp.Matrix:
    """N(q, q̇) with N_ij = Σ_k c_ijk q̇_k, c_ijk the Christoffel symbols of H."""
    n = sp.zeros(4, 4)
    for i in range(4):
        for j in range(4):
            n[i, j] = sum(
                sp.Rational(1, 2)
                * (sp.diff(H[i, j], s.q[k]) + sp.diff(H[i, k], s.q[j]) - sp.diff(H[j, k], s.q[i]))
                * s.qd[k]
                for k in range(4)
            )
    return n


def test_H_dot_minus_2N_is_skew_symmetric(derivation):
    d = derivation
    n = christoffel_velocity_matrix(d.H)
    assert sp.simplify(n * s.qd - (d.B * d.qd_squared + d.C * d.qd_products)) == sp.zeros(4, 1)
    h_dot = s.time_derivative(d.H)
    skew = h_dot - 2 * n
    assert sp.simplify(skew + skew.T) == sp.zeros(4, 4)


@given(
    joint_values(),
    st.floats(0.1, 50),
    st.floats(0.1, 50),
    st.floats(0.01, 10),
    st.floats(1e-4, 1.0),
)
def test_H_is_symmetric_positive_definite(q, m1, m2, m3, i4):
    H = evaluate(q, params={"m1": m1, "m2": m2, "m3": m3, "I4": i4})["H"]
    assert np.allclose(H, H.T, atol=0)
    assert np.linalg.eigvalsh(H).min() > 0


def _acceleration(q, qd):
    r = evaluate(q, qd)
    return np.linalg.solve(r["H"], -(r["tau"]))  # τ at q̈ = 0 is the bias b(q, q̇)


def test_energy_is_conserved_along_a_free_motion():
    """Free motion (τ = 0) under gravity, RK4 over 0.4 s: T + V stays constant."""
    q = np.array([0.2, 1.0, 0.05, 0.0])
    qd = np.array([2.0, -3.0, 0.5, 4.0])
    dt = 2e-4

    def energy(q, qd):
        r = evaluate(q, qd)
        return r["T"] + r["V"]

    e0 = energy(q, qd)
    for _ in range(2000):
        k1q, k1v = qd, _acceleration(q, qd)
        k2q, k2v = qd + dt / 2 * k1v, _acceleration(q + dt / 2 * k1q, qd + dt / 2 * k1v)
        k3q, k3v = qd + dt / 2 * k2v, _acceleration(q + dt / 2 * k2q, qd + dt / 2 * k2v)
        k4q, k4v = qd + dt * k3v, _acceleration(q + dt * k3q, qd + dt * k3v)
        q = q + dt / 6 * (k1q + 2 * k2q + 2 * k3q + k4q)
        qd = qd + dt / 6 * (k1v + 2 * k2v + 2 * k3v + k4v)
    e1 = energy(q, qd)
    assert abs(e1 - e0) <= 1e-9 * abs(e0)
    assert not np.allclose(q, [0.2, 1.0, 0.05, 0.0])


@given(joint_values(), joint_speeds())
def test_T_is_the_sum_of_the_bodies_and_the_power_is_tau_times_qd(q, qd):
    r = evaluate(q, qd, qd)
    assert np.isclose(r["T"], r["T_bodies"].sum(), rtol=1e-12, atol=1e-12)
    assert np.isclose(r["T"], 0.5 * np.array(qd) @ r["H"] @ np.array(qd), rtol=1e-12, atol=1e-9)
    assert np.allclose(r["power"], r["tau"] * np.array(qd))
    terms = r["tau_terms"]
    assert np.allclose(sum(terms.values()), r["tau"], atol=1e-9)


def test_course_form_names_H_and_gives_back_lagrange_tau(derivation):
    from models.derivation.q3_dynamic_model import course_form, h_symbols

    d = derivation
    form = course_form(d.H, d.B, d.C, d.G)
    names = h_symbols()
    assert form[2] == names[2, 2] * s.d3_dd - s.m3 * s.g
    assert (
        form[3] == names[3, 0] * s.theta1_dd + names[3, 1] * s.theta2_dd + names[3, 3] * s.theta4_dd
    )
    back = form.subs({names[i, j]: d.H[i, j] for i in range(4) for j in range(4)})
    assert sp.simplify(back - d.tau) == sp.zeros(4, 1)
