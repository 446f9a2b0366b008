"""The dynamic model run: energy, stops, control, statics and resolved rate, through the
model and through POST /api/simulate and ``scara-lab simulate``."""

from __future__ import annotations

import json
import math
from dataclasses import replace

import numpy as np
import pytest
from fastapi.testclient import TestClient

from app.api.main import create_app
from app.cli import run_simulate
from app.requests import MAX_DURATION, MAX_SAMPLES
from models import evaluate, evaluate_batch
from models.derivation.robot import JOINTS
from models.simulation import scenarios as sc
from models.simulation.inputs import CONTROL, TORQUE
from models.simulation.integrators import Options

client = TestClient(create_app())
MAX_SPEED = np.array([j.max_speed for j in JOINTS])


def post(body: dict) -> dict:
    r = client.post("/api/simulate", json=body)
    assert r.status_code == 200, r.text
    return r.json()


# ---- free motion ------------------------------------------------------------------------------
FREE = {"scenario": "free", "q0": [0.3, 1.0, 0.1, 0.0], "qd0": [0.6, -1.0, 0.05, 2.0]}


def test_free_motion_without_stops_conserves_energy_through_the_api_at_default_settings() -> None:
    """DOP853 at the default rtol = atol = 1e-10: relative drift of T + V ≤ 1e-6 over 2 s."""
    out = post({**FREE, "duration": 2.0, "params": {"g": 0}})
    assert out["integration"]["method"] == "DOP853"
    assert (out["integration"]["rtol"], out["integration"]["atol"]) == (1e-10, 1e-10)
    assert out["integration"]["contacts"] == []  # no stop reached on this motion
    energy = np.add(out["T"], out["V"])
    assert np.max(np.abs(energy - energy[0])) / abs(energy[0]) <= 1e-6
    assert out["t"][-1] == 2.0 and len(out["t"]) == 401


def test_free_motion_with_gravity_conserves_energy_until_the_quill_hits_its_stop() -> None:
    out = sc.free([0.3, 1.0, 0.01, 0.0], [0.5, -0.5, 0.0, 1.0], duration=1.0)
    first = out["integration"]["contacts"][0]
    assert (first["joint"], first["side"], first["kind"]) == ("d3", "upper", "impact")
    # d3 = 0.01 + g t²/2 reaches 0.21 m at t = √(2·0.20/g).
    assert first["t"] == pytest.approx(math.sqrt(2 * 0.20 / 9.81), rel=1e-8)
    energy = out["T"] + out["V"]
    before = out["t"] < first["t"]
    assert np.ptp(energy[before]) <= 1e-6 * np.max(np.abs(energy))
    # The impact takes the quill's kinetic energy m3 v²/2 = m3 g d: lost, and reported.
    assert first["energy_lost"] == pytest.approx(2.19 * 9.81 * 0.20, rel=1e-6)
    assert np.all(out["q"][:, 2] <= JOINTS[2].upper + 1e-12)


@pytest.mark.parametrize("method", ["DOP853", "rk4"])
def test_energy_balance_with_stops_closes_the_work_and_the_energy_lost(method: str) -> None:
    """T + V − (T + V)₀ = W − E_lost along a motion with several contacts and releases."""
    # A step from t = 0: a jump of τ within the motion would cost RK4 its order there.
    out = sc.torque(
        [0.3, 1.0, 0.1, 0.0],
        [1.5, -2.0, 0.2, 3.0],
        2.0,
        replace(TORQUE, joint=1, profile="step", amplitude=-8.0, start=0.0),
        options=Options(method=method),
    )
    kinds = {c["kind"] for c in out["integration"]["contacts"]}
    assert kinds == {"impact", "release"}
    balance = out["T"] + out["V"] - (out["T"][0] + out["V"][0]) - out["work"] + out["energy_lost"]
    assert np.max(np.abs(balance)) <= 1e-6
    lost = out["energy_lost"][-1]
    assert lost == pytest.approx(sum(c["energy_lost"] for c in out["integration"]["contacts"]))
    assert lost > 1.0
    inside = (out["q"] >= np.array([j.lower for j in JOINTS]) - 1e-9) & (
        out["q"] <= np.array([j.upper for j in JOINTS]) + 1e-9
    )
    assert inside.all()


def test_rk4_and_dop853_agree_and_rk4_reports_its_error_estimate() -> None:
    a = sc.free([0.3, 1.0, 0.1, 0.0], [0.6, -1.0, 0.05, 2.0], 1.0, Options(params={"g": 0.0}))
    b = sc.free(
        [0.3, 1.0, 0.1, 0.0], [0.6, -1.0, 0.05, 2.0], 1.0, Options(params={"g": 0.0}, method="rk4")
    )
    estimate = b["integration"]["error_estimate"]
    assert 0 < estimate < 1e-6
    assert np.max(np.abs(a["q"] - b["q"])) <= 10 * estimate + 1e-9


