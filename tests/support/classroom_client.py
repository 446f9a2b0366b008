"""A browser tab without a browser: a raw websocket client that speaks viser's protocol.

Used by ``tests/app/server/test_classroom_server.py`` and ``benchmarks/bench_classroom.py`` to
drive the real ``scara-lab --classroom`` server with many simulated tabs. What it does is
what viser 1.1.1's own client (``viser/client/src``) does:

* it opens ``ws://host:port/`` with the subprotocol ``viser-v<viser.__version__>`` (the
  server closes any other version with code 1002);
* it sends a ``ViewerCameraMessage`` first: viser runs ``on_client_connect`` (where SCARA
  Lab builds the tab's :class:`~app.gui.session.Session`) only after the first camera
  message of a connection (``viser/_viser.py``, ``handle_camera_message``);
* every server frame is ``[8 bytes inner length][8 bytes compressed length][zstd(msgpack
  {"messages": [...], "timestampSec", "binaryBufferLengths"})][raw binary buffers]``
  (``viser/infra/_infra.py``, ``_message_producer``); each message is a dict with a
  ``"type"`` (the message class name) and the dataclass fields;
* it keeps the GUI the server built: ``Gui*Message`` (with ``uuid``, ``value``, ``props``)
  creates an element, ``GuiUpdateMessage {uuid, updates}`` changes its value or props,
  ``GuiRemoveMessage {uuid}`` removes it; ``NotificationShowMessage`` is a toast;
* it sends what the browser sends, plain msgpack (no zstd) of one message: a slider move,
  a typed text, a ticked checkbox are ``{"type": "GuiUpdateMessage", "uuid": ..., "updates":
  {"value": ...}}`` (``ControlPanel/Generated.tsx``, ``setValue``), and a button click is
  the same with ``{"value": True}`` (``components/Button.tsx``).
"""

from __future__ import annotations

import asyncio
import contextlib
import math
import os
import re
import signal
import socket
import subprocess
import sys
import tempfile
import threading
import time
import urllib.error
import urllib.request
from collections.abc import Callable, Iterator
from pathlib import Path
from typing import Any

import msgspec
import viser
import websockets
import zstandard

SUBPROTOCOL = f"viser-v{viser.__version__}"
#: The repository root (the servers started here run its code).
ROOT = Path(__file__).resolve().parents[2]

#: The pose readout of a tab (``app/html/render.py``, ``status_html``).
READOUT_THETA1 = re.compile(r'data-testid="readout-q"[^>]*>θ1 = (-?\d+(?:\.\d+)?)°')
#: The classroom status of a tab (``app/gui/classroom_panel.py``).
CLASSROOM_STATUS = re.compile(
    r'data-testid="classroom-status" data-role="(\w+)"[^>]*>([^<]*)</div>', re.S
)
#: The instructor's "N students connected" (French, the default, or English).
STUDENT_COUNT = re.compile(r"(\d+) (?:étudiant|student)")

_decoder = msgspec.msgpack.Decoder()
_encoder = msgspec.msgpack.Encoder()


def decode_frame(data: bytes) -> list[dict[str, Any]]:
    """The messages of one server->client websocket frame."""
    inner_len = int.from_bytes(data[0:8], "little")
    compressed_len = int.from_bytes(data[8:16], "little")
    inner = zstandard.ZstdDecompressor().decompress(
        data[16 : 16 + compressed_len], max_output_size=inner_len
    )
    payload = _decoder.decode(inner)
    return list(payload["messages"])


def encode(message: dict[str, Any]) -> bytes:
    """One client->server message, as the browser encodes it (``msgpack.encode``)."""
    return _encoder.encode(message)


def camera_message() -> dict[str, Any]:
    """The ``ViewerCameraMessage`` the browser sends once its canvas exists."""
    return {
        "type": "ViewerCameraMessage",
        "wxyz": [1.0, 0.0, 0.0, 0.0],
        "position": [0.55, -1.05, 0.45],
        "fov": 0.87,
        "near": 0.01,
        "far": 1000.0,
        "image_height": 720,
        "image_width": 1280,
        "look_at": [0.3, 0.0, -0.12],
        "up_direction": [0.0, 0.0, 1.0],
    }


