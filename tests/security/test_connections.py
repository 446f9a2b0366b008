"""No client can hold the server's sockets: the real server under the common Linux limit of
1,024 open files (``prlimit --nofile=1024``).

One machine (127.0.0.66) opens 1,000 connections: half send nothing, half send the start of
a request's headers and never finish them. Meanwhile an honest student keeps moving a
slider, a new student opens a tab, and a monitor asks ``/api/health``. What is asserted:
beyond its share the attacker's connections are closed at once, the rest once the header
timeout has passed; health stays 200; the honest moves and the new tab are answered; the
log has no "Too many open files". Figures are printed.
"""

from __future__ import annotations

import asyncio
import contextlib
import shutil
import socket
import threading
import time
from collections.abc import Iterator

import pytest

from app.api.limits import BODY_TIMEOUT_S
from app.server.connections import HEADER_TIMEOUT_S, PER_ADDRESS
from tests.support.classroom_client import LabServer, open_tab, run_in_thread, running_server
from tests.support.load import HealthProbe, HonestStudent, figures, post_json

KEY = "ci-connections-key-k2"
ATTACKER = "127.0.0.66"
CONNECTIONS = 1000


@pytest.fixture(scope="module")
def lab() -> Iterator[LabServer]:
    prlimit = shutil.which("prlimit")
    if prlimit is None:
        pytest.fail("prlimit (util-linux) is needed to run the server under 1,024 open files")
    with running_server(KEY, prefix=(prlimit, "--nofile=1024")) as server:
        yield server


def _closed(sock: socket.socket) -> bool:
    """The server closed it (end of file or reset), without blocking."""
    try:
        return sock.recv(1, socket.MSG_DONTWAIT | socket.MSG_PEEK) == b""
    except BlockingIOError:
        return False
    except OSError:
        return True


def test_a_thousand_slow_connections_from_one_machine_do_not_lock_the_class_out(
    lab: LabServer,
) -> None:
    with open(f"/proc/{lab.pid}/limits", encoding="ascii") as f:
        assert any(line.startswith("Max open files") and " 1024 " in line for line in f)
    socks: list[socket.socket] = []
    result: dict[str, object] = {}

    async def scenario() -> None:
        student = await HonestStudent(lab.ws).open()
        with HealthProbe(lab.port) as health:
            moving = asyncio.create_task(student.keep_moving())
            opened = time.monotonic()
            for k in range(CONNECTIONS):
                s = socket.socket()
                s.setblocking(True)
                s.bind((ATTACKER, 0))
                try:
                    s.connect(("127.0.0.1", lab.port))
                    if k % 2:
                        s.sendall(b"GET /api/health HTTP/1.1\r\nHost: x\r\n")  # never finished
                except OSError:
                    pass
                socks.append(s)
                if k % 50 == 0:
                    await asyncio.sleep(0)
            await asyncio.sleep(1.0)
            at_once = sum(_closed(s) for s in socks)
            started = time.perf_counter()
            newcomer = await open_tab(lab.ws, "newcomer", 60.0, local_address="127.0.0.3")
            new_tab = time.perf_counter() - started
            await newcomer.close()
            while time.monotonic() - opened < HEADER_TIMEOUT_S + 20:
                if all(_closed(s) for s in socks):
                    break
                await asyncio.sleep(0.5)
            all_closed_after = time.monotonic() - opened
            student.stop()
            await moving
        result.update(
            at_once=at_once,
            still_open=sum(not _closed(s) for s in socks),
            all_closed_after=all_closed_after,
            new_tab=new_tab,
            during=student.latencies,
            lost=student.lost,
            health=health.answers,
        )
        await student.close()

    try:
        run_in_thread(scenario, limit=180.0)
    finally:
        for s in socks:
            with contextlib.suppress(OSError):
                s.close()
    print(
        f"\n{CONNECTIONS} slow connections from one machine, the server under 1,024 open files:"
        f"\n  closed at once: {result['at_once']} (over {PER_ADDRESS} from one address)"
        f"\n  all closed after {result['all_closed_after']:.1f} s (header timeout "
        f"{HEADER_TIMEOUT_S:g} s); still open: {result['still_open']}"
        f"\n  a new tab meanwhile: {result['new_tab']:.2f} s"
        f"\n  honest readout: {figures(result['during'])}, lost {result['lost']}"  # type: ignore[arg-type]
        f"\n  health: {figures([t for _, t in result['health']])}, statuses "  # type: ignore[union-attr]
        f"{sorted({s for s, _ in result['health']})}"  # type: ignore[union-attr]
    )
    assert result["at_once"] >= CONNECTIONS - PER_ADDRESS  # type: ignore[operator]
    assert result["still_open"] == 0
    assert result["lost"] == 0
    assert {s for s, _ in result["health"]} == {200}  # type: ignore[union-attr]
    output = lab.output()
    assert "Too many open files" not in output and "Errno 24" not in output, output
    assert "refused a connection from 127.0.0.66" in output


