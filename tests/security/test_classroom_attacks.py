"""A malicious student against the real ``scara-lab --classroom`` server.

Each attack is made over raw websockets speaking viser's protocol
(``tests/support/classroom_client.py``), the way a script would, not through the page. Each test
checks three things: the attack had no effect it should not have, no other tab's state changed (a
*witness* tab), and the attacker never gained the instructor's role.

The server runs with ``HTTPS_PROXY`` pointed at a local listener, so that if anything tried
to open viser's share tunnel (an HTTPS request to its share service), the listener would see
the ``CONNECT``. No network access is needed.
"""

from __future__ import annotations

import asyncio
import contextlib
import math
import os
import socket
import threading
import time
import urllib.error
import urllib.request
from collections.abc import Awaitable, Callable, Iterator
from typing import Any

import msgspec
import pytest
import websockets

from tests.support.classroom_client import (
    FOLLOW_LABELS,
    RESET_ALL_LABELS,
    REVEAL_LABELS,
    GuiClient,
    LabServer,
    camera_message,
    click_any,
    encode,
    login_instructor,
    open_tab,
    run_in_thread,
    running_server,
)

KEY = "ci-security-key-q8w"
THETA1 = "θ1 (°)"
D3 = "d3 (mm)"
WAIT = 20.0
QUIET = 1.0
EXTRA_ORIGIN = "https://lab.example.org"


class ProxyListener:
    """A TCP listener standing in for an HTTPS proxy: it records every request line."""

    def __init__(self) -> None:
        self.sock = socket.socket()
        self.sock.bind(("127.0.0.1", 0))
        self.sock.listen(16)
        self.sock.settimeout(0.2)
        self.port = int(self.sock.getsockname()[1])
        self.requests: list[str] = []
        self._stop = False
        self._thread = threading.Thread(target=self._serve, daemon=True)
        self._thread.start()

    def _serve(self) -> None:
        while not self._stop:
            try:
                conn, _ = self.sock.accept()
            except OSError:
                continue
            with conn:
                conn.settimeout(2.0)
                with contextlib.suppress(OSError):
                    data = conn.recv(4096)
                    self.requests.append(data.split(b"\r\n", 1)[0].decode("latin-1"))
                    conn.sendall(b"HTTP/1.1 502 Bad Gateway\r\nContent-Length: 0\r\n\r\n")

    def connects(self) -> list[str]:
        return [r for r in self.requests if r.startswith("CONNECT")]

    def close(self) -> None:
        self._stop = True
        self.sock.close()


@pytest.fixture(scope="module")
def proxy() -> Iterator[ProxyListener]:
    listener = ProxyListener()
    yield listener
    listener.close()


@pytest.fixture(scope="module")
def lab(proxy: ProxyListener) -> Iterator[LabServer]:
    url = f"http://127.0.0.1:{proxy.port}"
    env = {"HTTPS_PROXY": url, "https_proxy": url, "NO_PROXY": "", "no_proxy": ""}
    with running_server(KEY, env=env, args=("--allow-origin", EXTRA_ORIGIN)) as server:
        yield server


def run(scenario: Callable[[], Awaitable[None]], limit: float = 80.0) -> None:
    run_in_thread(scenario, limit, name="attack")


class Witness:
    """An honest tab whose state must not change while another tab attacks."""

    def __init__(self, tab: GuiClient) -> None:
        self.tab = tab
        self.uuids = set(tab.gui)
        self.theta1 = tab.theta1()
        self.role = tab.role()
        self.received: list[dict[str, Any]] = []
        tab.on_frame = lambda _at, messages: self.received.extend(messages)

    def unchanged(self) -> None:
        t = self.tab
        assert not t.closed, "the witness was disconnected"
        assert t.role() == self.role, t.status_text()
        assert t.theta1() == self.theta1
        assert set(t.gui) == self.uuids, "the witness's GUI was rebuilt"
        moved = [
            m
            for m in self.received
            if m.get("type") == "GuiUpdateMessage"
            and t.gui.get(m["uuid"], {}).get("type") == "GuiSliderMessage"
        ]
        assert not moved, moved


async def witness(lab: LabServer) -> Witness:
    tab = await open_tab(lab.ws, "witness")
    await asyncio.sleep(0.5)  # the tail of its GUI
    return Witness(tab)