def test_the_four_terms_sum_to_the_applied_torque_plus_the_stops_reaction() -> None:
    out = sc.torque(
        [0.3, 1.0, 0.1, 0.0], None, 1.0, replace(TORQUE, joint=2, profile="step", amplitude=-5.0)
    )
    total = sum(out["tau_terms"][k] for k in ("inertial", "centrifugal", "coriolis", "gravity"))
    np.testing.assert_allclose(total, out["tau"] + out["tau_stop"], atol=1e-8)
    on = out["t"] >= 0.1
    assert np.all(out["tau"][on, 1] == -5.0) and np.all(out["tau"][~on, 1] == 0.0)


def test_a_torque_on_joint_1_swings_joint_2_through_the_coupling() -> None:
    out = sc.torque(
        [0.0, 1.0, 0.1, 0.0],
        None,
        0.3,
        replace(TORQUE, joint=1, profile="pulse", amplitude=10.0),
        options=Options(params={"g": 0.0}, stops=False),
    )
    assert abs(out["q"][-1, 1] - 1.0) > 1e-3  # θ2 moved without any torque of its own
    assert np.all(out["tau"][:, 1] == 0.0)


# ---- control ---------------------------------------------------------------------------------
@pytest.fixture(scope="module")
def tracking() -> dict[str, dict]:
    runs = {
        "ct": sc.control(tracking=replace(CONTROL, controller="computed_torque")),
        "pd": sc.control(tracking=replace(CONTROL, controller="pd")),
        "ct_payload": sc.control(
            tracking=replace(CONTROL, controller="computed_torque", payload=3.0)
        ),
    }
    return runs


def test_computed_torque_with_the_exact_model_tracks_to_integration_error(tracking) -> None:
    ct = tracking["ct"]
    worst = float(np.max(ct["tracking_error_max"]))
    assert worst <= ct["integration"]["error_estimate"]


def test_an_unknown_payload_degrades_computed_torque(tracking) -> None:
    exact, wrong = tracking["ct"], tracking["ct_payload"]
    assert np.max(wrong["tracking_error_max"]) > 100 * np.max(exact["tracking_error_max"])
    # The quill, which carries the payload, is the worst hit relative to exact tracking.
    assert wrong["tracking_error_rms"][2] > 100 * exact["tracking_error_rms"][2]


def test_higher_bandwidth_tracks_better_under_model_error() -> None:
    low = sc.control(
        tracking=replace(CONTROL, bandwidth=5.0, payload=3.0), options=Options(estimate_error=False)
    )
    high = sc.control(
        tracking=replace(CONTROL, bandwidth=20.0, payload=3.0),
        options=Options(estimate_error=False),
    )
    assert np.max(high["tracking_error_max"]) < np.max(low["tracking_error_max"])


def test_gains_come_from_bandwidth_and_damping() -> None:
    kp, kv = sc.gains(10.0, 0.7)
    omega = 2 * math.pi * 10.0
    assert (kp, kv) == pytest.approx((omega**2, 2 * 0.7 * omega))


# ---- statics ---------------------------------------------------------------------------------
@pytest.mark.parametrize("q", [[0.4, 0.9, 0.1, 0.3], [-1.0, -1.2, 0.05, 2.0], [0.2, 0.3, 0.2, -1]])
def test_statics_agrees_with_virtual_work(q) -> None:
    """τ·δq = F·δx + M·δφ for small δq, with δx and δφ from ⁰A₄ by finite differences."""
    force, moment = (3.0, -2.0, 5.0), (0.0, 0.0, 0.7)
    out = sc.statics(q, force, moment)
    rng = np.random.default_rng(1)
    a0 = np.asarray(evaluate(q)["A04"])
    for _ in range(5):
        dq = rng.normal(size=4) * 1e-6
        a1 = np.asarray(evaluate((np.array(q) + dq).tolist())["A04"])
        dx = a1[:3, 3] - a0[:3, 3]
        skew = a1[:3, :3] @ a0[:3, :3].T
        dphi = (
            np.array([skew[2, 1] - skew[1, 2], skew[0, 2] - skew[2, 0], skew[1, 0] - skew[0, 1]])
            / 2
        )
        work = np.dot(force, dx) + np.dot(moment, dphi)
        assert np.dot(out["tau_F"], dq) == pytest.approx(work, rel=1e-5, abs=1e-13)


