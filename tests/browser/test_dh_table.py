"""Question 1(a)'s DH table in a real Chromium: the student types the printed table, and their
ghost frames R1′…R4′ sit on the arm's R1…R4 (read from the scene's nodes as the page
receives them); α2 = 0 flips z2′, and "Check my table" names row 2.

The scene's nodes are read from the websocket frames the page receives (viser's wire format:
two lengths, then zstd-compressed msgpack): every ``SetPositionMessage`` and
``SetOrientationMessage``, so the poses compared are the ones the browser draws.
"""

from __future__ import annotations

import threading
import time
import urllib.parse
from pathlib import Path
from typing import Any

import numpy as np

from tests.browser.conftest import VIEWPORT, Lab

PRINTED = [["0", "a1", "θ1", "0"], ["π", "a2", "θ2", "0"], ["π", "0", "0", "d3"]]
PRINTED.append(["π", "0", "θ4", "d4"])
COLUMNS = (("α", "rad"), ("a", "mm"), ("θ", "rad"), ("d", "mm"))
ARM = ("/R0", "/R0/R1", "/R0/R1/R2", "/R0/R1/R2/R3", "/R0/R1/R2/R3/R4")
GHOSTS = tuple(f"/dh_ghost/R{i}" for i in range(1, 5))


class SceneNodes:
    """The pose of every scene node, as the page received it (relative to its parent)."""

    def __init__(self) -> None:
        self.lock = threading.Lock()
        self.wxyz: dict[str, tuple[float, ...]] = {}
        self.position: dict[str, tuple[float, ...]] = {}
        self.errors: list[str] = []

    def frame_received(self, payload: Any) -> None:
        if isinstance(payload, str):
            return
        try:
            import msgspec
            import zstandard

            data = bytes(payload)
            size = int.from_bytes(data[:8], "little")
            compressed = int.from_bytes(data[8:16], "little")
            inner = zstandard.ZstdDecompressor().decompress(
                data[16 : 16 + compressed], max_output_size=size
            )
            messages = msgspec.msgpack.decode(inner)["messages"]
        except Exception as exc:  # a frame we cannot read is a failure of the test
            self.errors.append(repr(exc))
            return
        with self.lock:
            for m in messages:
                kind, name = m.get("type"), m.get("name")
                if kind == "SetPositionMessage":
                    self.position[name] = tuple(m["position"])
                elif kind == "SetOrientationMessage":
                    self.wxyz[name] = tuple(m["wxyz"])
                elif kind == "FrameMessage":  # a node (re)created starts at the identity
                    self.position[name] = (0.0, 0.0, 0.0)
                    self.wxyz[name] = (1.0, 0.0, 0.0, 0.0)

    def local(self, name: str) -> np.ndarray:
        import viser.transforms as tf

        with self.lock:
            wxyz = self.wxyz.get(name, (1.0, 0.0, 0.0, 0.0))
            position = self.position.get(name, (0.0, 0.0, 0.0))
        pose = tf.SE3.from_rotation_and_translation(
            tf.SO3(np.asarray(wxyz, dtype=float)), np.asarray(position, dtype=float)
        )
        return np.asarray(pose.as_matrix())

    def world(self, name: str) -> np.ndarray:
        """The node's pose in the world: its parents' poses composed."""
        parts = name.strip("/").split("/")
        matrix = np.eye(4)
        for k in range(1, len(parts) + 1):
            matrix = matrix @ self.local("/" + "/".join(parts[:k]))
        return matrix


def cell(lab: Lab, row: int, column: int) -> Any:
    symbol, unit = COLUMNS[column]
    label = f"{symbol}{'₀₁₂₃₄'[row]} ({unit})"
    return lab.page.locator(
        f"xpath=//label[normalize-space()='{label}']"
        "/ancestor::div[contains(@class,'mantine-Flex-root')][1]"
        "//input[contains(@class,'mantine-TextInput-input')]"
    )


def type_cell(lab: Lab, row: int, column: int, text: str) -> None:
    box = cell(lab, row, column)
    box.fill(text)
    box.press("Tab")
    lab.page.wait_for_timeout(150)  # a person types slower than Playwright


def wait_until(check: Any, timeout: float = 30.0) -> Any:
    """The first true value of ``check()``, or the last one after ``timeout`` seconds."""
    deadline = time.monotonic() + timeout
    value = check()
    while not value and time.monotonic() < deadline:
        time.sleep(0.2)
        value = check()
    return value