def never_instructor(tab: GuiClient) -> None:
    assert tab.role() in ("student", "following", None), tab.status_text()


def listening_ports(pid: int) -> set[int]:
    """The TCP ports a process listens on (from /proc: its socket inodes in LISTEN state)."""
    inodes = set()
    for fd in os.listdir(f"/proc/{pid}/fd"):
        with contextlib.suppress(OSError):
            target = os.readlink(f"/proc/{pid}/fd/{fd}")
            if target.startswith("socket:["):
                inodes.add(target[8:-1])
    ports = set()
    for table in ("/proc/net/tcp", "/proc/net/tcp6"):
        with contextlib.suppress(OSError), open(table, encoding="ascii") as f:
            for line in f.readlines()[1:]:
                fields = line.split()
                if fields[3] == "0A" and fields[9] in inodes:  # 0A: LISTEN
                    ports.add(int(fields[1].rsplit(":", 1)[1], 16))
    return ports


def private_viser_port(lab: LabServer) -> int:
    """viser's private port: the one port the server's processes listen on besides the
    public one (it is the GUI process's)."""
    others: set[int] = set()
    for pid in lab.processes():
        with contextlib.suppress(OSError):
            others |= listening_ports(pid)
    others -= {lab.port}
    assert len(others) == 1, others
    return others.pop()


# ---- 1. viser's share tunnel --------------------------------------------------------------
def test_the_proxy_listener_sees_an_https_request(proxy: ProxyListener) -> None:
    """The detector works: an HTTPS request through the proxy is a CONNECT it records."""
    before = len(proxy.connects())
    handler = urllib.request.ProxyHandler({"https": f"http://127.0.0.1:{proxy.port}"})
    with contextlib.suppress(OSError):
        urllib.request.build_opener(handler).open("https://share.viser.studio/", timeout=5)
    assert len(proxy.connects()) == before + 1
    assert "share.viser.studio" in proxy.connects()[-1]


def test_share_url_request_through_the_relay_is_dropped(
    lab: LabServer, proxy: ProxyListener
) -> None:
    async def scenario() -> None:
        honest = await witness(lab)
        # A connection that never sends a camera message, and one that is a full tab.
        bare = await GuiClient(lab.ws, "bare").connect(camera=False)
        tab = await open_tab(lab.ws, "sharer")
        kinds: list[str] = []
        tab.on_frame = lambda _at, messages: kinds.extend(str(m.get("type")) for m in messages)
        before = len(proxy.connects())
        try:
            for client in (bare, tab):
                await client.send({"type": "ShareUrlRequest"})
            await asyncio.sleep(3.0)
            assert len(proxy.connects()) == before, proxy.connects()
            assert "ShareUrlUpdated" not in kinds, "a share URL was pushed to the tab"
            assert "ShareUrlRequest" in lab.output()  # dropped, and logged once
            honest.unchanged()
            never_instructor(tab)
        finally:
            for c in (bare, tab, honest.tab):
                await c.close()

    run(scenario)


def test_share_url_request_straight_to_viser_opens_nothing(
    lab: LabServer, proxy: ProxyListener
) -> None:
    """Even past the relay (someone on the server's machine, on viser's private port),
    viser's handler for the request is gone."""
    port = private_viser_port(lab)

    async def scenario() -> None:
        honest = await witness(lab)
        direct = await GuiClient(f"ws://127.0.0.1:{port}/", "direct").connect(camera=False)
        before = len(proxy.connects())
        try:
            await direct.send({"type": "ShareUrlRequest"})
            await asyncio.sleep(3.0)
            assert len(proxy.connects()) == before, proxy.connects()
            honest.unchanged()
        finally:
            await direct.close()
            await honest.tab.close()

    run(scenario)


def test_a_tab_straight_to_viser_is_closed_and_gets_no_gui(lab: LabServer) -> None:
    port = private_viser_port(lab)

    async def scenario() -> None:
        direct = await GuiClient(f"ws://127.0.0.1:{port}/", "direct").connect()
        await direct.wait_until(lambda: direct.closed, WAIT)
        assert direct.closed
        assert direct.theta1() is None and direct.role() is None

    run(scenario)


