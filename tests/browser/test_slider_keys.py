"""An arrow key on a slider moves the slider, not the 3-D view (``app/static/slider_keys.js``).

viser's keyboard camera controls listen to the whole document: without SCARA Lab's script,
each ArrowRight on θ1's thumb also turned the camera, which the page then reports to the
server (``ViewerCameraMessage``). So: the messages the page sends while θ1 is stepped with
the keyboard are the slider's values and no camera, while the same key pressed on the page
itself still turns the camera (what the test would see if the script did nothing).
"""

from __future__ import annotations

from collections.abc import Iterator
from typing import Any

import msgspec
import pytest

from tests.browser.conftest import VIEWPORT, WAIT_MS, Lab

_decode = msgspec.msgpack.Decoder().decode


class Listening:
    """A tab of SCARA Lab and the type of every message its page sent to the server."""

    def __init__(self, browser: Any, url: str) -> None:
        self.context = browser.new_context(viewport=VIEWPORT)
        self.lab = Lab(self.context, url)
        self.sent: list[str] = []
        # The websocket opens as the page loads: listen before opening it.
        self.lab.page.on("websocket", lambda ws: ws.on("framesent", self._frame))
        self.lab.open()

    def _frame(self, payload: Any) -> None:
        if isinstance(payload, bytes | bytearray):
            message = _decode(bytes(payload))
            if isinstance(message, dict):
                self.sent.append(str(message.get("type")))

    def press_and_settle(self, target: Any, key: str, times: int) -> list[str]:
        """The messages sent while ``key`` is pressed ``times`` on ``target``, and just after.

        Each press is held for a few frames, as a person's is: the camera's keyboard
        controls move the view on the frames that see the key down."""
        self.lab.page.wait_for_timeout(500)
        start = len(self.sent)
        target.focus()
        for _ in range(times):
            self.lab.page.keyboard.down(key)
            self.lab.page.wait_for_timeout(150)
            self.lab.page.keyboard.up(key)
        self.lab.page.wait_for_timeout(700)  # the camera's smoothing would still report
        return self.sent[start:]

    def hold_until(self, key: str, kind: str, timeout_ms: float = WAIT_MS) -> list[str]:
        """Hold ``key`` on the focused element until the page sends a ``kind`` message (or
        ``timeout_ms`` passes); the messages sent meanwhile. On a loaded machine the page
        draws few frames a second, and the camera turns only on frames that see the key
        down: a fixed wait would be a guess."""
        self.lab.page.wait_for_timeout(500)
        start = len(self.sent)
        waited = 0.0
        self.lab.page.keyboard.down(key)
        try:
            while kind not in self.sent[start:] and waited < timeout_ms:
                self.lab.page.wait_for_timeout(100)
                waited += 100
        finally:
            self.lab.page.keyboard.up(key)
        return self.sent[start:]


@pytest.fixture
def tab(browser: Any, lab_url: str) -> Iterator[Listening]:
    listening = Listening(browser, lab_url)
    yield listening
    listening.context.close()


def test_arrow_keys_on_a_slider_move_the_slider_not_the_camera(tab: Listening) -> None:
    lab = tab.lab
    thumb = lab.thumb("θ1 (°)")
    thumb.focus()
    sent = tab.press_and_settle(thumb, "ArrowRight", 5)
    lab.wait_readout("θ1 = 2.5°")  # five steps of 0.5°
    assert sent.count("GuiUpdateMessage") >= 1, sent
    assert "ViewerCameraMessage" not in sent, sent


def test_arrow_keys_elsewhere_still_turn_the_camera(tab: Listening) -> None:
    tab.lab.page.evaluate("() => document.activeElement && document.activeElement.blur()")
    sent = tab.hold_until("ArrowRight", "ViewerCameraMessage")
    assert "ViewerCameraMessage" in sent, sent