def test_at_theta2_zero_a_radial_force_needs_no_torque_and_elsewhere_it_does() -> None:
    stretched = sc.statics([0.5, 0.0, 0.1, 0.3], force=(0, 0, 0))
    assert stretched["singular"]
    assert np.max(np.abs(stretched["tau_radial"])) <= 1e-12
    bent = sc.statics([0.5, 0.8, 0.1, 0.3])
    assert np.max(np.abs(bent["tau_radial"])) > 0.1
    # 100 N pushed radially at θ2 = 0: no joint effort beyond gravity's.
    push = sc.statics([0.5, 0.0, 0.1, 0.3], force=(100 * math.cos(0.5), 100 * math.sin(0.5), 0))
    np.testing.assert_allclose(push["tau_F"], 0.0, atol=1e-10)


# ---- API and CLI -----------------------------------------------------------------------------
@pytest.mark.parametrize(
    ("body", "loc"),
    [
        ({"scenario": "free", "duration": MAX_DURATION * 1.01}, ["body", "duration"]),
        ({"scenario": "free", "samples": MAX_SAMPLES + 1}, ["body", "samples"]),
        ({"scenario": "free", "samples": 1}, ["body", "samples"]),
        ({"scenario": "free", "duration": 0}, ["body", "duration"]),
        ({"scenario": "free", "method": "rk4", "step": 1e-4, "duration": 20}, ["body", "step"]),
        ({"scenario": "free", "method": "euler"}, ["body", "method"]),
        ({"scenario": "walk"}, ["body", "scenario"]),
        ({}, ["body", "scenario"]),
        ({"scenario": "free", "q0": [2.5, 0, 0, 0]}, ["body", "q0"]),
        ({"scenario": "free", "q0": [0, 0, 0]}, ["body", "q0"]),
        ({"scenario": "free", "qd0": [0, 0, "1", 0]}, ["body", "qd0", 2]),
        ({"scenario": "free", "extra": 1}, ["body", "extra"]),
        ({"scenario": "free", "params": {"m3": -1}}, ["body", "params", "m3"]),
        ({"scenario": "torque", "torque": {"joint": 0}}, ["body", "torque", "joint"]),
        ({"scenario": "torque", "torque": {"profile": "ramp"}}, ["body", "torque", "profile"]),
        ({"scenario": "control", "control": {"bandwidth": 0}}, ["body", "control", "bandwidth"]),
        ({"scenario": "control", "control": {"payload": 1e9}}, ["body", "control", "payload"]),
        ({"scenario": "control", "method": "DOP853"}, ["body", "method"]),
        ({"scenario": "statics", "statics": {"force": [1, 2]}}, ["body", "statics", "force"]),
        (
            {"scenario": "resolved_rate", "resolved_rate": {"velocity": [1e3, 0, 0, 0]}},
            ["body", "resolved_rate", "velocity", 0],
        ),
    ],
)
def test_bad_requests_are_422_naming_the_field(body, loc) -> None:
    r = client.post("/api/simulate", json=body)
    assert r.status_code == 422, r.text
    assert r.json()["detail"][0]["loc"] == loc


def test_not_json_is_422_not_500() -> None:
    r = client.post("/api/simulate", content=b"{", headers={"content-type": "application/json"})
    assert r.status_code == 422


def test_the_api_returns_what_the_model_computes() -> None:
    out = post(
        {
            "scenario": "statics",
            "q0": [0.4, 0.9, 0.1, 0.3],
            "statics": {"force": [3, -2, 5], "moment": [0, 0, 0.7]},
        }
    )
    direct = sc.statics([0.4, 0.9, 0.1, 0.3], (3, -2, 5), (0, 0, 0.7))
    np.testing.assert_allclose(out["tau_F"], direct["tau_F"], atol=1e-12)
    assert out["units"]["tau"] == "N·m, N·m, N, N·m"


def test_cli_simulate_prints_the_api_result_and_refuses_bad_input() -> None:
    body = {"scenario": "free", "duration": 0.2, "samples": 11, "params": {"g": 0}}
    code, out = run_simulate(json.dumps(body))
    assert code == 0
    assert json.loads(out)["q"] == post(body)["q"]
    assert run_simulate('{"scenario": "free", "duration": 99}')[0] == 2
    assert run_simulate(b"\xff")[0] == 2
    assert run_simulate("[1, 2]")[0] == 2


def test_resolved_rate_through_the_api_names_the_saturating_joint() -> None:
    out = post(
        {
            "scenario": "resolved_rate",
            "q0": [0.0, 1.5, 0.1, 0.0],
            "duration": 0.05,
            "resolved_rate": {"velocity": [0.0, 3.0, 0.0, 0.0]},
        }
    )
    direct = sc.resolved_rate([0.0, 1.5, 0.1, 0.0], (0.0, 3.0, 0.0, 0.0), 0.05)
    assert out["saturating"] == direct["saturating"] and out["saturating"][0] is not None
    tau = np.asarray(out["tau"])
    batch = evaluate_batch(out["q"], out["qd"], out["qdd"])
    np.testing.assert_allclose(tau, batch["tau"], atol=1e-9)
