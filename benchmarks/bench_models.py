"""Benchmark of the numeric model: ``python benchmarks/bench_models.py``.

Prints readable lines, then one JSON line with every number. Measures, from one run:

* the machine (CPU model, cores, Python and library versions, OPENBLAS_CORETYPE if set);
* one ``models.evaluate(q, qd, qdd)`` with lists of floats and with numpy arrays, and evaluate
  plus reading every field (fields are lazy);
* ``models.evaluate_batch`` over 100,000 configurations, per configuration (cold and median);
* pinocchio's forwardKinematics + updateFramePlacements + computeFrameJacobian + crba + rnea on
  the same state, with the model of ``tests/support/pinocchio_model.py`` (the one the tests check);
* the same with a full parameter dict (validated once, then found in a cache), and with a dict
  never seen before (validated on the call);
* the ratios to pinocchio against the targets (evaluate ≤ 3x, batch per configuration ≤ 0.25x),
  without and with params;
* a fresh process up to a ready ``evaluate`` (minus the bare interpreter start), and a fresh
  symbolic ``models.derive()``.
"""

from __future__ import annotations

import json
import statistics
import subprocess
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
if str(ROOT) not in sys.path:
    sys.path.insert(0, str(ROOT))

import numpy as np  # noqa: E402
import pinocchio as pin  # noqa: E402
import sympy  # noqa: E402

import models  # noqa: E402
from benchmarks.machine import describe_machine, print_machine  # noqa: E402
from benchmarks.timing import REPEAT, per_call  # noqa: E402
from models.derivation.robot import DEFAULT_PARAMS, JOINTS  # noqa: E402
from tests.support.pinocchio_model import build_model  # noqa: E402

TARGET_EVALUATE_VS_PIN = 3.0
TARGET_BATCH_VS_PIN = 0.25
BATCH_N = 100_000


def fresh_process(code: str, runs: int) -> list[float]:
    """Wall times (s) of ``python -c code`` in a fresh interpreter, perf_counter around run."""
    times = []
    for _ in range(runs):
        start = time.perf_counter()
        subprocess.run([sys.executable, "-c", code], check=True, cwd=ROOT, capture_output=True)
        times.append(time.perf_counter() - start)
    return times


def fresh_derive(runs: int) -> tuple[list[float], list[float]]:
    """(wall time of the whole process, time of derive() alone as measured inside), per run."""
    code = (
        "import time\nimport models\n"
        "t = time.perf_counter()\nmodels.derive()\nprint(time.perf_counter() - t)\n"
    )
    walls, inner = [], []
    for _ in range(runs):
        start = time.perf_counter()
        out = subprocess.run(
            [sys.executable, "-c", code], check=True, cwd=ROOT, capture_output=True, text=True
        )
        walls.append(time.perf_counter() - start)
        inner.append(float(out.stdout.strip().splitlines()[-1]))
    return walls, inner


