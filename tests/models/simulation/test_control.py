"""The control scenario told truly: the ordering of the controllers by joint and in one
unit, PD with and without gravity compensation, and an error estimate that bounds the error."""

from __future__ import annotations

import math
from dataclasses import replace

import numpy as np
import pytest

from models.derivation.robot import PARAMETERS
from models.simulation import scenarios as sc
from models.simulation.inputs import CONTROL
from models.simulation.integrators import Options


@pytest.fixture(scope="module")
def runs() -> dict[str, dict]:
    quick = Options(estimate_error=False)
    return {
        "ct": sc.control(tracking=replace(CONTROL, controller="computed_torque"), options=quick),
        "pd": sc.control(tracking=replace(CONTROL, controller="pd"), options=quick),
        "pd_gravity": sc.control(tracking=replace(CONTROL, controller="pd_gravity"), options=quick),
        "ct_payload": sc.control(
            tracking=replace(CONTROL, controller="computed_torque", payload=3.0), options=quick
        ),
    }


def test_computed_torque_with_the_exact_model_is_best_on_every_joint(runs) -> None:
    exact = runs["ct"]["tracking_error_max"]
    for other in ("pd", "pd_gravity", "ct_payload"):
        assert np.all(runs[other]["tracking_error_max"] > 100 * exact)


def test_pd_and_computed_torque_with_a_payload_each_lose_on_two_joints(runs) -> None:
    """By joint (each in its own unit): PD is worse on θ1 and θ2, computed torque with an
    unknown 3 kg is worse on d3 and θ4. Neither is better on all joints."""
    pd, wrong = runs["pd"]["tracking_error_max"], runs["ct_payload"]["tracking_error_max"]
    assert pd[0] > wrong[0] and pd[1] > wrong[1]
    assert wrong[2] > pd[2] and wrong[3] > pd[3]


def test_in_one_unit_e_strays_least_under_computed_torque(runs) -> None:
    """The distance of E from its reference (m): CT < CT with 3 kg unknown < PD."""
    e = {k: r["tracking_error_E_max"] for k, r in runs.items()}
    assert e["ct"] < 1e-5 < e["ct_payload"] < e["pd"]


def test_pd_without_gravity_compensation_has_the_static_offset_g_over_kp(runs) -> None:
    pd = runs["pd"]
    kp = pd["gains"]["Kp"]
    g = PARAMETERS["g"].default
    assert pd["gravity_compensation"] is False and "without gravity" in pd["controller_law"]
    # H33 = m3 (the quill's inertia along z0), so G3 / (H33 Kp) = −g / Kp: −2.5 mm at 10 Hz.
    assert pd["static_offset"][2] == pytest.approx(-g / kp, rel=1e-9)
    assert -g / kp == pytest.approx(-2.48e-3, abs=1e-5)
    np.testing.assert_allclose(np.delete(pd["static_offset"], 2), 0.0, atol=1e-12)


def test_gravity_compensation_removes_the_offset_and_halves_the_quill_error(runs) -> None:
    pd, comp = runs["pd"], runs["pd_gravity"]
    assert comp["gravity_compensation"] is True
    np.testing.assert_allclose(comp["static_offset"], 0.0, atol=1e-15)
    assert comp["tracking_error_max"][2] < 0.5 * pd["tracking_error_max"][2]
    # The revolute joints carry no gravity: the same motion.
    np.testing.assert_allclose(comp["q"][:, [0, 1, 3]], pd["q"][:, [0, 1, 3]], atol=1e-12)


def test_with_an_unknown_payload_the_offset_is_the_missing_weight() -> None:
    out = sc.control(
        tracking=replace(CONTROL, controller="pd_gravity", payload=3.0),
        options=Options(estimate_error=False),
    )
    kp = out["gains"]["Kp"]
    m3 = PARAMETERS["m3"].default
    h33 = m3  # the controller's model
    assert out["static_offset"][2] == pytest.approx(-3.0 * 9.81 / (h33 * kp), rel=1e-3)


def test_the_rk4_error_estimate_bounds_the_error_of_the_run() -> None:
    """Against the same run at h/4: the estimate, from the order observed at h, 2h and 4h,
    is within a factor 3 of the actual error (a fixed order 4 made it 5× too small)."""
    run = sc.control(duration=0.5)
    ref = sc.control(duration=0.5, options=Options(step=0.25e-3, estimate_error=False))
    actual = float(
        np.max(np.abs(np.concatenate([run["q"] - ref["q"], run["qd"] - ref["qd"]], axis=1)))
    )
    report = run["integration"]
    estimate = report["error_estimate"]
    assert report["error_order"] is not None and 0.5 < report["error_order"] < 4.5
    assert "observed" in report["error_method"]
    assert actual / 3 <= estimate <= 3 * actual
    assert math.isfinite(estimate)
