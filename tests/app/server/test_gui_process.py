"""The GUI in a process of its own (:mod:`app.server.gui_process`), as ``scara-lab`` runs it.

The real server (a subprocess) and tabs over raw websockets, as a browser connects:

* viser listens in a child process, not in the server's;
* "check my answer" in a tab is answered by the server's checker, through the pipe (a
  formula that reads gets a verdict, one that does not is refused with its reason);
* a GUI process that dies is replaced: the API stays up throughout, and a tab opened
  afterwards gets the whole GUI;
* the pipe's protocol, in-process: a check asked by the GUI side is answered by the main
  side's checker, and a ValueError comes back as a ValueError.
* the GUI process says it is ready once the main process sent it the checker's catalogue
  (it does not derive it again).
"""

from __future__ import annotations

import contextlib
import itertools
import os
import signal
import threading
import time
from collections.abc import Iterator
from multiprocessing import Pipe
from typing import Any

import pytest

from app.check.process import cpu_seconds
from app.check.texts import words
from app.server.gui_process import GuiConfig, GuiProcess, RemoteChecker
from tests.security.test_classroom_attacks import listening_ports
from tests.support.classroom_client import (
    GuiClient,
    LabServer,
    open_tab,
    run_in_thread,
    running_server,
)

KEY = "gui-process-key-0123456789"
WAIT = 30.0


@pytest.fixture(scope="module")
def lab() -> Iterator[LabServer]:
    with running_server(KEY) as server:
        yield server


def gui_pid(lab: LabServer) -> int:
    """The process below the server that listens on viser's private port."""
    for pid in lab.processes()[1:]:
        with contextlib.suppress(OSError):
            if listening_ports(pid):
                return pid
    raise AssertionError("no process below the server listens")


def test_viser_listens_in_a_child_process(lab: LabServer) -> None:
    assert listening_ports(lab.pid) == {lab.port}  # the server: the public port only
    child = gui_pid(lab)
    assert child != lab.pid and len(listening_ports(child)) == 1


def check_controls(tab: GuiClient) -> tuple[str, str, str]:
    """The answer field, the button and the result of the first "check my answer" folder."""
    w = words("fr")
    button = tab.find(w["check"], "GuiButtonMessage")
    folder = tab.gui[button]["container_uuid"]
    inside = [(u, e) for u, e in tab.gui.items() if e.get("container_uuid") == folder]
    answer = next(u for u, e in inside if e["type"] == "GuiTextMessage")
    out = next(u for u, e in inside if e["type"] == "GuiHtmlMessage" and not e.get("content"))
    return answer, button, out


def test_check_my_answer_in_a_tab_is_answered_by_the_servers_checker(lab: LabServer) -> None:
    async def scenario() -> None:
        tab = await open_tab(f"ws://127.0.0.1:{lab.port}/", "checker")
        try:
            answer, button, out = check_controls(tab)

            def verdict() -> str | None:
                content = tab.gui[out].get("content") or ""
                marker = 'data-verdict="'
                if marker not in content:
                    return None
                return content.split(marker, 1)[1].split('"', 1)[0]

            # The first folder checks 1(b)'s first listed result; the tab must show what the
            # checker answers in this process for the same text.
            from app.check import check_answer, quantities
            from app.gui.check_panel import LISTED_ENTRIES_OF

            first = next(
                it["id"]
                for it in quantities("fr")["questions"][1]["quantities"]
                if it.get("part_of") is None or it.get("part_of") in LISTED_ENTRIES_OF
            )
            cases = []
            for typed in ("0", "(("):
                direct = check_answer("1b", first, typed, "fr")
                cases.append((typed, direct["verdict"] or direct["status"]))
            assert [e for _, e in cases] != [None, None]
            for typed, expected in cases:
                await tab.set_value(answer, typed)
                await tab.click(button)
                shown = await tab.wait_until(lambda e=expected: verdict() == e, WAIT)
                assert shown, (typed, tab.gui[out].get("content"))
        finally:
            await tab.close()

    run_in_thread(scenario)


def test_a_dead_gui_process_is_replaced_and_the_api_stays_up(lab: LabServer) -> None:
    old = gui_pid(lab)
    os.kill(old, signal.SIGKILL)
    deadline = time.monotonic() + 120
    new = None
    while time.monotonic() < deadline:
        assert lab.health() in (200, 503)  # the API answers throughout
        with contextlib.suppress(AssertionError):
            new = gui_pid(lab)
            if new != old:
                break
        time.sleep(0.2)
    assert new is not None and new != old, "no new GUI process"
    assert "starting a new one" in lab.output()
    # The new process runs before it serves: health says 503 "down" until it does.
    while time.monotonic() < deadline and lab.health() != 200:
        time.sleep(0.2)
    assert lab.health() == 200

    async def scenario() -> None:
        tab = await open_tab(f"ws://127.0.0.1:{lab.port}/", "after-restart", timeout=WAIT)
        try:
            assert tab.theta1() == 0.0  # the whole GUI, readout included
            await tab.move("θ1 (°)", 12.0)
            assert await tab.wait_until(lambda: tab.theta1() == 12.0, WAIT)
        finally:
            await tab.close()

    run_in_thread(scenario, limit=120.0)
    assert lab.alive()


