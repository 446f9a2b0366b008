"""Fixtures of the browser tests: the real app started as a user starts it, and Chromium.

* ``lab_url``: ``scara-lab --port <free port>`` in a subprocess, ready once it prints its
  "SCARA Lab is running" line; stopped with SIGTERM at the end, which must exit with code 0.
* ``browser``: Playwright driving Debian's Chromium (``/usr/bin/chromium``, or
  ``$SCARA_LAB_CHROMIUM``). Playwright cannot download its own browser here. Without
  Chromium (or Playwright) the tests are skipped, except on CI (``CI=true``) where that is
  a failure: a CI run that silently skipped the browser would prove nothing.
* ``lab`` / ``fresh_lab``: a page of SCARA Lab (:class:`Lab`) with the few operations the
  tests need (sliders, tabs, the MathML numbers of a panel), recording console errors.
"""

from __future__ import annotations

import json
import os
import queue
import re
import signal
import socket
import subprocess
import sys
import tempfile
import threading
import time
from collections.abc import Iterator
from pathlib import Path
from typing import Any

import pytest

CHROMIUM = Path(os.environ.get("SCARA_LAB_CHROMIUM", "/usr/bin/chromium"))
CHROMIUM_ARGS = [
    "--headless",
    "--no-sandbox",
    "--disable-gpu",
    "--disable-quic",
    "--no-first-run",
    "--disable-background-networking",
    "--disable-component-update",
    "--disable-sync",
]
#: The repository root (the app started here runs its code).
ROOT = Path(__file__).resolve().parents[2]
#: Where screenshots go (git-ignored).
ARTEFACTS = Path(__file__).resolve().parents[1] / "artefacts"
#: The line ``scara-lab`` prints once it serves; what the tests wait for.
READY = re.compile(r"SCARA Lab is running\. Open (http://\S+)")
#: The warm-up takes 18–43 s on a quiet machine and over 60 s at a load average above 10:
#: the bound is for a server that never starts, not for a slow one.
START_TIMEOUT_S = 180.0
STOP_TIMEOUT_S = 20.0
#: Playwright's timeout for one wait. Generous: two shared cores, other workers, and
#: SwiftShader drawing the 3-D scene in software.
WAIT_MS = 20_000
VIEWPORT = {"width": 1440, "height": 900}


def _unavailable(reason: str) -> None:
    if os.environ.get("CI") == "true":
        pytest.fail(f"{reason} (CI=true: the browser tests must run on CI)", pytrace=False)
    pytest.skip(reason)


@pytest.fixture(scope="session")
def chromium_executable() -> Path:
    if not CHROMIUM.exists():
        _unavailable(f"Chromium not found at {CHROMIUM} (apt-get install chromium)")
    try:
        import playwright.sync_api  # noqa: F401
    except ImportError:
        _unavailable("Playwright for Python is not installed (pip install -e '.[test]')")
    return CHROMIUM


# ---- the app, as a user starts it -----------------------------------------------------------
#: The source tree these tests belong to: the app they start runs its code.
SOURCE_ROOT = Path(__file__).resolve().parents[2]


def _scara_lab_command() -> list[str]:
    """``scara-lab`` of this source tree: ``python -m app.cli`` (the script's entry point,
    ``app.cli:main``), run from :data:`SOURCE_ROOT`. Not the installed script: in a second
    checkout (a git worktree) that one runs the code of the checkout it was installed from."""
    return [sys.executable, "-m", "app.cli"]


def _free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return int(s.getsockname()[1])


