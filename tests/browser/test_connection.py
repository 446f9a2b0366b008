"""The page's connection to the server: an address with a fragment connects, and a lost
connection says "reconnecting" until the server's GUI process is back.

Real Chromium against ``scara-lab`` (the ``lab_app`` fixture).
"""

from __future__ import annotations

import contextlib
import json
import os
import signal
import time
import urllib.error
import urllib.request
from typing import Any

from tests.browser.conftest import Lab, RunningApp
from tests.security.test_classroom_attacks import listening_ports
from tests.support.classroom_client import descendants


def _open(browser: Any, url: str) -> Lab:
    lab = Lab(browser.new_context(viewport={"width": 1440, "height": 900}), url)
    lab.page.goto(url)
    lab.page.get_by_test_id("readout-q").wait_for(state="attached", timeout=90_000)
    return lab


def test_an_address_with_a_fragment_connects(browser: Any, lab_url: str) -> None:
    for address in (lab_url + "#abc", lab_url + "?lang=en#x", lab_url + "#"):
        lab = _open(browser, address)
        try:
            lab.page.get_by_text("Connected", exact=True).wait_for()
            assert not lab.errors, (address, lab.errors)
        finally:
            lab.context.close()


def _health(app: RunningApp) -> tuple[int, dict[str, Any]]:
    try:
        with urllib.request.urlopen(f"http://127.0.0.1:{app.port}/api/health", timeout=5) as r:
            return r.status, json.loads(r.read())
    except urllib.error.HTTPError as exc:
        return exc.code, json.loads(exc.read())


def _gui_pid(app: RunningApp) -> int:
    for pid in descendants(app.proc.pid):
        with contextlib.suppress(OSError):
            if listening_ports(pid):
                return pid
    raise AssertionError("no process below the server listens")


def test_a_lost_connection_says_reconnecting_and_health_says_why(
    browser: Any, lab_app: RunningApp, lab_url: str
) -> None:
    lab = _open(browser, lab_url + "?lang=en")
    try:
        lab.page.get_by_text("Connected", exact=True).wait_for()
        assert lab.page.get_by_test_id("connection-lost").count() == 0
        os.kill(_gui_pid(lab_app), signal.SIGKILL)
        # While the GUI process is down, health tells the truth, with the reason.
        seen: list[tuple[int, dict[str, Any]]] = []
        deadline = time.monotonic() + 60
        while time.monotonic() < deadline:
            seen.append(_health(lab_app))
            if seen[-1][0] == 503:
                break
            time.sleep(0.05)
        code, body = seen[-1]
        print(f"\nhealth after the GUI process was killed: {code} {body}")
        assert code == 503 and body["status"] == "down" and "GUI process" in body["reason"]
        banner = lab.page.get_by_test_id("connection-lost")
        banner.wait_for(timeout=30_000)
        assert "reconnecting" in banner.inner_text()
        # Back: the banner goes, the tab is whole again, and health is 200.
        banner.wait_for(state="detached", timeout=120_000)
        lab.page.get_by_test_id("readout-q").wait_for(state="attached", timeout=60_000)
        deadline = time.monotonic() + 60
        while _health(lab_app)[0] != 200 and time.monotonic() < deadline:
            time.sleep(0.1)
        assert _health(lab_app) == (
            200,
            {"status": "ok", "version": _health(lab_app)[1]["version"]},
        )
    finally:
        lab.context.close()
