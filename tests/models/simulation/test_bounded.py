"""Every simulation request within the schema answers, in bounded work: a numerical failure
or an exhausted budget is a result (``completed: false``, the time reached, the reason),
never a 500, an OverflowError or a hang; a client that leaves stops its run."""

from __future__ import annotations

import math
import socket
import threading
import time
from typing import Any

import numpy as np
import pytest
from fastapi.testclient import TestClient
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from app.api.main import create_app
from app.api.routers import simulate as simulate_router
from app.requests import MAX_DURATION, SimulateRequest
from app.values.simulation import simulate
from models.derivation.robot import JOINTS
from models.numeric.validate import param_values
from models.simulation import controllers
from models.simulation.budget import Budget, Stopped
from models.simulation.inputs import FieldError
from models.simulation.rk4 import REAL_STABILITY_LIMIT, amplification, stable_step

client = TestClient(create_app(), raise_server_exceptions=False)

#: A small budget for the tests that only need a run to be cut (the default is 2 s).
QUICK = 0.3


def post(body: dict[str, Any]) -> dict[str, Any]:
    r = client.post("/api/simulate", json=body)
    assert r.status_code == 200, r.text
    return r.json()


def run(body: dict[str, Any], cpu: float = QUICK, **kw: Any) -> dict[str, Any]:
    return simulate(SimulateRequest.model_validate(body), cpu_seconds=cpu, **kw)


# ---- the bodies of the review --------------------------------------------------------------
#: Each diverged at the error-estimate rerun (2 ms, beyond RK4's stability) and then divided
#: by zero in the stops.
RERUN_UNSTABLE = [
    {"scenario": "control", "control": {"bandwidth": 20, "damping": 10}},
    {"scenario": "control", "control": {"controller": "pd", "bandwidth": 20, "damping": 5}},
    {"scenario": "control", "control": {"bandwidth": 30, "damping": 5}},
]


@pytest.mark.parametrize("body", RERUN_UNSTABLE)
def test_a_rerun_beyond_stability_leaves_the_run_good(body) -> None:
    out = post(body)
    report = out["integration"]
    assert report["completed"] and report["stopped"] is None
    assert report["t_reached"] == pytest.approx(out["t"][-1])
    assert np.all(np.isfinite(out["q"]))
    method = report["error_method"]
    if 2 * report["step"] > report["stable_step"]:
        # The 2 ms rerun is not tried: the estimate comes from h/2, or is said unavailable.
        assert "h/2" in method or method.startswith("unavailable")
    assert report["error_estimate"] is None or report["error_estimate"] > 0


def test_the_stable_step_of_the_loop_is_known_before_the_run() -> None:
    """20 Hz, ζ = 10, exact model: the fastest mode is ω(ζ + √(ζ² − 1)) on the real axis."""
    kp, kv = controllers.gains(20.0, 10.0)
    omega = 2 * math.pi * 20.0
    fastest = omega * (10 + math.sqrt(99))
    q = [0.3, 1.0, 0.1, 0.0]
    p = param_values(None)
    rates = controllers.closed_loop_rates("computed_torque", q, kp, kv, p, p)
    assert max(abs(r) for r in rates) == pytest.approx(fastest, rel=1e-9)
    h = stable_step(rates)
    assert h == pytest.approx(REAL_STABILITY_LIMIT / fastest, rel=1e-9)
    assert amplification(-fastest * h * 0.999) <= 1.0 < amplification(-fastest * h * 1.01)
    assert 1e-3 < h < 2e-3  # 1 ms is stable, the 2 ms rerun is not


def test_a_step_too_long_for_the_gains_is_a_diverged_result_saying_what_to_change() -> None:
    out = post({"scenario": "control", "step": 0.01, "control": {"bandwidth": 20, "damping": 10}})
    report = out["integration"]
    assert not report["completed"]
    assert report["stopped"]["reason"] == "diverged"
    message = report["stopped"]["message"]
    assert "too long for 20 Hz" in message and "at most 1.11 ms" in message
    assert report["t_reached"] < out["t"][-1] + 0.01 < 1.0
    assert report["error_estimate"] is None and report["error_method"].startswith("unavailable")