def gui_update(uuid: str, value: Any) -> dict[str, Any]:
    """A slider moved, a text typed, a box ticked or (``True``) a button clicked."""
    return {"type": "GuiUpdateMessage", "uuid": uuid, "updates": {"value": value}}


class GuiClient:
    """One simulated tab: its websocket, the GUI the server sent it, and what it received."""

    def __init__(
        self,
        url: str,
        name: str = "tab",
        headers: dict[str, str] | None = None,
        local_address: str | None = None,
    ) -> None:
        self.url = url
        self.name = name
        #: Connect from this loopback address (127.0.0.2, …): another "machine" of the class.
        self.local_address = local_address
        #: Extra handshake headers: a browser's ``Origin``, the instructor link's ``Cookie``.
        self.headers = headers or {}
        self.ws: Any = None
        self.gui: dict[str, dict[str, Any]] = {}
        self.notifications: list[dict[str, Any]] = []
        self.bytes_in = 0
        self.frames_in = 0
        self.messages_in = 0
        self.connected_at = 0.0
        self.closed = False
        self.close_error: BaseException | None = None
        #: (arrival time, θ1 shown) each time the readout's θ1 changed (``record_readout``).
        self.readout_log: list[tuple[float, float]] = []
        #: (arrival time, θ1 of the arm drawn) each time the arm's joint 1 turned (frame
        #: ``/R0/R1`` of the scene: the class's shared arm for a follower), with ``record_readout``.
        self.arm_log: list[tuple[float, float]] = []
        self.record_readout = False
        #: Called with (arrival time, messages) for every frame.
        self.on_frame: Callable[[float, list[dict[str, Any]]], None] | None = None
        self._changed = asyncio.Event()
        self._reader: asyncio.Task[None] | None = None
        self._theta1: float | None = None

    # ---- connection ---------------------------------------------------------------------------
    async def connect(self, timeout: float = 30.0, camera: bool = True) -> GuiClient:
        self.ws = await websockets.connect(
            self.url,
            subprotocols=[SUBPROTOCOL],  # type: ignore[list-item]
            max_size=None,
            compression=None,
            open_timeout=timeout,
            ping_interval=None,
            additional_headers=self.headers,
            **({"local_addr": (self.local_address, 0)} if self.local_address else {}),
        )
        self.connected_at = time.perf_counter()
        self._reader = asyncio.create_task(self._read())
        if camera:
            await self.send(camera_message())
        return self

    async def _read(self) -> None:
        try:
            async for data in self.ws:
                now = time.perf_counter()
                if not isinstance(data, bytes):
                    continue
                self.bytes_in += len(data)
                self.frames_in += 1
                messages = decode_frame(data)
                self.messages_in += len(messages)
                for m in messages:
                    self._apply(now, m)
                if self.on_frame is not None:
                    self.on_frame(now, messages)
                self._changed.set()
        except websockets.ConnectionClosed as exc:
            self.close_error = exc
        except Exception as exc:  # a bad frame is a finding, not a hang
            self.close_error = exc
        finally:
            self.closed = True
            self._changed.set()

    def _apply(self, now: float, m: dict[str, Any]) -> None:
        kind = m.get("type", "")
        if kind == "GuiUpdateMessage":
            element = self.gui.get(m["uuid"])
            if element is not None:
                element.update(m["updates"])
                content = m["updates"].get("content")
                if content is not None:
                    self._saw_html(now, content)
        elif kind == "GuiRemoveMessage":
            self.gui.pop(m["uuid"], None)
        elif kind == "SetOrientationMessage" and m.get("name") == "/R0/R1":
            if self.record_readout:
                w, _, _, z = m["wxyz"]
                theta1 = round(math.degrees(2.0 * math.atan2(z, w)), 2)
                if not self.arm_log or self.arm_log[-1][1] != theta1:
                    self.arm_log.append((now, theta1))
        elif kind in ("NotificationShowMessage", "NotificationUpdateMessage"):
            self.notifications.append({"time": now, **m["props"]})
        elif kind.startswith("Gui") and "uuid" in m and isinstance(m.get("props"), dict):
            element = {"type": kind, "uuid": m["uuid"], **m["props"]}
            if "value" in m:
                element["value"] = m["value"]
            if "container_uuid" in m:
                element["container_uuid"] = m["container_uuid"]
            self.gui[m["uuid"]] = element
            content = m["props"].get("content")
            if content is not None:
                self._saw_html(now, content)

    def _saw_html(self, now: float, content: str) -> None:
        if not self.record_readout:
            return
        match = READOUT_THETA1.search(content)
        if match:
            theta1 = float(match.group(1))
            if theta1 != self._theta1:
                self._theta1 = theta1
                self.readout_log.append((now, theta1))

    async def send(self, message: dict[str, Any]) -> None:
        await self.ws.send(encode(message))

    async def close(self) -> None:
        """A tab closed politely (close frame)."""
        if self.ws is not None:
            with contextlib.suppress(Exception):
                await asyncio.wait_for(self.ws.close(), 5.0)
        await self._stop_reader()

    def abort(self) -> None:
        """A tab that vanishes: the TCP connection dropped, no close frame."""
        if self.ws is not None:
            transport = self.ws.transport
            if transport is not None:
                transport.abort()

    async def _stop_reader(self) -> None:
        if self._reader is not None:
            self._reader.cancel()
            with contextlib.suppress(asyncio.CancelledError, Exception):
                await self._reader

    # ---- the GUI ------------------------------------------------------------------------------
    def find(self, label: str, kind: str | None = None) -> str:
        """The uuid of the element with this label (and message type, e.g. GuiSliderMessage)."""
        for uuid, element in self.gui.items():
            if element.get("label") == label and (kind is None or element["type"] == kind):
                return uuid
        raise KeyError(f"{self.name}: no GUI element labelled {label!r}")

    def find_any(self, labels: tuple[str, ...], kind: str | None = None) -> str:
        """The uuid of the first element found with one of these labels (French, English)."""
        for label in labels:
            with contextlib.suppress(KeyError):
                return self.find(label, kind)
        raise KeyError(f"{self.name}: none of {labels}")

    def html(self, testid: str) -> str | None:
        """The content of the html element that holds ``data-testid="<testid>"``."""
        needle = f'data-testid="{testid}"'
        for element in self.gui.values():
            content = element.get("content")
            if isinstance(content, str) and needle in content:
                return content
        return None

    def theta1(self) -> float | None:
        """θ1 in the pose readout, as shown (degrees)."""
        content = self.html("readout-q")
        match = READOUT_THETA1.search(content or "")
        return float(match.group(1)) if match else None

    def role(self) -> str | None:
        """The classroom role the tab shows: instructor, following or student."""
        match = CLASSROOM_STATUS.search(self.html("classroom-status") or "")
        return match.group(1) if match else None

    def status_text(self) -> str:
        match = CLASSROOM_STATUS.search(self.html("classroom-status") or "")
        return match.group(2) if match else ""

    def student_count(self) -> int | None:
        """The instructor's "N students connected"."""
        if self.role() != "instructor":
            return None
        match = STUDENT_COUNT.search(self.status_text())
        return int(match.group(1)) if match else None

    def ready(self) -> bool:
        """The tab has its GUI: sliders, the readout and the classroom status."""
        return self.theta1() is not None and self.role() is not None

    async def wait_until(self, predicate: Callable[[], bool], timeout: float = 20.0) -> bool:
        """Wait (without polling the server) until ``predicate()``; False on timeout/close."""
        deadline = time.perf_counter() + timeout
        while True:
            if predicate():
                return True
            if self.closed:
                return predicate()
            left = deadline - time.perf_counter()
            if left <= 0:
                return False
            self._changed.clear()
            with contextlib.suppress(asyncio.TimeoutError):
                await asyncio.wait_for(self._changed.wait(), left)

    async def set_value(self, uuid: str, value: Any) -> None:
        """Change an input as the browser does: locally first, then tell the server."""
        element = self.gui.get(uuid)
        if element is not None and element["type"] != "GuiButtonMessage":
            element["value"] = value
        await self.send(gui_update(uuid, value))

    async def click(self, uuid: str) -> None:
        await self.send(gui_update(uuid, True))

    async def move(self, label: str, value: float) -> None:
        """Drag the slider with this label to ``value`` (in its display unit)."""
        await self.set_value(self.find(label, "GuiSliderMessage"), float(value))


