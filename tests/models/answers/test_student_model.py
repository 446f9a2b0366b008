""" "Run my model": a student's τ₁…τ₄ split into H and b, and run beside the true model."""

from __future__ import annotations

import numpy as np
import pytest
import sympy as sp

from models.answers import student_model as sm
from models.derivation import symbols as s
from models.derivation.derive import derive
from models.numeric.dynamics import mass_and_bias
from tests.support.run_model import RIGHT, RIGHT_EXPANDED, printed_tau


def zero(m: sp.Matrix) -> bool:
    return all(sp.simplify(e) == 0 for e in m)


@pytest.mark.parametrize("texts", [RIGHT, RIGHT_EXPANDED], ids=["names", "expanded"])
def test_the_right_tau_gives_the_true_model_exactly(texts: list[str]) -> None:
    d = derive()
    model = sm.read_model(texts)
    assert zero(model.H - d.H)
    no_acceleration = {x: 0 for x in s.qdd}
    b = d.tau.xreplace(no_acceleration).xreplace({s.g: 0})
    assert zero(model.b - b)
    assert model.held == () and model.notes == frozenset()
    truth = sm.true_model()
    assert zero(truth.H - d.H) and zero(truth.b - b)


def test_the_printed_tau_reads_theta3_as_zero_and_holds_d3() -> None:
    model = sm.read_model(printed_tau())
    assert model.held == (2,)  # τ₃ = H33 θ̈3 − m3 g: θ̈3 is 0, so nothing gives d̈3
    assert "theta3_derivative" in model.notes
    d = derive()
    # B₁₂ and C₁₁₂ with the wrong sign: b₁ differs from the true one by exactly that.
    k = s.a1 * sp.sin(s.theta2) * (s.m2 * s.lG2 + s.m3 * s.a2)
    true_b1 = d.tau[0].xreplace({x: 0 for x in s.qdd})
    expected = 2 * k * (s.theta2_d**2 + 2 * s.theta1_d * s.theta2_d)
    assert sp.simplify(model.b[0] - true_b1 - expected) == 0


def test_the_printed_tau_drifts_and_the_true_model_conserves_energy() -> None:
    q0 = (0.0, 0.0, 0.1, 0.0)
    printed = sm.run_beside_true(sm.read_model(printed_tau()), q0, None, cpu_seconds=10)
    right = sm.run_beside_true(sm.read_model(RIGHT), q0, None, cpu_seconds=10)
    assert printed.default_qd and printed.qd0 == sm.DEFAULT_QD
    assert len(printed.t) == sm.SAMPLES and printed.stopped_student is None
    e0 = printed.energy_true[0]
    # T₀ = ½ q̇ᵀ H q̇ with the true H at the start, the same for both runs.
    h, _ = mass_and_bias(q0, sm.DEFAULT_QD, sm.PARAMS)
    qd = np.array(sm.DEFAULT_QD)
    assert e0 == pytest.approx(0.5 * qd @ h @ qd, rel=1e-12)
    assert printed.drift_true < 1e-7 * e0
    assert printed.drift_student > 0.1 * e0 and not printed.conserves
    # The energy the wrong model creates is the work of the efforts that make the arm
    # follow it: the balance ΔT = W holds along the run.
    assert np.allclose(printed.energy_student - e0, printed.work, atol=1e-6 * e0)
    assert right.conserves and right.drift_student < 1e-7 * e0
    assert np.allclose(right.energy_student, right.energy_true, atol=1e-7 * e0)


def test_a_given_velocity_is_kept_and_a_stiff_model_stops_within_its_budget() -> None:
    model = sm.read_model(printed_tau())
    c = sm.run_beside_true(model, (0.3, 1.0, 0.1, 0.2), (0.5, -1.0, 0.0, 2.0), cpu_seconds=10)
    assert not c.default_qd and c.qd0 == (0.5, -1.0, 0.0, 2.0)
    tiny = sm.run_beside_true(model, (0.3, 1.0, 0.1, 0.2), (50, -80, 0, 0), cpu_seconds=0.02)
    assert tiny.stopped_student is not None or tiny.stopped_true is not None
    assert len(tiny.t) < sm.SAMPLES


@pytest.mark.parametrize(
    ("texts", "kind", "row"),
    [
        (["a1 c1 +", "0", "0", "0"], "unreadable", 0),
        (["0", "__import__('os')", "0", "0"], "unreadable", 1),
        (["0", "0", "B12 th1d^2", "0"], "unreadable", 2),
        (["0", "0", "0", "th1dd^2"], "not_affine", 3),
        (["0", "0", "0", "x1"], "unreadable", 3),
    ],
)
def test_text_that_cannot_make_a_model_is_refused(texts: list[str], kind: str, row: int) -> None:
    with pytest.raises(sm.ModelError) as info:
        sm.read_model(texts)
    assert (info.value.kind, info.value.row) == (kind, row)
    if kind == "unreadable":
        assert info.value.notation_error is not None


def test_a_singular_h_is_refused_before_any_run() -> None:
    model = sm.read_model(["th1dd + th2dd", "th1dd + th2dd", "m3 d3dd", "I4 th4dd"])
    with pytest.raises(sm.ModelError) as info:
        sm.run_beside_true(model, (0.0, 0.5, 0.0, 0.0), None)
    assert info.value.kind == "singular"
    with pytest.raises(sm.ModelError):
        sm.run_beside_true(sm.read_model(["0", "0", "0", "0"]), (0.0, 0.5, 0.0, 0.0), None)
