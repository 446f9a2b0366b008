""" "Run my model" and a whole 4×4 check through the real server: median and p95 latency.

Starts ``scara-lab`` (this tree) on a free port, waits for its "running" line, then sends
20 requests of each kind one after another (``POST /api/check/run-model`` with the printed
τ from the current pose q = 0; ``POST /api/check`` with a whole ⁰A₄ with one wrong entry),
and prints the median and the 95th percentile of the wall-clock time of each, and the load.

    python benchmarks/bench_run_model.py
"""

from __future__ import annotations

import json
import os
import statistics
import subprocess
import sys
import time
import urllib.request
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

from benchmarks.machine import cpu_model, usable_cores  # noqa: E402
from tests.browser.conftest import READY, _free_port  # noqa: E402
from tests.support.run_model import printed_tau  # noqa: E402

REQUESTS = 20
A04_ONE_WRONG = [
    ["c124", "s124", "0", "a1 c1 - a2 c12"],
    ["s124", "-c124", "0", "a1 s1 + a2 s12"],
    ["0", "0", "-1", "d4 - d3"],
    ["0", "0", "0", "1"],
]


def post(url: str, body: dict[str, object]) -> tuple[float, dict[str, object]]:
    data = json.dumps(body).encode()
    request = urllib.request.Request(url, data, {"content-type": "application/json"})
    started = time.perf_counter()
    with urllib.request.urlopen(request, timeout=60) as r:
        answer = json.loads(r.read())
    return time.perf_counter() - started, answer


def summary(name: str, times: list[float]) -> str:
    ms = sorted(t * 1000 for t in times)
    p95 = ms[min(len(ms) - 1, round(0.95 * (len(ms) - 1)))]
    return f"{name}: median {statistics.median(ms):.0f} ms, p95 {p95:.0f} ms, max {ms[-1]:.0f} ms"


def main() -> None:
    port = _free_port()
    env = {**os.environ, "PYTHONPATH": str(ROOT)}
    proc = subprocess.Popen(
        [sys.executable, "-m", "app.cli", "--port", str(port)],
        stdout=subprocess.PIPE,
        stderr=subprocess.DEVNULL,
        text=True,
        env=env,
        cwd=ROOT,
    )
    try:
        assert proc.stdout is not None
        for line in proc.stdout:
            if READY.search(line):
                break
        base = f"http://127.0.0.1:{port}/api"
        run, whole = [], []
        for _ in range(REQUESTS):
            t, answer = post(f"{base}/check/run-model", {"tau": printed_tau(), "lang": "en"})
            assert answer["status"] == "ran" and answer["conserves"] is False, answer["status"]
            run.append(t)
            body = {"question": "1b", "quantity": "A04", "answer": A04_ONE_WRONG, "lang": "en"}
            t, answer = post(f"{base}/check", body)
            assert answer["verdict"] == "wrong", answer["status"]
            whole.append(t)
        print(f"{cpu_model()}, {usable_cores()} cores, load {os.getloadavg()[0]:.1f}")
        print(summary("run my model (printed τ, q = 0)", run))
        print(summary("whole 4×4 ⁰A₄, one entry wrong", whole))
    finally:
        proc.terminate()
        proc.wait(30)


if __name__ == "__main__":
    main()
