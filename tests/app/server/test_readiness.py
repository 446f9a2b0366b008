"""Ready means ready: ``/api/health`` says "starting" (503) until the warm-up is done, then
"ok" (200), and the real server prints its "running" line only then, when the first check
already answers.
"""

from __future__ import annotations

import json
import os
import queue
import signal
import subprocess
import sys
import threading
import time
import urllib.error
import urllib.request
from importlib.metadata import version
from pathlib import Path
from typing import Any

import pytest
from fastapi.testclient import TestClient

from app.api.main import create_app
from app.server import readiness
from tests.support.classroom_client import free_port

ROOT = Path(__file__).resolve().parents[3]
READY_LINE = "SCARA Lab is running"
VERSION = version("scara-lab")


def _client_with(warm_up: readiness.WarmUp) -> TestClient:
    """The API with ``warm_up`` as its readiness (no lifespan: the real warm-up not run)."""
    api = create_app()
    api.dependency_overrides[readiness.current] = lambda: warm_up
    return TestClient(api)


def test_health_is_503_starting_until_the_warm_up_is_done_then_200_ok() -> None:
    release = threading.Event()

    def blocked() -> None:
        release.wait(30)

    warm_up = readiness.WarmUp(steps=[("blocked", blocked)])
    client = _client_with(warm_up)
    warm_up.start()
    r = client.get("/api/health")
    assert (r.status_code, r.json()) == (503, {"status": "starting", "version": VERSION})
    assert not warm_up.wait(0.05)
    release.set()
    assert warm_up.wait(30)
    r = client.get("/api/health")
    assert (r.status_code, r.json()) == (200, {"status": "ok", "version": VERSION})


def test_health_before_any_warm_up_started_is_starting() -> None:
    r = _client_with(readiness.WarmUp(steps=[("never run", lambda: None)])).get("/api/health")
    assert (r.status_code, r.json()["status"]) == (503, "starting")


def test_the_503_is_in_the_openapi_schema() -> None:
    spec = create_app().openapi()
    responses = spec["paths"]["/api/health"]["get"]["responses"]
    assert {"200", "503"} <= set(responses)
    status = spec["components"]["schemas"]["Health"]["properties"]["status"]
    assert set(status["enum"]) == {"ok", "starting", "down"}


def test_steps_run_once_in_order() -> None:
    ran: list[str] = []
    warm_up = readiness.WarmUp(steps=[(n, lambda n=n: ran.append(n)) for n in ("a", "b", "c")])
    assert warm_up.wait(10)
    warm_up.start()
    assert warm_up.wait(10)
    assert ran == ["a", "b", "c"]
    assert set(warm_up.timings) == {"a", "b", "c"}


def test_a_failing_step_is_retried_and_health_stays_starting_meanwhile(
    monkeypatch: pytest.MonkeyPatch, capsys: pytest.CaptureFixture[str]
) -> None:
    monkeypatch.setattr(readiness.WarmUp, "RETRY_AFTER_S", 0.01)
    attempts: list[int] = []
    fixed = threading.Event()

    def flaky() -> None:
        attempts.append(1)
        if len(attempts) < 3:
            raise RuntimeError("the check workers did not start")
        fixed.wait(30)

    warm_up = readiness.WarmUp(steps=[("answer checker", flaky)])
    client = _client_with(warm_up)
    warm_up.start()
    deadline = time.monotonic() + 30
    while len(attempts) < 3 and time.monotonic() < deadline:
        time.sleep(0.01)
    assert client.get("/api/health").status_code == 503
    fixed.set()
    assert warm_up.wait(30)
    assert client.get("/api/health").status_code == 200
    assert len(attempts) == 3
    err = capsys.readouterr().err
    assert err.count("warm-up of the answer checker failed") == 2, err


def test_reset_makes_it_warm_up_again() -> None:
    ran: list[int] = []
    warm_up = readiness.WarmUp(steps=[("count", lambda: ran.append(1))])
    assert warm_up.wait(10)
    warm_up.reset()
    assert not warm_up.ready
    assert warm_up.wait(10)
    assert len(ran) == 2