async def open_tab(
    url: str,
    name: str = "tab",
    timeout: float = 30.0,
    headers: dict[str, str] | None = None,
    local_address: str | None = None,
) -> GuiClient:
    """A connected tab whose GUI has arrived."""
    tab = await GuiClient(url, name, headers, local_address).connect(timeout)
    if not await tab.wait_until(tab.ready, timeout):
        await tab.close()
        raise TimeoutError(f"{name}: no GUI within {timeout} s (closed={tab.closed})")
    return tab


async def login_instructor(tab: GuiClient, key: str, follow: bool | None = None) -> None:
    """Type the key, click the login button (labels in French or English), wait for the role."""
    key_uuid = tab.find_any(("Clé de l'enseignant", "Instructor passcode"), "GuiTextMessage")
    login = tab.find_any(("Connexion enseignant", "Instructor login"), "GuiButtonMessage")
    await tab.set_value(key_uuid, key)
    await tab.click(login)
    if not await tab.wait_until(lambda: tab.role() == "instructor", 20.0):
        raise AssertionError(f"login refused: {tab.status_text()!r} {tab.notifications[-1:]}")
    if follow is not None:
        await set_follow(tab, follow)


FOLLOW_LABELS = ("Suivez-moi (diffuser ma pose)", "Follow me (broadcast my pose)")
LOGOUT_LABELS = ("Déconnexion", "Log out")
LEAVE_LABELS = ("Explorer seul·e", "Explore on my own")
REJOIN_LABELS = ("Rejoindre l'enseignant", "Rejoin the instructor")
REVEAL_LABELS = ("Révéler pour tous", "Reveal for everyone")
RESET_ALL_LABELS = ("Réinitialiser tous", "Reset everyone")
FORBIDDEN_TITLES = ("Action réservée à l'enseignant", "Instructor only")