def test_the_pipe_carries_checks_and_their_errors() -> None:
    gui_end, main_end = Pipe()
    asked: list[tuple[Any, ...]] = []

    def checker(*args: Any) -> dict[str, Any]:
        asked.append(args)
        if args[1] == "nope":
            raise ValueError("quantity: unknown 'nope'")
        return {"status": "checked", "verdict": "right", "args": list(args)}

    main = GuiProcess(GuiConfig(relay_secret="s"), checker=checker)
    remote = RemoteChecker(gui_end, threading.Lock())

    def main_side() -> None:
        for _ in range(2):
            kind, job, args = main_end.recv()
            assert kind == "check"
            main._check(main_end, job, args)

    def gui_side() -> None:
        for _ in range(2):
            kind, job, outcome = gui_end.recv()
            assert kind == "checked"
            remote.answered(job, outcome)

    threads = [threading.Thread(target=f, daemon=True) for f in (main_side, gui_side)]
    for thread in threads:
        thread.start()
    result = remote("1b", "A01_11", "cos(theta1)", "en", client="tab:7")
    assert result["verdict"] == "right"
    assert asked[0] == ("1b", "A01_11", "cos(theta1)", "en", "tab:7")
    with pytest.raises(ValueError, match="unknown 'nope'"):
        remote("1b", "nope", "0", "fr", client="tab:7")
    for thread in threads:
        thread.join(5)


def test_a_check_the_main_process_never_answers_is_busy_not_a_hang(
    monkeypatch: pytest.MonkeyPatch,
) -> None:
    monkeypatch.setattr("app.server.gui_process.CHECK_REPLY_TIMEOUT_S", 0.2)
    gui_end, _main_end = Pipe()
    remote = RemoteChecker(gui_end, threading.Lock())
    result = remote("1b", "A01_11", "0", "fr", client="tab:1")
    assert result["status"] == "busy" and result["verdict"] is None
    assert result["message"]  # the tab says so, in its language
    assert remote.waiting == {}


def test_a_gui_process_that_keeps_dying_is_restarted_forever_with_a_back_off() -> None:
    from app.server.gui_process import MAX_BACKOFF_S, RESTARTS_PER_MINUTE, backoff

    delays = [backoff(n) for n in range(1, 40)]
    assert delays[:RESTARTS_PER_MINUTE] == [0.0] * RESTARTS_PER_MINUTE  # at once, at first
    waits = delays[RESTARTS_PER_MINUTE:]
    assert all(d > 0 for d in waits)  # never "not restarting it"
    assert all(b >= a for a, b in itertools.pairwise(waits))
    assert waits[0] == 1.0 and waits[1] == 2.0 and max(waits) == MAX_BACKOFF_S


def test_health_says_why_while_the_gui_process_is_down() -> None:
    main = GuiProcess(GuiConfig(relay_secret="s"))
    assert main.problem() == "the GUI process is starting"  # never started: no port
    main._port, main._down_since = 0, time.monotonic()
    assert "restarting" in (main.problem() or "")
    main._retry_at = time.monotonic() + 8
    assert "restarting it in 8 s" in (main.problem() or "")
    main._port, main._retry_at = 1234, None
    main._ready.set()
    assert main.problem() is None


def idle(pid: int, limit_s: float = 180.0) -> bool:
    """Whether process ``pid`` stops using the CPU (under 0.05 s in a second) within
    ``limit_s``."""
    deadline = time.monotonic() + limit_s
    before = cpu_seconds(pid)
    while before is not None and time.monotonic() < deadline:
        time.sleep(1.0)
        after = cpu_seconds(pid)
        if after is not None and after - before < 0.05:
            return True
        before = after
    return False


def test_the_gui_process_is_ready_once_it_has_the_main_process_catalogue(
    monkeypatch: pytest.MonkeyPatch,
) -> None:
    """The GUI process does not derive the checker's catalogue (seconds of sympy on the
    cores the main process derives it on): it waits for the main process's."""
    send = GuiProcess._send_catalogue
    held: list[Any] = []
    monkeypatch.setattr(GuiProcess, "_send_catalogue", lambda _self, conn: held.append(conn))
    main = GuiProcess(GuiConfig(relay_secret="s"))
    main.start()
    try:
        assert main.port > 0 and len(held) == 1 and main.pid is not None
        # Listening, panels warmed, then idle (no derivation of its own): and not ready.
        assert idle(main.pid)
        assert not main.wait_ready(0.0)
        assert main.problem() == "the GUI process is starting"
        send(main, held[0])
        assert main.wait_ready(120.0)
        assert main.problem() is None
    finally:
        main.stop()
