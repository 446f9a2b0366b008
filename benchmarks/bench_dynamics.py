"""Benchmark of the simulation: ``python benchmarks/bench_dynamics.py``.

Prints readable lines, then one JSON line. Measures, in one run:

* one ``models.numeric.dynamics.forward_dynamics`` call and the generated ``forward`` it wraps,
  against one ``pinocchio.aba`` (model of ``tests/support/pinocchio_model.py``);
* **1 s of simulated motion at 1 kHz** (RK4, 1,000 steps, 4,000 right-hand sides, τ = 0,
  no stops): the same Python loop (``models.simulation.rk4.rk4_step``) driven once by the
  generated forward dynamics and once by ``pinocchio.aba``; the ratio against the target ≤ 3×;
* the same second through scipy's ``solve_ivp`` (DOP853, rtol = atol = 1e-10) both ways;
* **a 10 s simulation** through ``models.simulation.scenarios`` at the default settings (free motion
  with stops, DOP853; the cycle tracked by computed torque, RK4 at 1 kHz with its error
  estimate from reruns at 2 ms and 4 ms), wall time against the target < 1 s.
"""

from __future__ import annotations

import json
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
if str(ROOT) not in sys.path:
    sys.path.insert(0, str(ROOT))

import numpy as np  # noqa: E402
import pinocchio as pin  # noqa: E402
import scipy  # noqa: E402
from scipy.integrate import solve_ivp  # noqa: E402

from benchmarks.machine import describe_machine, print_machine  # noqa: E402
from benchmarks.timing import cpu_and_wall, per_call, wall  # noqa: E402
from models.numeric import _generated_dynamics as gen  # noqa: E402
from models.numeric.dynamics import forward_dynamics  # noqa: E402
from models.numeric.validate import param_values  # noqa: E402
from models.simulation import scenarios  # noqa: E402
from models.simulation.integrators import Options  # noqa: E402
from models.simulation.rk4 import rk4_step as _rk4_step  # noqa: E402
from tests.support.pinocchio_model import build_model  # noqa: E402

TARGET_LOOP_VS_PIN = 3.0
TARGET_TEN_SECONDS = 1.0
Q0 = [0.3, 1.0, 0.1, 0.0]
QD0 = [0.6, -1.0, 0.05, 2.0]


def completed(result: object) -> str:
    """Whether the run reached its end (a budget or a divergence stops it early)."""
    integration = result.get("integration", {}) if isinstance(result, dict) else {}
    if integration.get("completed", True):
        return "completed"
    stopped = integration.get("stopped") or {}
    return f"stopped ({stopped.get('reason', '?')}) at t = {integration.get('t_reached')}"