async def set_follow(tab: GuiClient, on: bool) -> None:
    """Tick or untick "follow me" (the checkbox, as the browser sends it)."""
    await tab.set_value(tab.find_any(FOLLOW_LABELS, "GuiCheckboxMessage"), on)


async def click_any(tab: GuiClient, labels: tuple[str, ...]) -> None:
    await tab.click(tab.find_any(labels, "GuiButtonMessage"))


def run_in_thread(scenario: Callable[[], Any], limit: float = 80.0, name: str = "scenario") -> None:
    """Run an async scenario (a coroutine function) within ``limit`` s, in a thread of its own:
    another test's Playwright (sync API) may hold a running event loop on the main thread,
    where asyncio.run() would refuse. Its exception, if any, is raised here."""
    errors: list[BaseException] = []

    def target() -> None:
        try:
            asyncio.run(asyncio.wait_for(scenario(), limit))
        except BaseException as exc:
            errors.append(exc)

    thread = threading.Thread(target=target, name=name)
    thread.start()
    thread.join(limit + 10)
    assert not thread.is_alive(), f"the scenario did not finish within {limit:g} s"
    if errors:
        raise errors[0]


# ---- the real server, as a user starts it -------------------------------------------------------
READY_LINE = "SCARA Lab is running"


def free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return int(s.getsockname()[1])


#: The source tree these tests belong to: the server they start runs its code.
SOURCE_ROOT = Path(__file__).resolve().parents[2]


def scara_lab_command(module: str = "app.cli") -> list[str]:
    """``scara-lab`` of this source tree: ``python -m app.cli`` (the script's entry point,
    ``app.cli:main``), run from :data:`SOURCE_ROOT`. Not the installed script: in a second
    checkout (a git worktree) that one runs the code of the checkout it was installed from.
    ``module``: another entry point taking the same arguments (a test's variant)."""
    return [sys.executable, "-m", module]