# ---- 2. cross-site websocket ----------------------------------------------------------------
@pytest.mark.parametrize(
    "origin", ["http://evil.example", "null", "http://127.0.0.1:1", "https://127.0.0.1.evil"]
)
def test_a_foreign_origin_is_refused(lab: LabServer, origin: str) -> None:
    async def scenario() -> None:
        with pytest.raises(websockets.InvalidStatus) as refused:
            await GuiClient(lab.ws, "foreign", headers={"Origin": origin}).connect(timeout=10)
        assert refused.value.response.status_code == 403

    run(scenario)
    assert "foreign page" in lab.output()


@pytest.mark.parametrize("origin", ["own", "localhost", EXTRA_ORIGIN])
def test_the_apps_own_origins_and_allowed_ones_are_accepted(lab: LabServer, origin: str) -> None:
    value = {
        "own": f"http://127.0.0.1:{lab.port}",
        "localhost": f"http://localhost:{lab.port}",
    }.get(origin, origin)

    async def scenario() -> None:
        tab = await open_tab(lab.ws, "own", headers={"Origin": value})
        assert tab.theta1() == 0.0
        await tab.close()

    run(scenario)


# ---- 3. the instructor cannot be locked out ------------------------------------------------
def test_guessing_from_fresh_tabs_never_locks_out_the_instructor(lab: LabServer) -> None:
    async def scenario() -> None:
        # 25 fresh tabs from one "machine" (127.0.0.2), each typing a wrong key.
        for i in range(25):
            tab = await open_tab(lab.ws, f"guesser{i}", local_address="127.0.0.2")
            key = tab.find_any(("Clé de l'enseignant", "Instructor passcode"), "GuiTextMessage")
            await tab.set_value(key, f"guess-{i}")
            await click_any(tab, ("Connexion enseignant", "Instructor login"))
            await tab.wait_until(lambda tab=tab: bool(tab.notifications), 5.0)
            never_instructor(tab)
            await tab.close()
        # The guessing machine is slowed down, even with the right key, in a fresh tab...
        late = await open_tab(lab.ws, "late", local_address="127.0.0.2")
        key = late.find_any(("Clé de l'enseignant", "Instructor passcode"), "GuiTextMessage")
        await late.set_value(key, KEY)
        await click_any(late, ("Connexion enseignant", "Instructor login"))
        await late.wait_until(lambda: bool(late.notifications), WAIT)
        never_instructor(late)
        # « Attendez N s… » or « Trop de clés fausses… : attendez une minute » (French tab).
        assert "ttendez" in str(late.notifications[-1]), late.notifications
        await late.close()
        # ...the instructor typing the key on another machine is not...
        teacher = await open_tab(lab.ws, "teacher", local_address="127.0.0.3")
        await login_instructor(teacher, KEY)
        assert teacher.role() == "instructor"
        await teacher.close()
        # ...and the private link works from anywhere, the guessing machine included.
        cookie = lab.instructor_cookie()
        linked = await open_tab(
            lab.ws, "linked", headers={"Cookie": cookie}, local_address="127.0.0.2"
        )
        assert await linked.wait_until(lambda: linked.role() == "instructor", WAIT)
        await linked.close()

    run(scenario, limit=150.0)


def test_a_forged_or_wrong_instructor_cookie_gives_nothing(lab: LabServer) -> None:
    async def scenario() -> None:
        for cookie in ("scara_lab_instructor=guess", "scara_lab_instructor=" + "A" * 43, ""):
            tab = await open_tab(lab.ws, "forger", headers={"Cookie": cookie} if cookie else {})
            await asyncio.sleep(0.3)
            never_instructor(tab)
            await tab.close()
        # The link with a wrong token is a plain 404, and sets no cookie.
        with pytest.raises(urllib.error.HTTPError) as missing:
            urllib.request.urlopen(lab.http + "/instructor?token=guess", timeout=10)
        assert missing.value.code == 404
        assert missing.value.headers.get("set-cookie") is None

    run(scenario)


def test_a_one_megabyte_key_is_refused_and_the_server_stays_up(lab: LabServer) -> None:
    async def scenario() -> None:
        honest = await witness(lab)
        tab = await open_tab(lab.ws, "huge-key", local_address="127.0.0.4")
        try:
            key = tab.find_any(("Clé de l'enseignant", "Instructor passcode"), "GuiTextMessage")
            await tab.set_value(key, "k" * 1_000_000)
            await click_any(tab, ("Connexion enseignant", "Instructor login"))
            await tab.wait_until(lambda: bool(tab.notifications), WAIT)
            never_instructor(tab)
            assert lab.alive() and lab.health() == 200
            honest.unchanged()
        finally:
            await tab.close()
            await honest.tab.close()

    run(scenario)


