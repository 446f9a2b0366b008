"""The scene's labels are laid out in Python for the tab's camera and the 1440 × 900
canvas (``app.gui.label_layout.CAMERA``; tests/app/gui/test_scene_labels.py checks the
layout at random poses): the canvas in the browser must be that one, and the camera the
one the tab is given. Screenshots at the poses of the report, in both languages, are kept
in tests/artefacts/ to look at."""

from __future__ import annotations

import contextlib
from pathlib import Path
from typing import TYPE_CHECKING, Any

import pytest
from playwright.sync_api import TimeoutError as PlaywrightTimeout

from app.gui.label_layout import CAMERA

if TYPE_CHECKING:
    from tests.browser.conftest import Lab

_CANVAS = """() => {
  const c = document.querySelector('canvas[data-engine]');
  const r = c.getBoundingClientRect();
  return [Math.round(r.width), Math.round(r.height)];
}"""


@pytest.mark.parametrize("lang", ["fr", "en"])
def test_the_canvas_is_the_one_the_labels_are_laid_out_for(
    fresh_lab: Any, lab_url: str, artefacts: Path, lang: str
) -> None:
    lab: Lab = fresh_lab()
    for k, q in enumerate(("30,45,100,10", "0,150,0,0")):
        lab.page.goto(f"{lab_url}?q={q}&lang={lang}")
        lab.page.get_by_test_id("readout-q").wait_for()
        lab.page.wait_for_function("() => document.querySelector('canvas[data-engine]')")
        # The canvas takes its width once both panels are laid out, a moment after the
        # readout: wait for that (a canvas that never gets it fails below).
        with contextlib.suppress(PlaywrightTimeout):
            lab.page.wait_for_function(
                f"() => ({_CANVAS})().join() === '{CAMERA.width},{CAMERA.height}'",
                timeout=10_000,
            )
        assert tuple(lab.page.evaluate(_CANVAS)) == (CAMERA.width, CAMERA.height)
        lab.close_notification(timeout_ms=3_000)
        lab.page.wait_for_timeout(1_500)  # the scene's first frames
        lab.page.locator("canvas[data-engine]").screenshot(
            path=str(artefacts / f"scene-labels-{lang}-{k}.png")
        )
    assert not lab.errors, lab.errors