class LabServer:
    """``scara-lab --classroom --instructor-key KEY --port N`` in a subprocess.

    Its output goes to a temporary file (read with :meth:`output`), so that it never blocks
    on a full pipe however much it prints.
    """

    def __init__(
        self,
        key: str,
        port: int | None = None,
        env: dict[str, str] | None = None,
        args: tuple[str, ...] = (),
        prefix: tuple[str, ...] = (),
        module: str = "app.cli",
    ) -> None:
        self.key = key
        self.port = port or free_port()
        self.log = tempfile.TemporaryFile(mode="w+b")
        # The key in the environment, as the README advises (argv is visible to `ps`).
        env = {
            **os.environ,
            "PYTHONUNBUFFERED": "1",
            # This checkout's code, whichever checkout the ``scara-lab`` script was installed from.
            "PYTHONPATH": os.pathsep.join(filter(None, (str(ROOT), os.environ.get("PYTHONPATH")))),
            "SCARA_LAB_INSTRUCTOR_KEY": key,
            **(env or {}),
        }
        self.proc = subprocess.Popen(
            [*prefix, *scara_lab_command(module), "--classroom", "--port", str(self.port), *args],
            stdout=self.log,
            stderr=subprocess.STDOUT,
            stdin=subprocess.DEVNULL,
            env=env,
            cwd=SOURCE_ROOT,
        )

    @property
    def pid(self) -> int:
        return self.proc.pid

    def processes(self) -> list[int]:
        """The server's process and every process below it (the GUI process among them)."""
        return [self.proc.pid, *descendants(self.proc.pid)]

    @property
    def http(self) -> str:
        return f"http://127.0.0.1:{self.port}"

    @property
    def ws(self) -> str:
        return f"ws://127.0.0.1:{self.port}/"

    def output(self) -> str:
        self.log.seek(0)
        return self.log.read().decode("utf-8", "replace")

    def wait_ready(self, timeout: float = 180.0) -> bool:
        """True once it printed its "running" line; False if it exited first."""
        deadline = time.monotonic() + timeout
        while time.monotonic() < deadline:
            # The line is printed just before uvicorn binds the port: wait for an answer too.
            if READY_LINE in self.output() and self.health(timeout=2.0) == 200:
                return True
            if self.proc.poll() is not None:
                return False
            time.sleep(0.05)
        raise TimeoutError(f"scara-lab not ready within {timeout} s:\n{self.output()}")

    def alive(self) -> bool:
        return self.proc.poll() is None

    def instructor_link(self) -> str:
        """The private instructor link the server printed at start."""
        match = re.search(r"(http://\S+/instructor\?token=[\w-]+)", self.output())
        if match is None:
            raise AssertionError(f"no instructor link printed:\n{self.output()}")
        return match.group(1)

    def instructor_cookie(self) -> str:
        """Open the link as a browser would and keep the cookie it sets (``name=value``)."""

        class NoRedirect(urllib.request.HTTPRedirectHandler):
            def redirect_request(self, *_args: Any, **_kwargs: Any) -> None:
                return None

        opener = urllib.request.build_opener(NoRedirect)
        try:
            opener.open(self.instructor_link(), timeout=10)
        except urllib.error.HTTPError as exc:  # the 303 is raised when not followed
            if exc.code != 303:
                raise
            cookie = exc.headers.get("set-cookie", "")
            return cookie.split(";", 1)[0]
        raise AssertionError("the instructor link did not redirect")

    def health(self, timeout: float = 10.0) -> int:
        """The HTTP status of ``GET /api/health`` (0 if it does not answer)."""
        try:
            with urllib.request.urlopen(self.http + "/api/health", timeout=timeout) as r:
                return int(r.status)
        except urllib.error.HTTPError as exc:  # 503: starting, or the GUI process is down
            return int(exc.code)
        except OSError:
            return 0

    def stop(self, timeout: float = 20.0) -> int:
        """SIGTERM, as Ctrl-C would; the exit code (killed after ``timeout``)."""
        if self.proc.poll() is None:
            self.proc.send_signal(signal.SIGTERM)
            try:
                self.proc.wait(timeout=timeout)
            except subprocess.TimeoutExpired:
                self.proc.kill()
                self.proc.wait()
        return int(self.proc.returncode)