def test_the_key_is_not_on_the_command_line(lab: LabServer) -> None:
    """Neither the server's command line nor its GUI process's (nor any process below it)
    shows the key; the GUI process gets it through a pipe."""
    processes = lab.processes()
    assert len(processes) >= 3  # the server, the GUI process, the checker's forkserver
    for pid in processes:
        with contextlib.suppress(FileNotFoundError), open(f"/proc/{pid}/cmdline", "rb") as f:
            assert KEY.encode() not in f.read(), pid


# ---- 4. values from the browser are checked ------------------------------------------------
@pytest.mark.parametrize(
    ("forged", "shown"),
    [(math.nan, 0.0), (math.inf, 0.0), (-math.inf, 0.0), (1e308, 105.0), (-1e308, -105.0)],
)
def test_a_forged_slider_value_is_clamped_with_a_notice(
    lab: LabServer, forged: float, shown: float
) -> None:
    async def scenario() -> None:
        honest = await witness(lab)
        tab = await open_tab(lab.ws, "forger")
        try:
            uuid = tab.find(THETA1, "GuiSliderMessage")
            await tab.send({"type": "GuiUpdateMessage", "uuid": uuid, "updates": {"value": forged}})
            assert await tab.wait_until(lambda: bool(tab.notifications), WAIT)
            assert await tab.wait_until(lambda: tab.theta1() == shown, WAIT), tab.theta1()
            assert await tab.wait_until(lambda: tab.gui[uuid]["value"] == shown, WAIT), tab.gui[
                uuid
            ].get("value")
            # The tab is not broken: the next honest move works.
            await tab.move(THETA1, 20.0)
            assert await tab.wait_until(lambda: tab.theta1() == 20.0, WAIT)
            honest.unchanged()
        finally:
            await tab.close()
            await honest.tab.close()

    run(scenario)


def test_a_value_of_the_wrong_type_is_dropped_before_viser(lab: LabServer) -> None:
    """A string for a slider ("abc", which viser would cast with float() and raise on), a
    number for a dropdown, a short list for a vector: dropped in the GUI process, with one
    line in the log and no traceback; the tab and the class go on."""

    async def scenario() -> None:
        honest = await witness(lab)
        tab = await open_tab(lab.ws, "type-forger")
        try:
            slider = tab.find(THETA1, "GuiSliderMessage")
            language = tab.find("Langue / Language", "GuiDropdownMessage")
            for uuid, value in ((slider, "abc"), (slider, [1.0]), (slider, True), (language, 3)):
                await tab.send(
                    {"type": "GuiUpdateMessage", "uuid": uuid, "updates": {"value": value}}
                )
            await asyncio.sleep(QUIET)
            await tab.move(THETA1, 21.0)  # the slider still works
            assert await tab.wait_until(lambda: tab.theta1() == 21.0, WAIT)
            honest.unchanged()
        finally:
            await tab.close()
            await honest.tab.close()

    run(scenario)
    out = lab.output()
    assert "dropped a GUI value that does not fit 'θ1 (°)'" in out, out[-2000:]
    assert "could not convert string to float" not in out and "Traceback" not in out


def test_structured_and_foreign_gui_updates_are_dropped(lab: LabServer) -> None:
    """A GUI update that touches anything but a value (its callbacks, its range, a hidden
    instructor button's visibility) or carries a structure never reaches viser."""

    async def scenario() -> None:
        honest = await witness(lab)
        tab = await open_tab(lab.ws, "prop-forger")
        try:
            slider = tab.find(THETA1, "GuiSliderMessage")
            reveal = tab.find_any(REVEAL_LABELS, "GuiButtonMessage")
            forged = [
                {"update_cb": 1},
                {"max": 1e9},
                {"visible": True},
                {"value": 30.0, "min": -1e9},
                {"value": {"nested": [1, 2, 3]}},
            ]
            for updates in forged:
                for uuid in (slider, reveal):
                    await tab.send({"type": "GuiUpdateMessage", "uuid": uuid, "updates": updates})
            await asyncio.sleep(QUIET)
            assert tab.gui[reveal].get("visible") is False
            await tab.move(THETA1, 33.0)  # the slider's range and callbacks are intact
            assert await tab.wait_until(lambda: tab.theta1() == 33.0, WAIT)
            never_instructor(tab)
            honest.unchanged()
            assert "GuiUpdateMessage other than a value" in lab.output()
        finally:
            await tab.close()
            await honest.tab.close()

    run(scenario)


