"""Forward dynamics: against pinocchio's aba, inverse of models.evaluate's τ, batch = loop,
and the same bad-input ValueErrors as evaluate."""

from __future__ import annotations

import numpy as np
import pinocchio as pin
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from models import evaluate
from models.derivation.robot import DEFAULT_PARAMS, JOINTS
from models.numeric.dynamics import (
    constrained_accelerations,
    forward_dynamics,
    forward_dynamics_batch,
    inelastic_impact,
    mass_and_bias,
    mass_and_bias_batch,
)
from tests.conftest import joint_speeds, joint_values
from tests.support.pinocchio_model import build_model

TOL = 1e-9
efforts = st.lists(st.floats(-50.0, 50.0, allow_nan=False), min_size=4, max_size=4)
scaled_params = st.one_of(
    st.none(),
    st.fixed_dictionaries(
        {n: st.floats(0.5, 2.0).map(lambda k, v=v: k * v) for n, v in DEFAULT_PARAMS.items()}
    ),
)


@settings(max_examples=60, deadline=None)
@given(q=joint_values(), qd=joint_speeds(), tau=efforts, params=scaled_params)
def test_forward_dynamics_equals_pinocchio_aba(q, qd, tau, params) -> None:
    model, _ = build_model(params)
    data = model.createData()
    expected = pin.aba(model, data, np.array(q), np.array(qd), np.array(tau))
    np.testing.assert_allclose(forward_dynamics(q, qd, tau, params), expected, rtol=0, atol=TOL)


@settings(max_examples=60, deadline=None)
@given(q=joint_values(), qd=joint_speeds(), tau=efforts)
def test_tau_to_qdd_to_tau_is_the_identity(q, qd, tau) -> None:
    qdd = forward_dynamics(q, qd, tau)
    back = np.asarray(evaluate(q, qd, qdd.tolist())["tau"])
    np.testing.assert_allclose(back, tau, rtol=0, atol=TOL)


def test_batch_equals_a_loop() -> None:
    rng = np.random.default_rng(3)
    lower = np.array([j.lower for j in JOINTS])
    upper = np.array([j.upper for j in JOINTS])
    Q = rng.uniform(lower, upper, (50, 4))
    Qd = rng.uniform(-3, 3, (50, 4))
    Tau = rng.uniform(-30, 30, (50, 4))
    params = {"m3": 4.0, "a2": 0.3}
    batch = forward_dynamics_batch(Q, Qd, Tau, params)
    H, b = mass_and_bias_batch(Q, Qd, params)
    assert batch.shape == (50, 4) and H.shape == (50, 4, 4) and b.shape == (50, 4)
    for k in range(50):
        np.testing.assert_allclose(
            batch[k], forward_dynamics(Q[k], Qd[k], Tau[k], params), atol=1e-12
        )
        h1, b1 = mass_and_bias(Q[k], Qd[k], params)
        np.testing.assert_allclose(H[k], h1, atol=1e-12)
        np.testing.assert_allclose(b1, b[k], atol=1e-12)


def test_mass_and_bias_are_evaluate_s_H_and_tau_at_rest_acceleration() -> None:
    q, qd = [0.2, -0.7, 0.12, 1.0], [1.0, -2.0, 0.3, 0.5]
    h, b = mass_and_bias(q, qd)
    r = evaluate(q, qd)
    np.testing.assert_allclose(h, r["H"], atol=1e-12)
    np.testing.assert_allclose(b, r["tau"], atol=1e-12)  # τ at q̈ = 0


@pytest.mark.parametrize(
    ("call", "message"),
    [
        (lambda: forward_dynamics([0, 0, 0], None, None), r"^q: expected 4 numbers"),
        (lambda: forward_dynamics(None, None, None), r"^q: required"),
        (lambda: forward_dynamics([0, 0, 0, 0], [0, 0, float("nan"), 0], None), r"^qd: every"),
        (lambda: forward_dynamics([0, 0, 0, 0], None, [0, "x", 0, 0]), r"^tau: expected numbers"),
        (lambda: forward_dynamics([0] * 4, None, None, {"m1": -1.0}), r"^params\.m1: must be"),
        (lambda: forward_dynamics([0] * 4, None, None, {"mass": 1.0}), r"^params: unknown"),
        (lambda: forward_dynamics_batch(np.zeros((3, 3)), None, None), r"^Q: expected shape"),
        (
            lambda: forward_dynamics_batch(np.zeros((3, 4)), np.zeros((2, 4)), None),
            r"^Qd: expected 3",
        ),
        (
            lambda: forward_dynamics_batch(np.zeros((3, 4)), None, [[np.inf] * 4] * 3),
            r"^Tau: every",
        ),
    ],
)
def test_bad_input_raises_the_errors_evaluate_raises(call, message) -> None:
    with pytest.raises(ValueError, match=message):
        call()


def test_a_locked_joint_stays_at_rest_and_the_others_obey_the_reduced_system() -> None:
    q, qd, tau = [0.4, 0.9, 0.21, 0.0], [1.0, -1.0, 0.0, 2.0], np.array([3.0, -2.0, 0.0, 0.1])
    h, b = mass_and_bias(q, qd)
    qdd, reaction = constrained_accelerations(h, b, tau, {2})
    assert qdd[2] == 0.0
    np.testing.assert_allclose(h @ qdd + b, tau + reaction, atol=1e-12)  # H q̈ + b = τ + λ
    assert reaction[[0, 1, 3]].tolist() == [0.0, 0.0, 0.0]
    assert reaction[2] < 0  # the stop at the end of the stroke (210 mm) holds the quill up


def test_an_inelastic_impact_stops_the_joint_conserves_the_other_momenta_and_loses_energy() -> None:
    q, qd = [1.8, 0.5, 0.1, 0.3], np.array([2.0, -1.0, 0.2, 1.5])
    h, _ = mass_and_bias(q, qd)
    after = inelastic_impact(h, qd, {0})
    assert after[0] == 0.0
    # The impulse acts along joint 1 only: the momenta p = H q̇ of the other joints are kept.
    np.testing.assert_allclose((h @ after)[1:], (h @ qd)[1:], atol=1e-12)
    assert 0.5 * after @ h @ after < 0.5 * qd @ h @ qd


@settings(max_examples=40, deadline=None)
@given(q=joint_values(), v=st.lists(st.floats(-1.0, 1.0), min_size=4, max_size=4))
def test_generated_joint_rates_solve_the_reduced_jacobian(q, v) -> None:
    """q̇ = adj(J) V / det J (generated) equals a numerical solve of J q̇ = V, rows vx vy vz ωz."""
    from models.numeric import _generated_dynamics as gen
    from models.numeric.validate import param_values

    jac = np.asarray(evaluate(q)["J_R0"])[[0, 1, 2, 5], :]
    if abs(np.linalg.det(jac)) < 1e-4:
        return  # near θ2 = 0 both sides blow up; the saturation tests cover it
    expected = np.linalg.solve(jac, v)
    got = np.array(gen.joint_rates(*q, *v, *param_values(None)))
    np.testing.assert_allclose(got, expected, rtol=1e-9, atol=1e-9)