@pytest.mark.parametrize("duration", [0.004, 0.5])
def test_a_step_beyond_stability_is_told_whether_or_not_it_diverged_yet(duration) -> None:
    body = {
        "scenario": "control",
        "step": 0.002,
        "duration": duration,
        "control": {"bandwidth": 20, "damping": 10},
    }
    report = run(body, cpu=5.0)["integration"]
    told = report["warning"] if report["completed"] else report["stopped"]["message"]
    assert "too long for 20 Hz" in told
    assert report["completed"] or report["stopped"]["reason"] == "diverged"


@pytest.mark.filterwarnings("error::RuntimeWarning")  # overflow on the way is not warned of
def test_an_overflowing_rk4_run_is_a_diverged_result() -> None:
    body = {
        "scenario": "torque",
        "method": "rk4",
        "step": 0.01,
        "stops": False,
        "torque": {"joint": 4, "profile": "step", "amplitude": 1e4, "start": 0},
    }
    out = post(body)
    report = out["integration"]
    assert not report["completed"] and report["stopped"]["reason"] == "diverged"
    assert 0 < report["t_reached"] < 2.0
    assert np.all(np.isfinite(out["q"])) and out["t"][-1] <= report["t_reached"] + 1e-12


def test_the_same_torque_with_dop853_ends_at_its_budget() -> None:
    """0.25 s of this motion took 13 s of DOP853 before; 2 s would take an hour."""
    body = {
        "scenario": "torque",
        "stops": False,
        "torque": {"joint": 4, "profile": "step", "amplitude": 1e4, "start": 0},
    }
    out = run(body)
    report = out["integration"]
    assert not report["completed"] and report["stopped"]["reason"] == "budget"
    assert "budget" in report["stopped"]["message"]
    assert 0 < report["t_reached"] < 2.0
    assert out["t"][-1] <= report["t_reached"] + 1e-12
    assert out["budget"]["cpu_seconds"] == QUICK


def test_the_eighteen_minute_free_motion_answers_through_the_api_with_its_budget() -> None:
    out = post({"scenario": "free", "qd0": [1e4, 1e4, 1e4, 1e4], "duration": 20, "stops": False})
    report = out["integration"]
    assert not report["completed"] and report["stopped"]["reason"] == "budget"
    assert report["t_reached"] < MAX_DURATION
    assert out["budget"]["cpu_seconds"] == 2.0
    # The samples reach the time the integration reached, and say what they are.
    assert out["t"][-1] <= report["t_reached"] + 1e-12 and len(out["t"]) == len(out["q"])


def test_a_cancelled_run_stops_with_its_reason() -> None:
    out = run({"scenario": "free", "duration": 20}, cpu=60.0, should_stop=lambda: True)
    report = out["integration"]
    assert not report["completed"] and report["stopped"]["reason"] == "cancelled"


def test_stop_all_runs_cancels_the_runs_in_progress(monkeypatch) -> None:
    """The hook a server shutting down calls: the next run's hook is set at once."""
    import threading as th

    monkeypatch.setattr(simulate_router, "_STOPPING", th.Event())
    simulate_router.stop_all_runs()
    out = post({"scenario": "free", "qd0": [1e4, 1e4, 1e4, 1e4], "duration": 20, "stops": False})
    assert out["integration"]["stopped"]["reason"] == "cancelled"


def test_the_budget_counts_cpu_time_and_calls_the_hook() -> None:
    ticks = iter(range(10_000))
    budget = Budget(5.0, clock=lambda: float(next(ticks)))
    with pytest.raises(Stopped) as stop:
        for _ in range(100_000):
            budget.tick()
    assert stop.value.reason == "budget"
    calls = []
    hooked = Budget(1e9, should_stop=lambda: calls.append(1) or len(calls) > 2)
    with pytest.raises(Stopped) as stop:
        for _ in range(100_000):
            hooked.tick()
    assert stop.value.reason == "cancelled" and len(calls) == 3