#: Connections that send their headers, then their body a byte every half second.
TRICKLERS = 10


def _trickle(port: int, path: str, source: str, out: list[tuple[str, float, bool]]) -> None:
    """Headers of a 100,000-byte body, then a space every 0.5 s until the server answers;
    records the status line, the seconds from the headers to it, and whether the server
    closed the connection after it."""
    s = socket.create_connection(("127.0.0.1", port), timeout=5.0, source_address=(source, 0))
    try:
        s.sendall(
            f"POST {path} HTTP/1.1\r\nHost: x\r\nContent-Type: application/json\r\n"
            "Content-Length: 100000\r\n\r\n[".encode()
        )
        s.settimeout(None)  # blocking: MSG_DONTWAIT alone says when nothing came yet
        started = time.monotonic()
        while time.monotonic() - started < BODY_TIMEOUT_S + 30:
            try:
                head = s.recv(65536, socket.MSG_DONTWAIT)
            except BlockingIOError:
                head = None
            except OSError:
                head = b""
            if head is not None:
                took = time.monotonic() - started
                data = head
                with contextlib.suppress(OSError):
                    while chunk := s.recv(65536):
                        data += chunk
                out.append((data.split(b"\r\n", 1)[0].decode(errors="replace"), took, True))
                return
            with contextlib.suppress(OSError):
                s.sendall(b" ")
            time.sleep(0.5)
        out.append(("still open", time.monotonic() - started, False))
    finally:
        s.close()


def test_bodies_trickled_a_byte_at_a_time_are_cut_off_and_hold_no_worker(lab: LabServer) -> None:
    """10 connections send their headers, then their body a byte every half second, to the
    heavy endpoints: each is answered 408 and closed once the body timeout has passed;
    meanwhile another student's batch is answered (no worker waits for a body), health
    stays 200 and every honest move is answered."""
    cut: list[tuple[str, float, bool]] = []
    result: dict[str, object] = {}

    async def scenario() -> None:
        student = await HonestStudent(lab.ws).open()
        with HealthProbe(lab.port) as health:
            moving = asyncio.create_task(student.keep_moving())
            threads = [
                threading.Thread(
                    target=_trickle,
                    args=(lab.port, path, f"127.0.0.{70 + k}", cut),
                    daemon=True,
                )
                for k, path in enumerate(["/api/panels/batch", "/api/grade"] * (TRICKLERS // 2))
            ]
            for t in threads:
                t.start()
            await asyncio.sleep(2.0)
            started = time.perf_counter()
            batch = await asyncio.to_thread(
                post_json,
                lab.port,
                "/api/panels/batch",
                [{"q": [0, 0.5, 0.1, 0]}] * 100,
                "127.0.0.4",
            )
            result["batch"] = (batch[0], time.perf_counter() - started)
            for t in threads:
                await asyncio.to_thread(t.join, BODY_TIMEOUT_S + 40)
            student.stop()
            await moving
        result.update(during=student.latencies, lost=student.lost, health=health.answers)
        await student.close()

    run_in_thread(scenario, limit=BODY_TIMEOUT_S + 120)
    took = [t for _s, t, _c in cut]
    print(
        f"\n{TRICKLERS} bodies trickled a byte every 0.5 s (body timeout {BODY_TIMEOUT_S:g} s):"
        f"\n  answers {sorted({s for s, _t, _c in cut})}, after {min(took):.1f}-{max(took):.1f} s"
        f"\n  another student's batch meanwhile: {result['batch']}"
        f"\n  honest readout: {figures(result['during'])}, lost {result['lost']}"  # type: ignore[arg-type]
        f"\n  health: {figures([t for _, t in result['health']])}"  # type: ignore[union-attr]
    )
    assert len(cut) == TRICKLERS
    assert all(status.startswith("HTTP/1.1 408") and closed for status, _t, closed in cut), cut
    assert result["batch"][0] == 200  # type: ignore[index]
    assert result["lost"] == 0
    assert {s for s, _ in result["health"]} == {200}  # type: ignore[union-attr]