def start_server(
    key: str,
    attempts: int = 3,
    env: dict[str, str] | None = None,
    args: tuple[str, ...] = (),
    prefix: tuple[str, ...] = (),
    module: str = "app.cli",
) -> LabServer:
    """A ready server on a free port (retried: a free port can be taken before it binds);
    ``prefix`` runs it under another command (``prlimit --nofile=1024``), ``module`` is its
    entry point (see :func:`scara_lab_command`)."""
    last = ""
    for _ in range(attempts):
        server = LabServer(key, env=env, args=args, prefix=prefix, module=module)
        if server.wait_ready():
            return server
        last = server.output()
        server.stop()
    raise RuntimeError(f"scara-lab could not start:\n{last}")


@contextlib.contextmanager
def running_server(
    key: str,
    env: dict[str, str] | None = None,
    args: tuple[str, ...] = (),
    prefix: tuple[str, ...] = (),
) -> Iterator[LabServer]:
    """A ready server for a test module; on leaving, it must stop cleanly: exit code 0 on
    SIGTERM and no traceback in its output."""
    server = start_server(key, env=env, args=args, prefix=prefix)
    try:
        yield server
    finally:
        code = server.stop()
        output = server.output()
    assert code == 0, f"scara-lab exited with {code} on SIGTERM:\n{output}"
    assert "Traceback" not in output, output


# ---- the server process, from /proc -----------------------------------------------------------
_TICKS = os.sysconf("SC_CLK_TCK") if hasattr(os, "sysconf") else 100


def descendants(pid: int) -> list[int]:
    """Every process below ``pid`` (the GUI process, the answer checker's forkserver and
    workers)."""
    out: list[int] = []
    todo = [pid]
    while todo:
        p = todo.pop()
        with contextlib.suppress(OSError):
            for task in os.listdir(f"/proc/{p}/task"):
                with open(f"/proc/{p}/task/{task}/children", encoding="ascii") as f:
                    kids = [int(x) for x in f.read().split()]
                out += kids
                todo += kids
    return out


def cpu_seconds(pid: int) -> float:
    """User + system CPU time of a process (all its threads), from ``/proc/<pid>/stat``."""
    with open(f"/proc/{pid}/stat", encoding="ascii") as f:
        fields = f.read().rsplit(")", 1)[1].split()
    # After the ")" of comm: state is field 3, utime 14, stime 15 (1-based) -> 11, 12 here.
    return (int(fields[11]) + int(fields[12])) / _TICKS


def rss_mb(pid: int) -> float:
    """Resident memory of a process in MB (``VmRSS`` of ``/proc/<pid>/status``)."""
    with open(f"/proc/{pid}/status", encoding="ascii") as f:
        for line in f:
            if line.startswith("VmRSS:"):
                return int(line.split()[1]) / 1024
    return float("nan")


def thread_count(pid: int) -> int:
    with open(f"/proc/{pid}/status", encoding="ascii") as f:
        for line in f:
            if line.startswith("Threads:"):
                return int(line.split()[1])
    return -1


@contextlib.contextmanager
def in_process_server(key: str) -> Iterator[tuple[str, Any, Any]]:
    """:func:`app.server.serve.build` (viser, the relay, a classroom with ``key``) served by
    uvicorn in a thread of this process, so that a test can reach the sessions; yields the
    websocket URL, the classroom and the viser server."""
    import uvicorn

    from app.classroom import Classroom
    from app.server import readiness
    from app.server.serve import build

    port = free_port()
    room = Classroom(key)
    api, viser_server = build(room, "127.0.0.1", port)
    server = uvicorn.Server(
        uvicorn.Config(api, host="127.0.0.1", port=port, log_level="critical", lifespan="off")
    )
    thread = threading.Thread(target=server.run, daemon=True)
    thread.start()
    deadline = time.monotonic() + 30
    while not server.started:
        assert time.monotonic() < deadline, "uvicorn did not start"
        time.sleep(0.02)
    assert readiness.current().wait(180)
    try:
        yield f"ws://127.0.0.1:{port}/", room, viser_server
    finally:
        server.should_exit = True
        thread.join(10)
        room.stop()
        viser_server.stop()