def main() -> None:
    results: dict[str, object] = {}
    results["machine"] = described = describe_machine(
        {"numpy": np.__version__, "scipy": scipy.__version__, "pinocchio": pin.__version__}
    )
    print_machine(described)

    p = param_values(None)
    model, _ = build_model()
    data = model.createData()
    zeros = np.zeros(4)

    def ours(t: float, y):
        if isinstance(y, np.ndarray):  # solve_ivp's state: floats for the generated code
            y = y.tolist()
        return [y[4], y[5], y[6], y[7], *gen.forward(*y[:8], 0.0, 0.0, 0.0, 0.0, *p)]

    def theirs(t: float, y):
        a = pin.aba(model, data, np.asarray(y[:4]), np.asarray(y[4:8]), zeros)
        return [y[4], y[5], y[6], y[7], *a.tolist()]

    y0 = [*Q0, *QD0]
    print("\n== one right-hand side")
    calls = {
        "models.forward_dynamics (checked inputs)": lambda: forward_dynamics(Q0, QD0, zeros),
        "generated forward (floats)": lambda: gen.forward(*Q0, *QD0, 0.0, 0.0, 0.0, 0.0, *p),
        "pinocchio.aba": lambda: pin.aba(model, data, np.array(Q0), np.array(QD0), zeros),
        "RK4 rhs, ours": lambda: ours(0.0, y0),
        "RK4 rhs, pinocchio": lambda: theirs(0.0, y0),
    }
    one = {}
    for name, func in calls.items():
        one[name] = per_call(func)["median_s"]
        print(f"{name:>42}: {one[name] * 1e6:.2f} µs")
    results["one_call_s"] = one

    def loop(f) -> list[float]:
        y = list(y0)
        for i in range(1000):
            y = _rk4_step(f, i * 1e-3, y, 1e-3)
        return y

    print("\n== 1 s of motion at 1 kHz (RK4, 1,000 steps, the same loop)")
    ours_loop, end_ours = wall(lambda: loop(ours))
    pin_loop, end_pin = wall(lambda: loop(theirs))
    ratio = ours_loop / pin_loop
    agree = float(np.max(np.abs(np.subtract(end_ours, end_pin))))
    print(f"generated forward dynamics: {ours_loop * 1e3:.1f} ms")
    print(f"pinocchio aba:              {pin_loop * 1e3:.1f} ms")
    print(
        f"ratio: {ratio:.2f}x (target ≤ {TARGET_LOOP_VS_PIN}x: "
        f"{'met' if ratio <= TARGET_LOOP_VS_PIN else 'NOT met'}); final states agree to {agree:.1e}"
    )

    print("\n== 1 s through solve_ivp (DOP853, rtol = atol = 1e-10)")

    def ivp(f):
        return solve_ivp(f, (0.0, 1.0), y0, method="DOP853", rtol=1e-10, atol=1e-10)

    ivp_ours, sol = wall(lambda: ivp(ours), repeat=5)
    ivp_pin, _ = wall(lambda: ivp(theirs), repeat=5)
    print(
        f"ours {ivp_ours * 1e3:.1f} ms, pinocchio {ivp_pin * 1e3:.1f} ms "
        f"({ivp_ours / ivp_pin:.2f}x), {sol.nfev} evaluations"
    )  # type: ignore[attr-defined]
    results["one_second"] = {
        "rk4_ours_s": ours_loop,
        "rk4_pinocchio_s": pin_loop,
        "rk4_ratio": ratio,
        "target_ratio": TARGET_LOOP_VS_PIN,
        "met": ratio <= TARGET_LOOP_VS_PIN,
        "final_state_difference": agree,
        "dop853_ours_s": ivp_ours,
        "dop853_pinocchio_s": ivp_pin,
    }

    print("\n== a 10 s simulation, default settings (median of 3)")
    runs = {
        "free, stops, DOP853 (401 → 2001 samples)": lambda: scenarios.free(
            Q0, [1.5, -2.0, 0.2, 3.0], 10.0
        ),
        "free, no stop reached, g = 0, DOP853": lambda: scenarios.free(
            Q0, QD0, 10.0, Options(params={"g": 0.0}, stops=False)
        ),
        "control, computed torque, RK4 1 kHz + error estimate": lambda: scenarios.control(10.0),
        "resolved rate, RK4 1 kHz": lambda: scenarios.resolved_rate(
            [0.0, 1.5, 0.1, 0.0], (0.0, 0.01, 0.0, 0.0), 10.0
        ),
    }
    ten, ten_cpu = {}, {}
    for name, func in runs.items():
        seconds, cpu, out = cpu_and_wall(func)
        ten[name], ten_cpu[name] = seconds, cpu
        verdict = "met" if seconds < TARGET_TEN_SECONDS else "NOT met"
        print(
            f"{name:>55}: {seconds:.3f} s (target < {TARGET_TEN_SECONDS} s: {verdict}); "
            f"CPU {cpu:.3f} s, {completed(out)}"
        )
    results["ten_seconds_s"] = ten
    results["ten_seconds_cpu_s"] = ten_cpu
    print()
    print(json.dumps(results, sort_keys=True))


if __name__ == "__main__":
    main()