def test_the_real_warm_up_makes_the_first_check_answer() -> None:
    """The process-wide warm-up: once ready, a check goes through a worker at once."""
    from app import check

    assert readiness.current().wait(check.STARTUP_TIMEOUT_S)
    body = check.check_answer("1b", "A04[0,3]", "a1*c1 + a2*c12", "en")
    assert (body["status"], body["verdict"]) == ("checked", "right"), body
    # A worker killed by an earlier test's time limit is replaced in the background: count
    # the idle workers once every one is ready again.
    assert check.pool().wait_ready(check.STARTUP_TIMEOUT_S)
    assert len(check.pool().pids()) == check.pool().size


# ---- the real server ----------------------------------------------------------------------------
def _get(url: str, body: dict[str, Any] | None = None) -> tuple[int, Any]:
    data = json.dumps(body).encode() if body is not None else None
    request = urllib.request.Request(url, data=data, headers={"content-type": "application/json"})
    try:
        with urllib.request.urlopen(request, timeout=30) as r:
            return int(r.status), json.loads(r.read())
    except urllib.error.HTTPError as exc:
        return exc.code, json.loads(exc.read() or b"null")
    except OSError:
        return 0, None


def test_the_running_line_comes_only_when_health_is_ok_and_a_check_answers() -> None:
    """``python -m app.cli`` (this checkout): health is asked every 20 ms from the start; every
    answer is 503 "starting" until it is 200 "ok" for good; the "running" line comes once it
    is 200, and the first check sent right after the line is answered ("checked")."""
    port = free_port()
    base = f"http://127.0.0.1:{port}"
    env = {**os.environ, "PYTHONUNBUFFERED": "1", "PYTHONPATH": str(ROOT)}
    proc = subprocess.Popen(
        [sys.executable, "-m", "app.cli", "--port", str(port)],
        cwd=ROOT,
        env=env,
        stdout=subprocess.PIPE,
        stderr=subprocess.STDOUT,
        stdin=subprocess.DEVNULL,
        text=True,
    )
    lines: queue.Queue[str | None] = queue.Queue()
    output: list[str] = []

    def read() -> None:
        assert proc.stdout is not None
        for line in proc.stdout:
            output.append(line)
            lines.put(line)
        lines.put(None)

    answers: list[tuple[int, Any]] = []
    line_seen = threading.Event()

    def probe() -> None:
        while not line_seen.is_set() and proc.poll() is None:
            answers.append(_get(base + "/api/health"))
            time.sleep(0.02)

    threading.Thread(target=read, daemon=True).start()
    prober = threading.Thread(target=probe, daemon=True)
    prober.start()
    try:
        deadline = time.monotonic() + 180
        while True:
            line = lines.get(timeout=max(0.0, deadline - time.monotonic()))
            assert line is not None, "".join(output)
            if READY_LINE in line:
                break
        after_line = _get(base + "/api/health")
        check = _get(
            base + "/api/check",
            {"question": "1b", "quantity": "A04[0,3]", "answer": "a1*c1 + a2*c12", "lang": "en"},
        )
        line_seen.set()
        prober.join(30)
    finally:
        proc.send_signal(signal.SIGTERM)
        code = proc.wait(30)
    assert after_line == (200, {"status": "ok", "version": VERSION})
    assert check[0] == 200 and check[1]["status"] == "checked", check
    assert check[1]["verdict"] == "right"
    print(
        f"\nfirst check after the running line: {check[1]['elapsed_ms']} ms in the pool; "
        f"health answers before it: {[s for s, _ in answers].count(503)} × 503, "
        f"{[s for s, _ in answers].count(200)} × 200"
    )
    # Before the line: refused (not listening yet), then "starting", then "ok" for good.
    statuses = [status for status, _ in answers if status != 0]
    assert statuses, "health never answered before the line"
    first_ok = statuses.index(200) if 200 in statuses else len(statuses)
    assert set(statuses[:first_ok]) <= {503}, statuses
    assert set(statuses[first_ok:]) <= {200}, statuses
    assert all(body["status"] == "starting" for status, body in answers if status == 503)
    assert code == 0, "".join(output)