class RunningApp:
    """A ``scara-lab`` process, its address and everything it printed."""

    def __init__(self, port: int, args: tuple[str, ...] = ()) -> None:
        self.port = port
        self.stderr = tempfile.TemporaryFile(mode="w+", encoding="utf-8")
        # This checkout's code, whichever checkout the ``scara-lab`` script was installed from.
        path = os.pathsep.join(filter(None, (str(ROOT), os.environ.get("PYTHONPATH"))))
        env = {**os.environ, "PYTHONUNBUFFERED": "1", "PYTHONPATH": path}
        self.proc = subprocess.Popen(
            [*_scara_lab_command(), "--port", str(port), *args],
            stdout=subprocess.PIPE,
            stderr=self.stderr,
            stdin=subprocess.DEVNULL,
            text=True,
            encoding="utf-8",
            env=env,
            cwd=SOURCE_ROOT,
        )
        self.lines: list[str] = []
        self._queue: queue.Queue[str | None] = queue.Queue()
        # Keep reading standard output so that the app never blocks on a full pipe.
        threading.Thread(target=self._read, daemon=True).start()

    def _read(self) -> None:
        assert self.proc.stdout is not None
        for line in self.proc.stdout:
            self.lines.append(line)
            self._queue.put(line)
        self._queue.put(None)

    def output(self) -> str:
        self.stderr.seek(0)
        return "".join(self.lines) + self.stderr.read()

    def wait_ready(self, timeout: float) -> str | None:
        """The URL it prints when ready, or None if it exited first."""
        deadline = time.monotonic() + timeout
        while True:
            left = deadline - time.monotonic()
            if left <= 0:
                self.proc.kill()
                self.proc.wait()
                pytest.fail(
                    f"scara-lab did not print its 'running' line within {timeout:.0f} s:\n"
                    + self.output(),
                    pytrace=False,
                )
            try:
                line = self._queue.get(timeout=left)
            except queue.Empty:
                continue
            if line is None:
                self.proc.wait()
                return None
            match = READY.search(line)
            if match:
                return match.group(1)

    def stop(self) -> int:
        self.proc.send_signal(signal.SIGTERM)
        try:
            return self.proc.wait(timeout=STOP_TIMEOUT_S)
        except subprocess.TimeoutExpired:
            self.proc.kill()
            self.proc.wait()
            pytest.fail(f"scara-lab did not stop within {STOP_TIMEOUT_S:.0f} s of SIGTERM")


@pytest.fixture(scope="session")
def lab_app(chromium_executable: Path) -> Iterator[RunningApp]:
    """``scara-lab --port <free port>``, stopped with SIGTERM at the end (exit code 0)."""
    app = None
    for _ in range(3):  # a free port can be taken between the check and the start: retry
        app = RunningApp(_free_port())
        url = app.wait_ready(START_TIMEOUT_S)
        if url is not None:
            break
        if app.proc.returncode != 1:  # 1 is "port already in use"
            pytest.fail(f"scara-lab exited with {app.proc.returncode}:\n{app.output()}")
    else:
        pytest.fail(f"scara-lab could not start:\n{app.output() if app else ''}")
    assert url == f"http://127.0.0.1:{app.port}/", url
    yield app
    code = app.stop()
    assert code == 0, f"scara-lab exited with {code} on SIGTERM:\n{app.output()}"
    assert "Traceback" not in app.output(), app.output()
    # The relay passes on only what the page sends: the real page never had a message dropped.
    assert "dropped a websocket message" not in app.output(), app.output()
    assert "websocket messages dropped: none" in app.output(), app.output()


@pytest.fixture(scope="session")
def lab_url(lab_app: RunningApp) -> str:
    return f"http://127.0.0.1:{lab_app.port}/"


# ---- Chromium -------------------------------------------------------------------------------
@pytest.fixture(scope="session")
def browser(chromium_executable: Path) -> Iterator[Any]:
    from playwright.sync_api import sync_playwright

    with sync_playwright() as p:
        b = p.chromium.launch(executable_path=str(chromium_executable), args=CHROMIUM_ARGS)
        yield b
        b.close()


# ---- a page of SCARA Lab --------------------------------------------------------------------
_LABEL_FOR = """(text) => {
  const l = [...document.querySelectorAll('label')].find(e => e.textContent.trim() === text);
  return l ? l.htmlFor : null;
}"""

_MATRIX = """(el) => {
  const cells = [...el.querySelectorAll('mtable mtd')];
  const items = cells.length ? cells : [...el.querySelectorAll('mn')];
  // As displayed: an invisible minus (mphantom, keeping a sign's place) is not read.
  const shown = (c) => {
    const copy = c.cloneNode(true);
    copy.querySelectorAll('mphantom').forEach((p) => p.remove());
    return copy.textContent;
  };
  return items.map(c => shown(c).replace(/\\u2212/g, '-').replace(/\\s+/g, ''));
}"""


