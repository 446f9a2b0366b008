"""The 3-D canvas's quality: lighter on software WebGL only (``app/static/render_quality.js``).

This Chromium draws WebGL in software (SwiftShader), so the page must have asked for its
scene's context without multisampling, unless the address says ``quality=full``; and the
script's decision, given other renderers' names, keeps a real GPU's defaults.
"""

from __future__ import annotations

from collections.abc import Callable, Iterator
from pathlib import Path
from typing import Any

import pytest

SCRIPT = Path(__file__).resolve().parents[2] / "app" / "static" / "render_quality.js"

#: The scene's WebGL context (three.js marks its canvas) and how it was made.
_CONTEXT = """() => {
  const canvas = document.querySelector('canvas[data-engine]');
  const gl = canvas && (canvas.getContext('webgl2') || canvas.getContext('webgl'));
  return {
    antialias: gl ? gl.getContextAttributes().antialias : null,
    quality: window.scaraLabRenderQuality.quality,
    renderer: window.scaraLabRenderQuality.renderer,
    address: window.location.search,
  };
}"""


def _open(browser: Any, url: str) -> dict[str, Any]:
    from tests.browser.conftest import VIEWPORT, WAIT_MS

    context = browser.new_context(viewport=VIEWPORT)
    try:
        page = context.new_page()
        page.set_default_timeout(WAIT_MS)
        page.goto(url)
        page.get_by_test_id("readout-q").wait_for()
        page.wait_for_function("() => document.querySelector('canvas[data-engine]') !== null")
        # The address script has written the state's address by now (with the quality).
        page.wait_for_function("() => window.location.search.startsWith('?q=')")
        return dict(page.evaluate(_CONTEXT))
    finally:
        context.close()


def test_software_webgl_gets_a_scene_without_multisampling(browser: Any, lab_url: str) -> None:
    seen = _open(browser, lab_url)
    assert "SwiftShader" in seen["renderer"], seen  # what this test's Chromium draws with
    assert seen["quality"] == "light" and seen["antialias"] is False, seen


def test_the_address_can_ask_for_the_full_quality(browser: Any, lab_url: str) -> None:
    seen = _open(browser, lab_url + "?q=30,0,0,0&quality=full")
    assert seen["quality"] == "full" and seen["antialias"] is True, seen
    # The state's address follows the tab, and the page's own setting stays in it.
    assert seen["address"] == "?q=30,0,0,0&quality=full", seen


def test_a_hostile_quality_in_the_address_is_dropped(browser: Any, lab_url: str) -> None:
    seen = _open(browser, lab_url + "?q=30,0,0,0&quality=%3Cscript%3Ealert(1)%3C/script%3E")
    assert seen["quality"] == "light", seen  # the default on this software WebGL
    assert seen["address"] == "?q=30,0,0,0", seen  # not kept, not echoed


@pytest.mark.parametrize(
    ("query", "renderer", "quality"),
    [
        (
            "",
            "ANGLE (Google, Vulkan 1.3.0 (SwiftShader Device (Subzero)), SwiftShader driver)",
            "light",
        ),
        ("", "llvmpipe (LLVM 15.0.6, 256 bits)", "light"),
        ("", "Microsoft Basic Render Driver", "light"),
        ("", "ANGLE (NVIDIA, NVIDIA GeForce RTX 3060 Direct3D11 vs_5_0 ps_5_0, D3D11)", "full"),
        ("", "Mali-G52 MC2", "full"),
        ("", "", "full"),  # no WebGL to ask: nothing changed
        ("?q=1,2,3,4&quality=full", "SwiftShader", "full"),
        ("?quality=light", "Intel(R) UHD Graphics 620", "light"),
        ("?quality=<script>", "SwiftShader", "light"),  # anything else: the default
    ],
)
def test_the_decision_by_renderer_and_address(
    query: str, renderer: str, quality: str, decide: Callable[[str, str], str]
) -> None:
    assert decide(query, renderer) == quality


@pytest.fixture(scope="module")
def decide(browser: Any) -> Iterator[Callable[[str, str], str]]:
    """The page script's own ``decide(query, renderer)``, loaded in a blank page."""
    context = browser.new_context()
    page = context.new_page()
    page.set_content("<!doctype html><html><head></head><body></body></html>")
    page.add_script_tag(content=SCRIPT.read_text(encoding="utf-8"))

    def call(query: str, renderer: str) -> str:
        return str(
            page.evaluate(
                "([q, r]) => window.scaraLabRenderQuality.decide(q, r)", [query, renderer]
            )
        )

    yield call
    context.close()