def test_a_client_that_leaves_stops_its_run() -> None:
    """A real server: the client sends a 20 s run that would take minutes, and hangs up; its
    worker process is stopped (the run is not left to use its budget)."""
    import uvicorn

    from app import check

    assert check.pool().wait_ready()
    before = check.pool().cancelled
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        port = s.getsockname()[1]
    server = uvicorn.Server(
        uvicorn.Config(
            create_app(), host="127.0.0.1", port=port, log_level="critical", lifespan="off"
        )
    )
    thread = threading.Thread(target=server.run, daemon=True)
    thread.start()
    try:
        deadline = time.monotonic() + 30
        while not server.started:
            assert time.monotonic() < deadline
            time.sleep(0.02)
        body = b'{"scenario":"free","qd0":[1e4,1e4,1e4,1e4],"duration":20,"stops":false}'
        head = (
            f"POST /api/simulate HTTP/1.1\r\nHost: 127.0.0.1\r\nContent-Type: application/json"
            f"\r\nContent-Length: {len(body)}\r\n\r\n"
        ).encode()
        with socket.create_connection(("127.0.0.1", port)) as conn:
            conn.sendall(head + body)
            time.sleep(0.5)
        deadline = time.monotonic() + 60
        while check.pool().cancelled == before:
            assert time.monotonic() < deadline, "the run did not end"
            time.sleep(0.05)
    finally:
        server.should_exit = True
        thread.join(10)
    assert check.pool().cancelled == before + 1


def test_an_unreachable_pick_is_a_422_naming_params() -> None:
    r = client.post("/api/simulate", json={"scenario": "control", "params": {"a1": 0.1, "a2": 0.1}})
    assert r.status_code == 422
    detail = r.json()["detail"][0]
    assert detail["loc"] == ["body", "params"]
    assert "out of reach" in detail["msg"]


# ---- any body of the schema ------------------------------------------------------------------
finite = st.floats(allow_nan=False, allow_infinity=False)


def _within(joint: Any) -> st.SearchStrategy[float]:
    return st.floats(joint.lower, joint.upper)


bodies = st.fixed_dictionaries(
    {
        "scenario": st.sampled_from(["free", "torque", "control", "resolved_rate"]),
        "q0": st.tuples(*(_within(j) for j in JOINTS)).map(list),
        "qd0": st.lists(st.floats(-1e4, 1e4), min_size=4, max_size=4),
        "duration": st.floats(0.01, MAX_DURATION),
        "samples": st.integers(2, 5001),
        "method": st.sampled_from(["DOP853", "RK45", "rk4"]),
        "rtol": st.floats(1e-13, 1e-3),
        "step": st.floats(1e-3, 1e-2),
        "stops": st.booleans(),
        "torque": st.fixed_dictionaries(
            {
                "joint": st.integers(1, 4),
                "profile": st.sampled_from(["step", "pulse"]),
                "amplitude": st.floats(-1e4, 1e4),
                "start": st.floats(0, 1),
                "width": st.floats(1e-3, 1),
            }
        ),
        "control": st.fixed_dictionaries(
            {
                "controller": st.sampled_from(["computed_torque", "pd", "pd_gravity"]),
                "bandwidth": st.floats(0.1, 50),
                "damping": st.floats(0.01, 10),
                "payload": st.floats(0, 10),
            }
        ),
        "resolved_rate": st.fixed_dictionaries(
            {"velocity": st.lists(st.floats(-10, 10), min_size=4, max_size=4)}
        ),
    }
)


def _shape(body: dict[str, Any]) -> dict[str, Any]:
    """Keep the fields the scenario takes (the schema refuses a method for control)."""
    out = dict(body)
    scenario = out["scenario"]
    for key in ("torque", "control", "resolved_rate"):
        if key != scenario:
            out.pop(key)
    if scenario in ("control", "resolved_rate"):
        out["method"] = "rk4"
        out.pop("qd0")
    return out


@pytest.mark.filterwarnings("error::RuntimeWarning")  # a diverging run overflows silently
@settings(
    max_examples=40, deadline=None, suppress_health_check=[HealthCheck.too_slow], derandomize=True
)
@given(bodies)
def test_any_body_of_the_schema_answers_a_result(body) -> None:
    """Within a small budget: the answer is either completed or says why not, its samples
    are finite, and it never raises anything but a field's 422."""
    try:
        out = run(_shape(body), cpu=0.2)
    except FieldError as exc:  # a 422 naming its field (too many steps, m3 + payload…)
        assert exc.field in ("step", "control.payload")
        return
    report = out["integration"]
    assert report["completed"] or report["stopped"]["reason"] in ("budget", "diverged")
    assert np.all(np.isfinite(np.asarray(out["q"], dtype=float)))
    assert np.all(np.diff(out["t"]) > 0)
    if report["completed"]:
        assert out["t"][-1] == pytest.approx(report["t_reached"])