def main() -> None:
    results: dict[str, object] = {}
    results["machine"] = described = describe_machine(
        {"numpy": np.__version__, "sympy": sympy.__version__, "pinocchio": pin.__version__}
    )
    print_machine(described)

    rng = np.random.default_rng(2024)
    q = [float(rng.uniform(j.lower, j.upper)) for j in JOINTS]
    qd = [float(rng.uniform(-j.max_speed, j.max_speed)) for j in JOINTS]
    qdd = [float(x) for x in rng.uniform(-10, 10, 4)]
    print(f"\nstate: q={np.round(q, 4).tolist()} qd={np.round(qd, 4).tolist()}")
    print(f"       qdd={np.round(qdd, 4).tolist()}")

    print("\n== models.evaluate (one configuration, Python floats in lists)")
    models.evaluate(q, qd, qdd)
    ev = per_call(lambda: models.evaluate(q, qd, qdd))
    print(f"evaluate: median {ev['median_s'] * 1e6:.2f} µs/call (min {ev['min_s'] * 1e6:.2f})")

    def evaluate_and_read() -> None:
        result = models.evaluate(q, qd, qdd)
        for name in result:
            result[name]

    ev_read = per_call(evaluate_and_read)
    print(
        f"evaluate + read all {len(models.evaluate(q))} fields: median "
        f"{ev_read['median_s'] * 1e6:.2f} µs/call (min {ev_read['min_s'] * 1e6:.2f})"
    )
    results["evaluate"] = ev
    results["evaluate_read_all"] = ev_read

    # numpy arrays, as pinocchio takes them (and as a user holding arrays calls it).
    aq, aqd, aqdd = (np.array(x) for x in (q, qd, qdd))
    models.evaluate(aq, aqd, aqdd)
    ev_arrays = per_call(lambda: models.evaluate(aq, aqd, aqdd))
    print(
        f"evaluate with numpy arrays (4,): median {ev_arrays['median_s'] * 1e6:.2f} µs/call "
        f"(min {ev_arrays['min_s'] * 1e6:.2f})"
    )
    results["evaluate_arrays"] = ev_arrays

    # A full parameter dict (every parameter given, as the API and the GUI pass them).
    params = {name: value * 1.05 for name, value in DEFAULT_PARAMS.items()}
    models.evaluate(q, qd, qdd, params)
    ev_params = per_call(lambda: models.evaluate(q, qd, qdd, params))
    fresh = {"n": 0}

    def evaluate_new_dict() -> None:  # a dict never seen: validated every call
        fresh["n"] += 1
        models.evaluate(q, qd, qdd, {**params, "g": 9.0 + (fresh["n"] % 100_000) * 1e-9})

    ev_params_new = per_call(evaluate_new_dict)
    print(
        f"evaluate with a full params dict: median {ev_params['median_s'] * 1e6:.2f} µs/call "
        f"(a dict never seen before, validated: {ev_params_new['median_s'] * 1e6:.2f} µs)"
    )
    results["evaluate_params"] = ev_params
    results["evaluate_params_unseen"] = ev_params_new

    print(f"\n== models.evaluate_batch ({BATCH_N:,} configurations)")
    lower = np.array([j.lower for j in JOINTS])
    upper = np.array([j.upper for j in JOINTS])
    speed = np.array([j.max_speed for j in JOINTS])
    Q = rng.uniform(lower, upper, (BATCH_N, 4))
    Qd = rng.uniform(-speed, speed, (BATCH_N, 4))
    Qdd = rng.uniform(-10, 10, (BATCH_N, 4))
    start = time.perf_counter()
    models.evaluate_batch(Q, Qd, Qdd)
    cold = time.perf_counter() - start
    runs = []
    for _ in range(REPEAT):
        start = time.perf_counter()
        models.evaluate_batch(Q, Qd, Qdd)
        runs.append(time.perf_counter() - start)
    batch_median = statistics.median(runs)
    batch_per_config = batch_median / BATCH_N
    print(f"first (cold) run: {cold * 1e3:.1f} ms ({cold / BATCH_N * 1e6:.3f} µs/config)")
    print(
        f"median of {REPEAT} runs: {batch_median * 1e3:.1f} ms "
        f"({batch_per_config * 1e6:.3f} µs/config; min {min(runs) * 1e3:.1f} ms)"
    )
    params_runs = []
    for _ in range(REPEAT):
        start = time.perf_counter()
        models.evaluate_batch(Q, Qd, Qdd, params)
        params_runs.append(time.perf_counter() - start)
    batch_params_per_config = statistics.median(params_runs) / BATCH_N
    print(f"with a full params dict: {batch_params_per_config * 1e6:.3f} µs/config (median)")
    results["batch"] = {
        "params_runs_s": params_runs,
        "params_per_config_s": batch_params_per_config,
        "n": BATCH_N,
        "cold_s": cold,
        "runs_s": runs,
        "median_s": batch_median,
        "per_config_s": batch_per_config,
    }

    print("\n== pinocchio, same state (tests/support/pinocchio_model.py)")
    model, frame_id = build_model()
    data = model.createData()
    pq, pv, pa = (np.array(x) for x in (q, qd, qdd))
    world = pin.LOCAL_WORLD_ALIGNED

    def pinocchio_calls() -> None:
        pin.forwardKinematics(model, data, pq, pv)
        pin.updateFramePlacements(model, data)
        pin.computeFrameJacobian(model, data, pq, frame_id, world)
        pin.crba(model, data, pq)
        pin.rnea(model, data, pq, pv, pa)

    pinocchio_calls()
    pin_all = per_call(pinocchio_calls)
    print(
        "forwardKinematics + updateFramePlacements + computeFrameJacobian + crba + rnea: "
        f"median {pin_all['median_s'] * 1e6:.2f} µs (min {pin_all['min_s'] * 1e6:.2f})"
    )
    parts = {
        "forwardKinematics": lambda: pin.forwardKinematics(model, data, pq, pv),
        "updateFramePlacements": lambda: pin.updateFramePlacements(model, data),
        "computeFrameJacobian": lambda: pin.computeFrameJacobian(model, data, pq, frame_id, world),
        "crba": lambda: pin.crba(model, data, pq),
        "rnea": lambda: pin.rnea(model, data, pq, pv, pa),
    }
    pin_parts = {}
    for name, func in parts.items():
        pin_parts[name] = per_call(func, repeat=5)["median_s"]
        print(f"  {name:>22}: {pin_parts[name] * 1e6:.2f} µs")
    results["pinocchio"] = {"all": pin_all, "parts_median_s": pin_parts}

    print("\n== ratios to pinocchio's calls")
    ratio_eval = ev["median_s"] / pin_all["median_s"]
    ratio_read = ev_read["median_s"] / pin_all["median_s"]
    ratio_batch = batch_per_config / pin_all["median_s"]
    met_eval = ratio_eval <= TARGET_EVALUATE_VS_PIN
    met_batch = ratio_batch <= TARGET_BATCH_VS_PIN
    print(
        f"evaluate / pinocchio: {ratio_eval:.2f}x (target ≤ {TARGET_EVALUATE_VS_PIN}x: "
        f"{'met' if met_eval else 'NOT met'})"
    )
    ratio_arrays = ev_arrays["median_s"] / pin_all["median_s"]
    met_arrays = ratio_arrays <= TARGET_EVALUATE_VS_PIN
    print(
        f"evaluate with numpy arrays / pinocchio: {ratio_arrays:.2f}x (target ≤ "
        f"{TARGET_EVALUATE_VS_PIN}x: {'met' if met_arrays else 'NOT met'})"
    )
    print(f"evaluate + read all / pinocchio: {ratio_read:.2f}x (no target)")
    ratio_params = ev_params["median_s"] / pin_all["median_s"]
    ratio_params_new = ev_params_new["median_s"] / pin_all["median_s"]
    ratio_batch_params = batch_params_per_config / pin_all["median_s"]
    met_params = ratio_params <= TARGET_EVALUATE_VS_PIN
    met_batch_params = ratio_batch_params <= TARGET_BATCH_VS_PIN
    print(
        f"evaluate with params / pinocchio: {ratio_params:.2f}x (target ≤ "
        f"{TARGET_EVALUATE_VS_PIN}x: {'met' if met_params else 'NOT met'}); "
        f"a dict never seen: {ratio_params_new:.2f}x"
    )
    print(
        f"batch with params per config / pinocchio: {ratio_batch_params:.3f}x (target ≤ "
        f"{TARGET_BATCH_VS_PIN}x: {'met' if met_batch_params else 'NOT met'})"
    )
    print(
        f"batch per config / pinocchio: {ratio_batch:.3f}x (target ≤ {TARGET_BATCH_VS_PIN}x: "
        f"{'met' if met_batch else 'NOT met'})"
    )
    results["ratios"] = {
        "evaluate_vs_pinocchio": ratio_eval,
        "evaluate_read_all_vs_pinocchio": ratio_read,
        "batch_per_config_vs_pinocchio": ratio_batch,
        "target_evaluate_vs_pinocchio": TARGET_EVALUATE_VS_PIN,
        "target_batch_vs_pinocchio": TARGET_BATCH_VS_PIN,
        "evaluate_target_met": met_eval,
        "evaluate_arrays_vs_pinocchio": ratio_arrays,
        "evaluate_arrays_target_met": met_arrays,
        "evaluate_params_vs_pinocchio": ratio_params,
        "evaluate_params_unseen_vs_pinocchio": ratio_params_new,
        "batch_params_per_config_vs_pinocchio": ratio_batch_params,
        "evaluate_params_target_met": met_params,
        "batch_params_target_met": met_batch_params,
        "batch_target_met": met_batch,
    }

    print("\n== fresh processes (median of 5, perf_counter around subprocess.run)")
    bare = fresh_process("pass", 5)
    ready = fresh_process("import models; models.evaluate([0, 0, 0, 0])", 5)
    bare_median, ready_median = statistics.median(bare), statistics.median(ready)
    print(f"bare interpreter start: {bare_median * 1e3:.0f} ms")
    print(
        f"to a ready evaluate: {ready_median * 1e3:.0f} ms, "
        f"minus the bare start: {(ready_median - bare_median) * 1e3:.0f} ms"
    )
    derive_walls, derive_inner = fresh_derive(3)
    print(
        f"fresh models.derive() (median of 3): {statistics.median(derive_inner):.2f} s in the "
        f"process, whole process {statistics.median(derive_walls):.2f} s"
    )
    results["fresh_process"] = {
        "bare_s": bare,
        "ready_evaluate_s": ready,
        "bare_median_s": bare_median,
        "ready_evaluate_median_s": ready_median,
        "ready_evaluate_minus_bare_s": ready_median - bare_median,
        "derive_inner_s": derive_inner,
        "derive_process_s": derive_walls,
        "derive_inner_median_s": statistics.median(derive_inner),
        "derive_process_median_s": statistics.median(derive_walls),
    }

    print()
    print(json.dumps(results, sort_keys=True))


if __name__ == "__main__":
    main()