class Lab:
    """One browser tab of SCARA Lab, with every console error and page error it raised."""

    def __init__(self, context: Any, url: str) -> None:
        self.context = context
        self.url = url
        self.page = context.new_page()
        self.page.set_default_timeout(WAIT_MS)
        self.errors: list[str] = []
        self.page.on(
            "console",
            lambda m: self.errors.append(f"console.error: {m.text}") if m.type == "error" else None,
        )
        self.page.on("pageerror", lambda e: self.errors.append(f"pageerror: {e}"))
        # Every request to anything but the app's one address (the page is self-contained).
        self.elsewhere: list[str] = []
        self.page.on("request", lambda r: self._check_origin(r.url))
        self.page.on("websocket", lambda ws: self._check_origin(ws.url))

    def _check_origin(self, url: str) -> None:
        http = self.url.rstrip("/")
        ws = http.replace("http://", "ws://", 1)
        if url.startswith(("data:", "blob:")):
            return
        if url not in (http, ws) and not url.startswith((http + "/", ws + "/")):
            self.elsewhere.append(url)

    def open(self) -> Lab:
        self.page.goto(self.url)
        self.page.get_by_text("Connected", exact=True).wait_for()
        self.page.get_by_test_id("readout-q").wait_for()
        self.page.get_by_test_id("question-1a").wait_for()
        return self

    # sliders
    def slider_id(self, label: str) -> str:
        self.page.wait_for_function(f"() => ({_LABEL_FOR})({json.dumps(label)}) !== null")
        found = self.page.evaluate(_LABEL_FOR, label)
        assert found, f"no <label> {label!r}"
        return str(found)

    def thumb(self, label: str) -> Any:
        return self.page.locator(f"[id='{self.slider_id(label)}'] [role=slider]")

    def box(self, label: str) -> Any:
        return self.page.locator(f"[id='{self.slider_id(label)}'] + div input")

    def set(self, label: str, value: float) -> None:
        """Type ``value`` in the slider's number box, then Enter (what a person does)."""
        box = self.box(label)
        box.fill(f"{value:g}")
        box.press("Enter")

    def readout(self) -> str:
        return str(self.page.get_by_test_id("readout-q").inner_text())

    def wait_readout(self, *parts: str) -> str:
        """Wait until the pose readout contains every one of ``parts``."""
        self.page.wait_for_function(
            """(parts) => {
                const el = document.querySelector('[data-testid="readout-q"]');
                return el && parts.every(p => el.textContent.includes(p));
            }""",
            arg=list(parts),
        )
        return self.readout()

    # panels
    def tab(self, name: str) -> None:
        """Open a part of the exercise panel (its button: "1 · MGD", "Cycle", …)."""
        self.page.get_by_role("button", name=name, exact=True).click()

    def numbers(self, testid: str) -> list[str]:
        """The numbers of a live matrix (row by row), as displayed ('−' read as '-')."""
        return list(self.page.get_by_test_id(testid).evaluate(_MATRIX))

    def wait_numbers(self, testid: str, expected: list[str], timeout: float = 20.0) -> list[str]:
        """The numbers of ``testid`` once they equal ``expected`` (or the last seen)."""
        deadline = time.monotonic() + timeout
        seen = self.numbers(testid)
        while seen != expected and time.monotonic() < deadline:
            self.page.wait_for_timeout(100)
            seen = self.numbers(testid)
        return seen

    def close_notification(self, timeout_ms: float = 5_000) -> None:
        """Close viser's orange "Software WebGL rendering detected" notice, if it shows."""
        notice = self.page.locator("[class*=Notification]", has_text="Software WebGL")
        try:
            notice.first.wait_for(timeout=timeout_ms)
        except Exception:  # Playwright's TimeoutError: no notice (a real GPU, or closed)
            return
        self.page.locator("[class*=Notification] button").first.click()
        notice.first.wait_for(state="detached")


@pytest.fixture(scope="session")
def artefacts() -> Path:
    """The folder for screenshots (git-ignored), created."""
    ARTEFACTS.mkdir(parents=True, exist_ok=True)
    return ARTEFACTS


@pytest.fixture(scope="module")
def lab(browser: Any, lab_url: str) -> Iterator[Lab]:
    """One tab of SCARA Lab shared by the tests of a module, in file order.

    A page load costs about 10 s here: SwiftShader compiles the scene's shaders on the first
    frame, and the page's main thread waits for it (in a WebGL readPixels). So the tests share
    a tab and set every control they rely on, rather than each loading the page again."""
    context = browser.new_context(viewport=VIEWPORT)
    page = Lab(context, lab_url).open()
    page.close_notification()  # it covers part of the page, and of any screenshot
    yield page
    context.close()


@pytest.fixture
def fresh_lab(browser: Any, lab_url: str) -> Iterator[Any]:
    """A factory of new tabs, each in its own browser context (its own viser client)."""
    contexts: list[Any] = []

    def make() -> Lab:
        context = browser.new_context(viewport=VIEWPORT)
        contexts.append(context)
        return Lab(context, lab_url).open()

    yield make
    for context in contexts:
        context.close()