def gap(nodes: SceneNodes, k: int) -> float:
    """How far ghost R{k}′ is from the arm's R{k} (largest entry of the difference)."""
    return float(np.abs(nodes.world(GHOSTS[k - 1]) - nodes.world(ARM[k])).max())


def test_the_printed_table_draws_ghosts_on_r1_to_r4_and_alpha2_zero_names_row_2(
    browser: Any, lab_url: str, artefacts: Path
) -> None:
    context = browser.new_context(viewport=VIEWPORT)
    lab = Lab(context, lab_url + "?q=30,45,100,10")
    nodes = SceneNodes()
    lab.page.on("websocket", lambda ws: ws.on("framereceived", nodes.frame_received))
    try:
        lab.open()
        lab.close_notification()
        lab.wait_readout("θ1 = 30.0°", "θ2 = 45.0°", "d3 = 100.0 mm", "θ4 = 10.0°")
        lab.page.get_by_test_id("dh-help").wait_for()
        for r, row in enumerate(PRINTED, start=1):
            for c, text in enumerate(row):
                type_cell(lab, r, c, text)
        cells = "|".join(c for row in PRINTED for c in row)
        lab.page.wait_for_url(lambda url: urllib.parse.quote(cells, safe="") in url)

        # The ghosts coincide with R1…R4 (R0 is the world of both) within 1e-9.
        def all_close() -> bool:
            return all(gap(nodes, k) < 1e-9 for k in range(1, 5))

        assert wait_until(all_close), [gap(nodes, k) for k in range(1, 5)]
        assert np.allclose(nodes.world(ARM[0]), np.eye(4), atol=1e-12)
        lab.page.get_by_role("button", name="Vérifier mon tableau").click()
        verdict = lab.page.get_by_test_id("dh-verdict")
        verdict.wait_for()
        assert verdict.get_attribute("data-verdict") == "right"
        assert verdict.get_attribute("data-convention") == "figure"

        # α2 = 0: z2′ flips (it points up, the arm's z2 down), and the check names row 2.
        type_cell(lab, 2, 0, "0")

        def z2_flipped() -> bool:
            z_ghost = nodes.world(GHOSTS[1])[:3, 2]
            z_arm = nodes.world(ARM[2])[:3, 2]
            return bool(np.allclose(z_ghost, -z_arm, atol=1e-9))

        assert wait_until(z2_flipped)
        assert gap(nodes, 1) < 1e-9  # R1′ did not move
        lab.page.get_by_role("button", name="Vérifier mon tableau").click()
        lab.page.wait_for_function(
            """() => {
                const v = document.querySelector('[data-testid="dh-verdict"]');
                return v && v.dataset.verdict === 'wrong';
            }"""
        )
        first = lab.page.get_by_test_id("dh-problem").first
        assert first.get_attribute("data-row") == "2"
        assert first.get_attribute("data-column") == "alpha"
        assert first.inner_text().startswith("Ligne 2, colonne α : z2 pointe vers le haut")
        lab.page.screenshot(path=str(artefacts / "dh_table_alpha2_zero.png"))
        assert not nodes.errors, nodes.errors
        assert not lab.errors, lab.errors
    finally:
        context.close()


def test_a_hostile_dh_address_is_read_as_cells_with_a_notice(browser: Any, lab_url: str) -> None:
    hostile = urllib.parse.quote("__import__('os')|" + "x" * 300 + "|[[1,2],[3,4]]", safe="")
    context = browser.new_context(viewport=VIEWPORT)
    lab = Lab(context, lab_url + f"?q=0,0,0,0&dh={hostile}")
    try:
        lab.page.goto(lab.url)
        lab.page.get_by_test_id("readout-q").wait_for(state="attached", timeout=90_000)
        lab.page.get_by_text("Adresse corrigée").wait_for()  # 16 cells expected, one cut
        lab.page.get_by_test_id("dh-notice").wait_for()  # the first cell is refused
        assert "Ligne 1, colonne α" in lab.page.get_by_test_id("dh-notice").inner_text()
        assert cell(lab, 1, 0).input_value() == "__import__('os')"
        assert len(cell(lab, 1, 1).input_value()) == 60
        assert not lab.errors, lab.errors
    finally:
        context.close()
