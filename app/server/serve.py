"""One address for people and programs: the viser page, its websocket and the JSON API.

viser serves HTTP and websockets itself, on its own thread, and cannot be mounted
in FastAPI. So viser listens on a private loopback port and FastAPI, on the
public address, serves viser's self-contained page at ``/``, relays the page's
websocket to viser (subprotocols passed on), and serves the API under ``/api``.
"""

from __future__ import annotations

import contextlib
import errno
import io
import os
import socket
import sys
from collections.abc import Callable
from functools import partial
from pathlib import Path

import viser
from fastapi import FastAPI

from app.api.main import create_app
from app.classroom import Classroom, new_key, new_token, token_matches
from app.server import readiness
from app.server.gui_process import GuiConfig, GuiProcess
from app.server.memory import return_freed_memory_on_disconnect
from app.server.page import attach_instructor_link, attach_viser
from app.server.relay import (
    RelayPolicy,
    disable_share_tunnel,
    origins_for,
)
from app.server.uvicorn_server import QuietServer, uvicorn_config
from app.server.viser_server import start_viser


def port_is_free(host: str, port: int) -> bool:
    """Tell whether the app can listen on ``host``:``port``.

    Parameters
    ----------
    host : str
        An address (IPv6 without brackets).
    port : int
        A port.

    Returns
    -------
    bool
        False when it is in use or not allowed; an OSError for any other reason (an
        address this machine does not have).
    """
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


def local_hosts(host: str) -> list[str]:
    """Return the names and addresses by which this server is reached.

    Parameters
    ----------
    host : str
        The address it listens on (all of this machine's for ``0.0.0.0`` or ``::``).

    Returns
    -------
    list of str
        Host names and addresses, sorted.
    """
    hosts = {"127.0.0.1", "localhost", "::1"}
    if host in ("0.0.0.0", "::", ""):
        hosts.add(socket.gethostname())
        with contextlib.suppress(OSError):
            hosts.add(socket.getfqdn())
            for info in socket.getaddrinfo(socket.gethostname(), None):
                hosts.add(str(info[4][0]))
    else:
        hosts.add(host)
    return sorted(hosts)


def build(
    classroom: Classroom | None = None,
    host: str = "127.0.0.1",
    port: int = 8080,
    allow_origins: tuple[str, ...] = (),
) -> tuple[FastAPI, viser.ViserServer]:
    """Build the app in one process: the API with the viser page, and the GUI.

    Parameters
    ----------
    classroom : Classroom or None
        The class, in classroom mode.
    host, port : str, int
        Where the app listens: the websocket accepts the pages of ``host``'s addresses on
        ``port``.
    allow_origins : tuple of str
        Other origins accepted (e.g. a reverse proxy's ``https://lab.example.org``).

    Returns
    -------
    tuple of (FastAPI, viser.ViserServer)
        The API, and the running viser server with the GUI.
    """
    from app.gui.tabs import install

    server = start_viser()
    disable_share_tunnel(server)
    policy = RelayPolicy(
        origins=origins_for(local_hosts(host), port, allow_origins),
        instructor_token_ok=classroom.token_ok if classroom is not None else lambda _t: False,
    )
    install(server, classroom, relay_secret=policy.secret)
    return_freed_memory_on_disconnect(server)
    api = create_app()
    api.state.relay = policy
    attach_viser(api, server.get_port(), policy)
    if classroom is not None:
        attach_instructor_link(api, classroom.token_ok)
    return api, server


def build_split(
    classroom_key: str | None = None,
    host: str = "127.0.0.1",
    port: int = 8080,
    allow_origins: tuple[str, ...] = (),
) -> tuple[FastAPI, GuiProcess, str]:
    """Build the app with the GUI (viser, the sessions, the classroom) in a process of its own.

    Parameters
    ----------
    classroom_key : str or None
        The instructor's key, in classroom mode.
    host, port : str, int
        Where the app listens (see :func:`build`).
    allow_origins : tuple of str
        Other origins accepted.

    Returns
    -------
    tuple of (FastAPI, GuiProcess, str)
        The API (whose warm-up waits for the GUI process's), the GUI process
        (:mod:`app.server.gui_process`) and the private link's token.
    """
    token = new_token()
    policy = RelayPolicy(
        origins=origins_for(local_hosts(host), port, allow_origins),
        instructor_token_ok=(
            partial(token_matches, token) if classroom_key is not None else lambda _t: False
        ),
    )
    gui = GuiProcess(
        GuiConfig(relay_secret=policy.secret, classroom_key=classroom_key, classroom_token=token)
    )
    gui.start()
    readiness.current().add_step("GUI process", gui.wait_ready)
    readiness.current().probes.append(gui.problem)
    api = create_app()
    api.state.relay = policy
    attach_viser(api, lambda: gui.port, policy)
    if classroom_key is not None:
        attach_instructor_link(api, partial(token_matches, token))
    return api, gui, token