# ---- 5. a move during the build is not lost ------------------------------------------------
def test_a_move_while_the_gui_is_built_is_applied(lab: LabServer) -> None:
    async def scenario() -> None:
        tab = GuiClient(lab.ws, "early-mover")
        await tab.connect()
        try:
            # As soon as the θ1 slider exists, long before the rest of the GUI.
            assert await tab.wait_until(
                lambda: any(e.get("label") == THETA1 for e in tab.gui.values()), WAIT
            )
            await tab.move(THETA1, 42.0)
            assert await tab.wait_until(tab.ready, WAIT)
            assert await tab.wait_until(lambda: tab.theta1() == 42.0, WAIT), tab.theta1()
            await asyncio.sleep(QUIET)
            assert tab.theta1() == 42.0
            assert tab.gui[tab.find(THETA1, "GuiSliderMessage")]["value"] == 42.0
        finally:
            await tab.close()
        assert "IndexError" not in lab.output()

    run(scenario)


# ---- attacks that already held, kept held --------------------------------------------------
def test_a_student_pressing_instructor_controls_and_forging_other_tabs_ids(
    lab: LabServer,
) -> None:
    async def scenario() -> None:
        honest = await witness(lab)
        teacher = await open_tab(lab.ws, "teacher", headers={"Cookie": lab.instructor_cookie()})
        assert await teacher.wait_until(lambda: teacher.role() == "instructor", WAIT)
        tab = await open_tab(lab.ws, "intruder")
        try:
            await tab.set_value(tab.find_any(FOLLOW_LABELS, "GuiCheckboxMessage"), True)
            await click_any(tab, REVEAL_LABELS)
            await click_any(tab, RESET_ALL_LABELS)
            for uuid in list(honest.tab.gui) + list(teacher.gui):  # others' ids, every one
                await tab.send({"type": "GuiUpdateMessage", "uuid": uuid, "updates": {"value": 1}})
            await asyncio.sleep(QUIET)
            never_instructor(tab)
            honest.unchanged()
            assert teacher.role() == "instructor" and teacher.theta1() == 0.0
        finally:
            for t in (tab, teacher, honest.tab):
                await t.close()

    run(scenario)


def test_a_flood_does_not_stop_the_class(lab: LabServer) -> None:
    async def scenario() -> None:
        honest = await witness(lab)
        tab = await open_tab(lab.ws, "flooder")
        try:
            uuid = tab.find(THETA1, "GuiSliderMessage")
            d3 = tab.find(D3, "GuiSliderMessage")
            for i in range(2000):
                await tab.send(
                    {"type": "GuiUpdateMessage", "uuid": uuid, "updates": {"value": i % 90 * 1.0}}
                )
                await tab.send({"type": "ShareUrlRequest"})
            await tab.send({"type": "GuiUpdateMessage", "uuid": d3, "updates": {"value": 77.0}})
            started = time.perf_counter()
            assert lab.health(timeout=5.0) == 200
            print(f"/api/health during the flood: {(time.perf_counter() - started) * 1000:.0f} ms")
            # The flooder's last value wins in its own tab; the witness is untouched.
            assert await tab.wait_until(lambda: "d3 = 77" in (tab.html("readout-q") or ""), 60)
            honest.unchanged()
            other = await open_tab(lab.ws, "after-flood")
            assert other.theta1() == 0.0
            await other.close()
        finally:
            await tab.close()
            await honest.tab.close()

    run(scenario, limit=120.0)


