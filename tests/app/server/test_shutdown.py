"""A clean stop, whatever is running: SIGTERM (or Ctrl-C) while checks that never end are
running (one alone, and the answers of two graded sheets, one of them streaming its
progress), and the server is gone within 5 s, with exit code 0 and no traceback, and every
process below it (the workers spinning) is gone too.

The real server (a subprocess), started by :mod:`tests.support.endless_checks`: every check
runs a loop that never ends and ignores SIGTERM, under a CPU-time limit of an hour, so
that only the stop can end it. The stop time is printed; what is asserted is that the
process exited by itself (not killed by the test), with 0, and said so.
"""

from __future__ import annotations

import contextlib
import http.client
import json
import os
import signal
import subprocess
import threading
import time

import pytest

from app.server.uvicorn_server import STOP_S
from tests.support.classroom_client import start_server
from tests.support.grading_sheets import class_of_sheets
from tests.support.load import post_json

KEY = "ci-shutdown-key-h5"
#: One answer to check (endless here).
CHECK = {"question": "1b", "quantity": "A04[0,3]", "answer": "a1*c1 + a2*c12"}


def _alive(pid: int) -> bool:
    """Running (not gone, not a zombie waiting for its parent)."""
    try:
        with open(f"/proc/{pid}/stat", encoding="ascii") as f:
            return f.read().rsplit(")", 1)[1].split()[0] != "Z"
    except OSError:
        return False


def _name(pid: int) -> str:
    try:
        with open(f"/proc/{pid}/cmdline", "rb") as f:
            return f.read().replace(b"\0", b" ").decode(errors="replace")[:120]
    except OSError:
        return "?"


def _streamed_grade(port: int, sheet: object, source: str) -> int:
    """``POST /api/grade`` asking for progress: the status, once the stream ends."""
    conn = http.client.HTTPConnection("127.0.0.1", port, timeout=30.0, source_address=(source, 0))
    try:
        headers = {"Content-Type": "application/json", "Accept": "application/x-ndjson"}
        conn.request("POST", "/api/grade", json.dumps(sheet).encode(), headers)
        r = conn.getresponse()
        r.read()
        return r.status
    finally:
        conn.close()


@pytest.mark.parametrize("stop", [signal.SIGTERM, signal.SIGINT])
def test_a_stop_under_endless_checks_is_clean_and_quick(stop: signal.Signals) -> None:
    server = start_server(KEY, module="tests.support.endless_checks")
    sheet = class_of_sheets(1, 94, distinct=True)[0]
    answers: list[int] = []

    def ask(call: object, *args: object) -> None:
        try:
            code = call(*args)  # type: ignore[operator]
            code = code[0] if isinstance(code, tuple) else code
        except OSError:
            code = 0  # the connection closed by the stop
        answers.append(int(code))

    port = server.port
    calls = [
        (post_json, port, "/api/check", CHECK, "127.0.0.7"),
        (post_json, port, "/api/grade", sheet, "127.0.0.8"),
        (_streamed_grade, port, sheet, "127.0.0.9"),
    ]
    threads = [threading.Thread(target=ask, args=call) for call in calls]
    for t in threads:
        t.start()
    time.sleep(2.0)  # the checks are spinning
    below = [p for p in server.processes() if p != server.pid]
    assert answers == []  # nothing ends by itself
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
    names = {p: _name(p) for p in below}
    gone_by = time.monotonic() + STOP_S  # the forkserver and its tracker read their pipe's end
    while (left := [p for p in below if _alive(p)]) and time.monotonic() < gone_by:
        time.sleep(0.1)
    all_gone = time.monotonic() - started
    for p in left:  # not to leave spinning workers behind a failed test
        with contextlib.suppress(OSError):
            os.kill(p, signal.SIGKILL)
    output = server.output()
    print(
        f"\n{stop.name} with an endless check and two gradings of endless checks running: "
        f"exit {code} after {took:.2f} s; answers {sorted(answers)}; "
        f"{len(below)} processes below it, all gone {all_gone:.2f} s after the signal"
        if not left
        else f"{len(below)} processes below it, left: {[names[p] for p in left]}"
        + ("; the watchdog ended it" if "abandoned" in output else "")
    )
    assert code == 0, output
    assert "Traceback" not in output and "KeyboardInterrupt" not in output, output
    assert "SCARA Lab stopped" in output, output
    assert took < STOP_S + 5  # it stopped by itself (the test would have killed it)
    assert len(answers) == 3  # every request answered or its connection closed
    assert left == []
