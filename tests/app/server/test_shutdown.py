"""A clean stop, whatever is running: SIGTERM (or Ctrl-C) while a long simulation and a
long grading run, and the server is gone within 5 s, with exit code 0 and no traceback.

The real server (a subprocess). The stop time is printed; what is asserted is that the
process exited by itself (not killed by the test), with 0, and said so.
"""

from __future__ import annotations

import signal
import subprocess
import threading
import time

import pytest

from app.server.serve import STOP_S
from tests.support.classroom_client import start_server
from tests.support.grading_sheets import class_of_sheets
from tests.support.load import post_json

KEY = "ci-shutdown-key-h5"
#: A simulation that takes many CPU seconds (the tightest tolerances, the longest duration).
LONG_SIMULATION = {
    "scenario": "free",
    "duration": 20.0,
    "samples": 5001,
    "rtol": 1e-13,
    "atol": 1e-14,
    "qd0": [20.0, -30.0, 1.0, 40.0],
}


@pytest.mark.parametrize("stop", [signal.SIGTERM, signal.SIGINT])
def test_a_stop_under_long_requests_is_clean_and_quick(stop: signal.Signals) -> None:
    server = start_server(KEY)
    sheet = class_of_sheets(1, 94, distinct=True)[0]
    answers: list[int] = []

    def ask(path: str, body: object, source: str) -> None:
        try:
            code, _h, _d = post_json(server.port, path, body, source, timeout=30.0)
        except OSError:
            code = 0  # the connection closed by the stop
        answers.append(code)

    threads = [
        threading.Thread(target=ask, args=("/api/simulate", LONG_SIMULATION, "127.0.0.7")),
        threading.Thread(target=ask, args=("/api/grade", sheet, "127.0.0.8")),
        threading.Thread(target=ask, args=("/api/grade", sheet, "127.0.0.9")),
    ]
    for t in threads:
        t.start()
    time.sleep(2.0)  # the work is running
    started = time.monotonic()
    server.proc.send_signal(stop)
    try:
        code = server.proc.wait(timeout=STOP_S + 10)
    except subprocess.TimeoutExpired:
        server.proc.kill()
        server.proc.wait()
        pytest.fail(f"no exit within {STOP_S + 10:g} s of {stop.name}:\n{server.output()}")
    took = time.monotonic() - started
    for t in threads:
        t.join(35)
    output = server.output()
    print(
        f"\n{stop.name} with a simulation and two gradings running: exit {code} after "
        f"{took:.2f} s; answers {answers}"
        + ("; the watchdog ended it" if "abandoned" in output else "")
    )
    assert code == 0, output
    assert "Traceback" not in output and "KeyboardInterrupt" not in output, output
    assert "SCARA Lab stopped" in output, output
    assert took < STOP_S + 5  # it stopped by itself (the test would have killed it)