def test_messages_before_the_handshake_and_malformed_frames(lab: LabServer) -> None:
    async def scenario() -> None:
        honest = await witness(lab)
        raw = await websockets.connect(
            lab.ws, subprotocols=[websockets.Subprotocol(f"viser-v{_viser_version()}")]
        )
        try:
            # Before any camera message: GUI updates for ids it cannot know, then garbage.
            for uuid in list(honest.tab.gui)[:20]:
                await raw.send(
                    encode({"type": "GuiUpdateMessage", "uuid": uuid, "updates": {"value": 9}})
                )
            for frame in (
                b"",
                b"\xff" * 64,
                b"\x00" * 10_000,
                msgspec.msgpack.encode([1, 2, 3]),
                msgspec.msgpack.encode({"type": 12}),
                msgspec.msgpack.encode({"type": "ViewerCameraMessage"}),  # missing fields
                msgspec.msgpack.encode({"nested": [[[[[[[[[[1]]]]]]]]]]}),
                os.urandom(4096),
            ):
                await raw.send(frame)
            await raw.send("a text frame")
            await raw.send(encode(camera_message()))
            await asyncio.sleep(QUIET)
            assert lab.alive() and lab.health() == 200
            honest.unchanged()
            fresh = await open_tab(lab.ws, "fresh")
            assert fresh.theta1() == 0.0
            await fresh.close()
        finally:
            with contextlib.suppress(Exception):
                await raw.close()
            await honest.tab.close()

    run(scenario)


def _deep_gui_update(depth: int) -> bytes:
    """A GuiUpdateMessage whose value is a map nested ``depth`` deep (6 KB for 2,000)."""
    head = msgspec.msgpack.encode({"type": "GuiUpdateMessage", "uuid": "u"})
    body = b"\x83" + head[1:] + b"\xa7updates" + b"\x81\xa5value"
    return body + b"\x81\xa1a" * depth + b"\xc0"


def test_a_message_nested_2000_deep_is_dropped_counted_and_logged(lab: LabServer) -> None:
    async def scenario() -> None:
        honest = await witness(lab)
        attacker = await open_tab(lab.ws, "deep")
        try:
            frame = _deep_gui_update(2000)
            assert len(frame) < 7000
            for _ in range(3):
                await attacker.ws.send(frame)
            await asyncio.sleep(QUIET)
            assert not attacker.closed  # dropped, not a crash of its relay
            await attacker.move(THETA1, 7.0)  # and the tab still works
            assert await attacker.wait_until(lambda: attacker.theta1() == 7.0, WAIT)
            honest.unchanged()
        finally:
            await attacker.close()
            await honest.tab.close()

    run(scenario)
    assert "nested too deeply" in lab.output()


def _viser_version() -> str:
    import viser

    return str(viser.__version__)


def test_a_hostile_address_through_the_page_channel_is_clamped(lab: LabServer) -> None:
    """The text input by which the page tells its address is a GUI value like any other:
    any text is read as numbers only, clamped, never evaluated, and the tab keeps working."""

    async def scenario() -> None:
        honest = await witness(lab)
        tab = await open_tab(lab.ws, "address-forger")
        try:
            channel = tab.find("scara-lab-address", "GuiTextMessage")
            for text in (
                "q=1e308,nan,-5,__import__('os')&lang=<img src=x onerror=alert(1)>",
                "?" + "q=1,2,3,4&" * 200,
                "tab=../../etc&theta3=45&qd=9e9,9e9,9e9,9e9",
                "\x00\x01\x02",
            ):
                await tab.set_value(channel, text)
            await tab.set_value(channel, "q=500,-500,999,0&qdd=1,2,3,4")
            # The first text already gives θ1 = 105°: wait for the last one's whole pose.
            last = ("θ1 = 105.0°", "θ2 = -150.0°", "d3 = 210.0 mm")
            assert await tab.wait_until(
                lambda: all(p in (tab.html("readout-q") or "") for p in last), WAIT
            ), tab.html("readout-q")
            readout = tab.html("readout-q") or ""
            assert "<img" not in readout and "onerror" not in readout
            assert any("Adresse" in str(n) or "Address" in str(n) for n in tab.notifications)
            # Still a working tab: the first move after the addresses is applied (a late
            # callback for an address already applied must not undo it).
            await tab.move(THETA1, 12.0)
            assert await tab.wait_until(lambda: tab.theta1() == 12.0, WAIT), tab.html("readout-q")
            never_instructor(tab)
            honest.unchanged()
            assert lab.alive() and lab.health() == 200
        finally:
            await tab.close()
            await honest.tab.close()

    run(scenario)
