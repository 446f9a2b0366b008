"""One address for people and programs: the viser page, its websocket and the JSON API.

viser serves HTTP and websockets itself, on its own thread, and cannot be mounted
in FastAPI. So viser listens on a private loopback port and FastAPI, on the
public address, serves viser's self-contained page at ``/``, relays the page's
websocket to viser (subprotocols passed on), and serves the API under ``/api``.
"""

from __future__ import annotations

import asyncio
import contextlib
import errno
import io
import os
import signal
import socket
import sys
from collections.abc import Iterator
from importlib import resources
from pathlib import Path

import uvicorn
import viser
import websockets
from fastapi import FastAPI, WebSocket, WebSocketDisconnect
from fastapi.responses import HTMLResponse

from app.api.main import create_app
from app.gui.classroom import Classroom, new_key


def viser_client_html() -> str:
    """viser's self-contained client page (no request leaves the server)."""
    build = Path(str(resources.files("viser"))) / "client" / "build" / "index.html"
    return build.read_text(encoding="utf-8")


def start_viser() -> viser.ViserServer:
    """A viser server on a free loopback port (its banner is swallowed: it is not the URL)."""
    with contextlib.redirect_stdout(io.StringIO()), contextlib.redirect_stderr(io.StringIO()):
        server = viser.ViserServer(host="127.0.0.1", port=0, verbose=False)
    return server


def attach_viser(api: FastAPI, viser_port: int) -> None:
    """Serve viser's page at ``/`` and relay its websocket to ``viser_port``."""
    page = viser_client_html()

    @api.get("/", include_in_schema=False)
    def index() -> HTMLResponse:
        return HTMLResponse(page)

    @api.websocket("/")
    async def relay(ws: WebSocket) -> None:
        protocols = [p.strip() for p in ws.headers.get("sec-websocket-protocol", "").split(",")]
        protocols = [p for p in protocols if p]
        try:
            upstream = await websockets.connect(
                f"ws://127.0.0.1:{viser_port}",
                subprotocols=protocols or None,  # type: ignore[arg-type]
                max_size=None,
                compression=None,
            )
        except OSError:
            await ws.close(code=1011)
            return
        await ws.accept(subprotocol=upstream.subprotocol)

        async def browser_to_viser() -> None:
            while True:
                message = await ws.receive()
                if message["type"] == "websocket.disconnect":
                    return
                data = message.get("bytes")
                await upstream.send(data if data is not None else message.get("text", ""))

        async def viser_to_browser() -> None:
            async for data in upstream:
                if isinstance(data, bytes):
                    await ws.send_bytes(data)
                else:
                    await ws.send_text(data)

        tasks = [asyncio.create_task(browser_to_viser()), asyncio.create_task(viser_to_browser())]
        try:
            await asyncio.wait(tasks, return_when=asyncio.FIRST_COMPLETED)
        except (WebSocketDisconnect, websockets.ConnectionClosed):
            pass
        finally:
            for task in tasks:
                task.cancel()
            with contextlib.suppress(Exception):
                await upstream.close()
            with contextlib.suppress(Exception):
                await ws.close()


def port_is_free(host: str, port: int) -> bool:
    with socket.socket(socket.AF_INET6 if ":" in host else socket.AF_INET) as s:
        # As uvicorn binds: connections left in TIME_WAIT by a previous run do not count.
        s.setsockopt(socket.SOL_SOCKET, socket.SO_REUSEADDR, 1)
        try:
            s.bind((host, port))
        except OSError as exc:
            if exc.errno in (errno.EADDRINUSE, errno.EACCES):
                return False
            raise
    return True


def build(classroom: Classroom | None = None) -> tuple[FastAPI, viser.ViserServer]:
    """The API with the viser page attached, and the running viser server with the GUI."""
    from app.gui.session import install

    server = start_viser()
    install(server, classroom)
    api = create_app()
    attach_viser(api, server.get_port())
    return api, server


