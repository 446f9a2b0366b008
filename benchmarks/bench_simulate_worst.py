"""The longest answer of ``POST /api/simulate`` over the schema's bounds (printed, not asserted).

Every run has a CPU budget (``models.simulation.budget.DEFAULT_CPU_SECONDS``, 2 s); this
measures what a client waits for in the worst case: the budget, plus the work outside the
integrator (validation, the samples' dynamics terms, JSON), on this machine and its load.
Two searches: a grid of the bounds' corners for each scenario, then random bodies drawn by
hypothesis within the schema. Run: ``python benchmarks/bench_simulate_worst.py [--random N]``.
"""

from __future__ import annotations

import argparse
import itertools
import os
import sys
import time
from typing import Any

sys.path.insert(0, os.path.dirname(os.path.dirname(os.path.abspath(__file__))))

from fastapi.testclient import TestClient

from app import check
from app.api.main import create_app
from app.requests import MAX_DURATION, MAX_SAMPLES
from app.server import readiness

client = TestClient(create_app(), raise_server_exceptions=False)


def warm_up() -> float:
    """Seconds until the app is warm: the derivation and the worker processes that run the
    simulations (started by the first request otherwise, whose time they would be)."""
    start = time.perf_counter()
    if not readiness.current().wait(check.STARTUP_TIMEOUT_S) or not check.pool().wait_ready():
        raise RuntimeError("the app did not warm up")
    return time.perf_counter() - start


def corners() -> list[dict[str, Any]]:
    """Bodies at the schema's bounds, the slowest candidates of each scenario."""
    long = {"duration": MAX_DURATION, "samples": MAX_SAMPLES}
    out: list[dict[str, Any]] = []
    for method, stops, speed in itertools.product(("DOP853", "RK45"), (True, False), (0, 1e4)):
        out.append(
            {
                "scenario": "free",
                "qd0": [speed, -speed, speed, speed],
                "method": method,
                "rtol": 1e-13,
                "atol": 1e-14,
                "stops": stops,
                **long,
            }
        )
    out.append({"scenario": "free", "method": "rk4", "step": 2e-4, **long})
    for joint, method in itertools.product((1, 2, 3, 4), ("DOP853", "rk4")):
        out.append(
            {
                "scenario": "torque",
                "method": method,
                "step": 2e-4,
                "rtol": 1e-13,
                "stops": joint % 2 == 0,
                "torque": {"joint": joint, "profile": "step", "amplitude": 1e4, "start": 0},
                **long,
            }
        )
    for controller, (bandwidth, damping), payload in itertools.product(
        ("computed_torque", "pd", "pd_gravity"), ((50, 10), (0.1, 0.01), (10, 1)), (0, 10)
    ):
        out.append(
            {
                "scenario": "control",
                "step": 2e-4,
                "control": {
                    "controller": controller,
                    "bandwidth": bandwidth,
                    "damping": damping,
                    "payload": payload,
                },
                **long,
            }
        )
    for velocity in ([10, 0, 0, 0], [0, 10, 10, 10], [-10, -10, -10, -10], [0.001, 0, 0, 0]):
        out.append(
            {
                "scenario": "resolved_rate",
                "q0": [0.0, 0.01, 0.1, 0.0],
                "step": 2e-4,
                "resolved_rate": {"velocity": velocity},
                **long,
            }
        )
    out.append({"scenario": "statics", "statics": {"force": [1e4, 1e4, 1e4]}})
    return out


def timed(body: dict[str, Any]) -> tuple[float, int, str]:
    start = time.perf_counter()
    r = client.post("/api/simulate", json=body)
    wall = time.perf_counter() - start
    if r.status_code != 200:
        return wall, r.status_code, r.json()["detail"][0]["msg"][:60]
    report = r.json()["integration"]
    if report.get("completed", True):
        return wall, 200, "completed"
    return wall, 200, f"{report['stopped']['reason']} at {report['t_reached']:.3g} s"


def random_bodies(n: int) -> list[dict[str, Any]]:
    from hypothesis import HealthCheck, given, settings

    from tests.models.simulation.test_bounded import _shape, bodies

    drawn: list[dict[str, Any]] = []

    @settings(max_examples=n, deadline=None, suppress_health_check=list(HealthCheck))
    @given(bodies)
    def collect(body: dict[str, Any]) -> None:
        drawn.append(_shape(body))

    collect()
    return drawn[:n]


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("--random", type=int, default=20, help="random bodies after the grid")
    args = parser.parse_args()
    print(f"warm-up (derivation, worker processes): {warm_up():.1f} s", flush=True)
    rows = []
    for name, group in (("grid", corners()), ("random", random_bodies(args.random))):
        for body in group:
            wall, status, what = timed(body)
            rows.append((wall, name, status, what, body))
            print(f"{wall:6.2f} s  {status}  {what:24s}  {body['scenario']}", flush=True)
    rows.sort(key=lambda r: r[0], reverse=True)
    print(f"\nslowest of {len(rows)} answers (wall time, load {os.getloadavg()[0]:.1f}):")
    for wall, name, status, what, body in rows[:5]:
        print(f"{wall:6.2f} s  {name:6s}  {status}  {what}  {body}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
