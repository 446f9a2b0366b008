"""Start-up benchmark: ``python benchmarks/bench_startup.py [--runs 3] [--cold]``.

Starts this checkout's app (``python -m app.cli --port <free>``, run from the repository
root so that it is this tree's code, not the installed one), asks ``/api/health`` every
20 ms, and, the moment it first answers 200, sends one ``POST /api/panels`` and one
``POST /api/check`` (each on its own connection, one after the other). Prints, per run:

* **bind**: start → the port answers anything (a 503 "starting" counts);
* **ok**: start → ``/api/health`` is 200;
* **line**: start → the "SCARA Lab is running" line on standard output;
* **first panels** / **first check**: the latency of the first request after "ok", and the
  check's ``status`` (it must be "checked": a "busy" or "timeout" is a server not ready).

``--cold`` gives each run an empty disk cache (``$XDG_CACHE_HOME`` in a temporary folder):
the typeset derivation is then computed afresh, as on a first start after an upgrade.

Not collected by pytest (outside its ``testpaths``).
"""

from __future__ import annotations

import argparse
import json
import os
import queue
import socket
import statistics
import subprocess
import sys
import tempfile
import threading
import time
import urllib.error
import urllib.request
from pathlib import Path
from typing import Any

ROOT = Path(__file__).resolve().parents[1]
if str(ROOT) not in sys.path:
    sys.path.insert(0, str(ROOT))

from benchmarks.machine import cpu_model, usable_cores  # noqa: E402

READY_LINE = "SCARA Lab is running"
CHECK_BODY = {"question": "1b", "quantity": "A04[0,3]", "answer": "a1*c1 + a2*c12", "lang": "en"}


def free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return int(s.getsockname()[1])


def request(url: str, body: dict[str, Any] | None = None, timeout: float = 60.0) -> tuple[int, Any]:
    """(HTTP status, decoded JSON or None); status 0 when nothing answers."""
    data = json.dumps(body).encode() if body is not None else None
    req = urllib.request.Request(url, data=data, headers={"content-type": "application/json"})
    try:
        with urllib.request.urlopen(req, timeout=timeout) as r:
            return int(r.status), json.loads(r.read())
    except urllib.error.HTTPError as exc:
        return exc.code, None
    except OSError:
        return 0, None


def start_app(port: int, env: dict[str, str] | None = None, output: Any = subprocess.PIPE):
    """This checkout's ``python -m app.cli --port PORT`` (its code, whatever is installed),
    standard error with standard output into ``output``."""
    return subprocess.Popen(
        [sys.executable, "-m", "app.cli", "--port", str(port)],
        cwd=ROOT,
        env={**os.environ, "PYTHONUNBUFFERED": "1", "PYTHONPATH": str(ROOT), **(env or {})},
        stdout=output,
        stderr=subprocess.STDOUT,
        stdin=subprocess.DEVNULL,
        text=True,
    )


def one_run(cold: bool) -> dict[str, Any]:
    port = free_port()
    base = f"http://127.0.0.1:{port}"
    tmp = tempfile.TemporaryDirectory() if cold else None
    started = time.perf_counter()
    proc = start_app(port, {"XDG_CACHE_HOME": tmp.name} if tmp is not None else None)
    lines: queue.Queue[tuple[float, str]] = queue.Queue()

    def read() -> None:
        assert proc.stdout is not None
        for line in proc.stdout:
            lines.put((time.perf_counter(), line))

    threading.Thread(target=read, daemon=True).start()
    out: dict[str, Any] = {"bind_s": None, "ok_s": None, "line_s": None}
    try:
        deadline = started + 180
        while time.perf_counter() < deadline and proc.poll() is None:
            status, _ = request(base + "/api/health", timeout=2.0)
            now = time.perf_counter()
            if status and out["bind_s"] is None:
                out["bind_s"] = now - started
            if status == 200:
                out["ok_s"] = now - started
                break
            time.sleep(0.02)
        if out["ok_s"] is None:
            raise RuntimeError("the server never answered /api/health with 200")
        t0 = time.perf_counter()
        status, _ = request(base + "/api/panels", {"q": [0.1, 0.2, 0.05, 0.3]})
        out["first_panels_ms"] = (time.perf_counter() - t0) * 1000
        out["first_panels_status"] = status
        t0 = time.perf_counter()
        status, body = request(base + "/api/check", CHECK_BODY)
        out["first_check_ms"] = (time.perf_counter() - t0) * 1000
        out["first_check_status"] = (body or {}).get("status", status)
        t0 = time.perf_counter()
        status, body = request(base + "/api/check", CHECK_BODY)
        out["second_check_ms"] = (time.perf_counter() - t0) * 1000
        # The "running" line may come just before or after the first 200.
        line_deadline = time.perf_counter() + 30
        while out["line_s"] is None and time.perf_counter() < line_deadline:
            try:
                at, line = lines.get(timeout=0.5)
            except queue.Empty:
                continue
            if READY_LINE in line:
                out["line_s"] = at - started
    finally:
        proc.terminate()
        proc.wait(30)
        if tmp is not None:
            tmp.cleanup()
    return out


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--runs", type=int, default=3)
    parser.add_argument("--cold", action="store_true", help="an empty disk cache each run")
    args = parser.parse_args()
    print(f"machine: {cpu_model()}, {usable_cores()} usable cores; cold cache: {args.cold}")
    runs = []
    for i in range(args.runs):
        r = one_run(args.cold)
        runs.append(r)
        line = r["line_s"]
        print(
            f"run {i + 1}: bind {r['bind_s']:.2f} s, ok {r['ok_s']:.2f} s, "
            f"line {'never' if line is None else f'{line:.2f} s'}; "
            f"first panels {r['first_panels_ms']:.0f} ms ({r['first_panels_status']}), "
            f"first check {r['first_check_ms']:.0f} ms ({r['first_check_status']}), "
            f"second check {r['second_check_ms']:.0f} ms",
            flush=True,
        )
    for key in ("ok_s", "first_panels_ms", "first_check_ms"):
        print(f"median {key}: {statistics.median(r[key] for r in runs):.2f}")
    print(json.dumps({"cold": args.cold, "runs": runs}))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