def classroom_key(given: str | None, key_file: str | None = None) -> str:
    """Return the instructor key.

    A key given on the command line is visible to every user of the machine in the
    process list: prefer the file or the environment variable.

    Parameters
    ----------
    given : str or None
        The key given with ``--instructor-key``.
    key_file : str or None
        The file given with ``--instructor-key-file``.

    Returns
    -------
    str
        ``given``, else the file's, else $SCARA_LAB_INSTRUCTOR_KEY, else a new random key;
        stripped of spaces.
    """
    key = given
    if key is None and key_file is not None:
        key = Path(key_file).read_text(encoding="utf-8")
    if key is None:
        key = os.environ.get("SCARA_LAB_INSTRUCTOR_KEY")
    if key is None or not key.strip():
        return new_key()
    return key.strip()


def student_urls(host: str, port: int) -> list[str]:
    """Return the addresses students can open.

    Parameters
    ----------
    host, port : str, int
        Where the app listens.

    Returns
    -------
    list of str
        ``http://host:port/``, or every local address when listening on all.
    """
    if host not in ("0.0.0.0", "::", ""):
        shown = f"[{host}]" if ":" in host else host
        return [f"http://{shown}:{port}/"]
    addresses: set[str] = set()
    with contextlib.suppress(OSError):
        for info in socket.getaddrinfo(socket.gethostname(), None, socket.AF_INET):
            addresses.add(str(info[4][0]))
    addresses.discard("127.0.0.1")
    return [f"http://{a}:{port}/" for a in sorted(addresses)] or [f"http://<this machine>:{port}/"]


def _refusal(host: str, port: int) -> int | None:
    """The exit code, after a one-line message, when the app cannot listen on host:port."""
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
    return None


def _announce_classroom(host: str, port: int, token: str, key: str) -> None:
    """Print the students' addresses, the private instructor link and the passcode."""
    shown = f"[{host}]" if ":" in host else host
    urls = "  ".join(student_urls(host, port))
    print(f"SCARA Lab classroom. Students open: {urls}", flush=True)
    print(
        f"Instructor link (private: it makes its tab the instructor): "
        f"http://{shown}:{port}/instructor?token={token}",
        flush=True,
    )
    print(f"Instructor passcode: {key}  (or type it in the app's Classroom folder)", flush=True)


def _run(api: FastAPI, host: str, port: int, stop: Callable[[], None]) -> None:
    """Serve ``api`` until Ctrl-C or SIGTERM, then ``stop`` what runs beside it."""
    shown = f"[{host}]" if ":" in host else host
    ready = f"SCARA Lab is running. Open http://{shown}:{port}/  (API docs: /docs). Ctrl-C to stop."
    config = uvicorn_config(api, host, port)
    server = QuietServer(config, ready_message=ready, warm_up=readiness.current())
    with server.capture_signals():  # also through the cleanup: a second Ctrl-C is no traceback
        try:
            server.run()
        finally:
            print(f"SCARA Lab: {api.state.relay.summary()}", flush=True)
            stop()


def serve(
    host: str = "127.0.0.1",
    port: int = 8080,
    classroom: bool = False,
    instructor_key: str | None = None,
    instructor_key_file: str | None = None,
    allow_origins: tuple[str, ...] = (),
    one_process: bool = False,
) -> int:
    """Run SCARA Lab until Ctrl-C or SIGTERM.

    Parameters
    ----------
    host, port : str, int
        Where people and programs reach the app.
    classroom : bool
        Classroom mode: an instructor can lead every student's view.
    instructor_key, instructor_key_file : str or None
        The instructor's key, or the file it is in (see :func:`classroom_key`).
    allow_origins : tuple of str
        Other origins whose pages may open the websocket (a reverse proxy's).
    one_process : bool
        Run the GUI in this process, not in one of its own (:mod:`app.server.gui_process`).

    Returns
    -------
    int
        0 after a clean stop; 1 or 2, after a one-line message, when it cannot start.
    """
    if (refused := _refusal(host, port)) is not None:
        return refused
    try:
        key = classroom_key(instructor_key, instructor_key_file) if classroom else ""
    except OSError as exc:
        print(f"scara-lab: cannot read the instructor key file: {exc.strerror}", file=sys.stderr)
        return 2
    print("SCARA Lab: starting (warming up the derivation and the answer checker)…", flush=True)
    if one_process:
        room = Classroom(key) if classroom else None
        api, viser_server = build(room, host, port, allow_origins)
        token = room.token if room is not None else ""

        def stop() -> None:
            if room is not None:
                room.stop()
            with contextlib.redirect_stdout(io.StringIO()):
                viser_server.stop()

    else:
        try:
            api, gui, token = build_split(key if classroom else None, host, port, allow_origins)
        except RuntimeError as exc:
            print(f"scara-lab: {exc}", file=sys.stderr)
            return 1
        stop = gui.stop
    if classroom:
        _announce_classroom(host, port, token, key)
    _run(api, host, port, stop)
    print("SCARA Lab stopped.", flush=True)
    return 0