def classroom_key(given: str | None) -> str:
    """The instructor key: given, from $SCARA_LAB_INSTRUCTOR_KEY, or a new random one."""
    key = given if given is not None else os.environ.get("SCARA_LAB_INSTRUCTOR_KEY")
    if key is None or not key.strip():
        return new_key()
    return key.strip()


def student_urls(host: str, port: int) -> list[str]:
    """The addresses students can open (every local address when listening on all)."""
    if host not in ("0.0.0.0", "::", ""):
        shown = f"[{host}]" if ":" in host else host
        return [f"http://{shown}:{port}/"]
    addresses: set[str] = set()
    with contextlib.suppress(OSError):
        for info in socket.getaddrinfo(socket.gethostname(), None, socket.AF_INET):
            addresses.add(str(info[4][0]))
    addresses.discard("127.0.0.1")
    return [f"http://{a}:{port}/" for a in sorted(addresses)] or [f"http://<this machine>:{port}/"]


def serve(
    host: str = "127.0.0.1",
    port: int = 8080,
    classroom: bool = False,
    instructor_key: str | None = None,
) -> int:
    """Run SCARA Lab until Ctrl-C or SIGTERM; exit code 0 on a clean stop."""
    if not 0 < port < 65536:
        print(f"scara-lab: --port must be between 1 and 65535, got {port}", file=sys.stderr)
        return 2
    try:
        free = port_is_free(host, port)
    except OSError as exc:
        print(f"scara-lab: cannot listen on {host}:{port}: {exc.strerror}", file=sys.stderr)
        return 2
    if not free:
        print(
            f"scara-lab: port {port} on {host} is already in use; choose another with --port",
            file=sys.stderr,
        )
        return 1
    print("SCARA Lab: preparing the derivation…", flush=True)
    room = Classroom(classroom_key(instructor_key)) if classroom else None
    api, viser_server = build(room)
    shown = f"[{host}]" if ":" in host else host
    if room is not None:
        urls = "  ".join(student_urls(host, port))
        print(f"SCARA Lab classroom. Students open: {urls}", flush=True)
        print(f"Instructor key: {room.key}  (enter it in the app's Classroom folder)", flush=True)
    ready = f"SCARA Lab is running. Open http://{shown}:{port}/  (API docs: /docs). Ctrl-C to stop."
    config = uvicorn.Config(
        api,
        host=host,
        port=port,
        log_level="warning",
        lifespan="on",
        ws="websockets-sansio" if _has_sansio() else "auto",
    )
    server = _QuietServer(config, ready_message=ready)
    try:
        server.run()
    finally:
        if room is not None:
            room.stop()
        with contextlib.redirect_stdout(io.StringIO()):
            viser_server.stop()
    print("SCARA Lab stopped.", flush=True)
    return 0


class _QuietServer(uvicorn.Server):
    """uvicorn's server, stopping cleanly on SIGINT/SIGTERM without re-raising them, and
    saying it is ready only once it listens."""

    def __init__(self, config: uvicorn.Config, ready_message: str) -> None:
        super().__init__(config)
        self.ready_message = ready_message

    async def startup(self, sockets: list[socket.socket] | None = None) -> None:
        await super().startup(sockets)
        if self.started:
            print(self.ready_message, flush=True)

    @contextlib.contextmanager
    def capture_signals(self) -> Iterator[None]:
        def handle(signum: int, _frame: object) -> None:
            if self.should_exit:
                self.force_exit = True
            self.should_exit = True

        previous = {s: signal.signal(s, handle) for s in (signal.SIGINT, signal.SIGTERM)}
        try:
            yield
        finally:
            for s, h in previous.items():
                signal.signal(s, h)


def _has_sansio() -> bool:
    try:
        import uvicorn.protocols.websockets.websockets_sansio_impl  # noqa: F401
    except ImportError:
        return False
    return True
