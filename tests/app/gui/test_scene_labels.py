"""The scene's labels: in the tab's language, and no two of them overlap at the presets.

viser 1.1.1 draws labels on the GPU (signed-distance-field glyphs, no DOM), so their boxes
are estimated here the way its client lays them out (``viser/client/src/label``):

* a label's anchor point is projected with the tab's camera (the position, look-at and up
  that ``Session`` gives it, viser's default vertical field of view of 75°) onto the
  canvas, which at 1440 × 900 is the viewport minus the two docked panels;
* a screen-size label is set at 12 × ``font_screen_scale`` CSS px whatever the canvas
  height (the 800 px reference height cancels with the projection);
* its box is the text block (width of the text in the font Chromium picks for the label
  font stack here, Liberation Sans for "Arial"; height ascent + descent) padded by 0.2 of
  the line height, and the box's ``anchor`` point sits on the projected point.
"""

from __future__ import annotations

import math
from functools import cache
from pathlib import Path

import numpy as np
import pytest
from PIL import ImageFont

from app.gui.controls import CONTROL_PANEL_WIDTH, EXERCISE_PANEL_WIDTH, PRESETS
from app.gui.scene import LabelSpec, placed_labels, scene_geometry
from app.values.panels import NEAR_SINGULAR_INDEX, panel_values
from app.values.state import THETA3_CHOICES, StudentState

# The tab's camera (app.gui.session.Session) and viser's default field of view.
CAMERA_POSITION = np.array([0.55, -1.05, 0.45])
CAMERA_LOOK_AT = np.array([0.3, 0.0, -0.12])
CAMERA_UP = np.array([0.0, 0.0, 1.0])
FOV_Y = math.radians(75.0)
VIEWPORT = (1440, 900)
#: Each docked panel's edge (its resize handle) takes 4 px more (measured in Chromium:
#: the canvas is 462 px wide at 1440 × 900).
PANEL_EDGE_PX = 4
EM_PX = 12.0  # CSS px per em at font_screen_scale 1
PADDING = 0.2  # of the line height, around the text block
GAP_PX = 1.0  # two boxes must stay at least this far apart
FONT = Path("/usr/share/fonts/truetype/liberation/LiberationSans-Regular.ttf")


@pytest.mark.parametrize(
    ("lang", "label"), [("fr", "singulier : det J = 0"), ("en", "singular: det J = 0")]
)
def test_singular_label_is_in_the_tab_language(lang: str, label: str) -> None:
    state = StudentState(q=(0.3, math.pi, 0.1, 0.0), lang=lang)
    values = panel_values(state)
    assert values["status"]["singular"] is True
    g = scene_geometry(
        values["numbers"], values["status"], state.theta3, state.q, NEAR_SINGULAR_INDEX, lang
    )
    assert g.singular_text == label


@cache
def _font() -> ImageFont.FreeTypeFont:
    return ImageFont.truetype(str(FONT), 1000)


def text_box(spec: LabelSpec) -> tuple[float, float]:
    """Width and height (CSS px) of a label's padded box."""
    size = EM_PX * spec.scale
    ascent, descent = _font().getmetrics()
    line = (ascent + descent) / 1000 * size
    lines = spec.text.split("\n")  # viser splits a label's lines on newlines
    width = max(_font().getlength(text) for text in lines) / 1000 * size
    pad = PADDING * line
    return width + pad, line * len(lines) + pad


def project(point: np.ndarray, width: int, height: int) -> tuple[float, float, float]:
    """Canvas pixel (x right, y down) and depth of a world point, as three.js projects it."""
    forward = CAMERA_LOOK_AT - CAMERA_POSITION
    forward /= np.linalg.norm(forward)
    right = np.cross(forward, CAMERA_UP)
    right /= np.linalg.norm(right)
    up = np.cross(right, forward)
    d = point - CAMERA_POSITION
    depth = float(d @ forward)
    t = math.tan(FOV_Y / 2)
    x = width / 2 * (1 + float(d @ right) / (depth * t * width / height))
    y = height / 2 * (1 - float(d @ up) / (depth * t))
    return x, y, depth


def label_box(spec: LabelSpec, point: np.ndarray, width: int, height: int) -> tuple[float, ...]:
    """(left, top, right, bottom) of a label's box on the canvas."""
    x, y, _ = project(point, width, height)
    w, h = text_box(spec)
    vertical, horizontal = spec.anchor.split("-")
    left = x - {"left": 0.0, "center": w / 2, "right": w}[horizontal]
    top = y - {"top": 0.0, "center": h / 2, "bottom": h}[vertical]
    return left, top, left + w, top + h


def overlap(a: tuple[float, ...], b: tuple[float, ...]) -> bool:
    return not (
        a[2] + GAP_PX <= b[0]
        or b[2] + GAP_PX <= a[0]
        or a[3] + GAP_PX <= b[1]
        or b[3] + GAP_PX <= a[1]
    )


def boxes(
    name: str, theta3: str, lang: str = "fr"
) -> tuple[dict[str, tuple[float, ...]], int, int]:
    state = StudentState(q=PRESETS[name], theta3=theta3)
    values = panel_values(state)
    g = scene_geometry(
        values["numbers"], values["status"], theta3, state.q, NEAR_SINGULAR_INDEX, lang
    )
    width = VIEWPORT[0] - CONTROL_PANEL_WIDTH - EXERCISE_PANEL_WIDTH - 2 * PANEL_EDGE_PX
    height = VIEWPORT[1]
    return (
        {spec.text: label_box(spec, point, width, height) for spec, point in placed_labels(g)},
        width,
        height,
    )


def test_projection_puts_the_look_at_point_at_the_centre() -> None:
    x, y, depth = project(CAMERA_LOOK_AT, 470, 900)
    assert (x, y) == pytest.approx((235.0, 450.0))
    assert depth == pytest.approx(float(np.linalg.norm(CAMERA_LOOK_AT - CAMERA_POSITION)))


def test_label_box_matches_viser_sizing() -> None:
    """A 12 px em at scale 1: Liberation Sans's line is 1.117 em (ascent + descent of its
    hhea table: 1854 + 434 of 2048 units), padded by 0.2 of it."""
    spec = LabelSpec("/x", None, "x", (0.0, 0.0, 0.0), "top-left", 1.0)
    _, h = text_box(spec)
    assert h == pytest.approx(12 * (1854 + 434) / 2048 * 1.2, rel=0.02)


@pytest.mark.parametrize("lang", ["fr", "en"])
@pytest.mark.parametrize("theta3", THETA3_CHOICES)
@pytest.mark.parametrize("name", list(PRESETS))
def test_no_two_labels_overlap_at_the_presets(name: str, theta3: str, lang: str) -> None:
    placed, width, height = boxes(name, theta3, lang)
    texts = list(placed)
    clashes = [
        (a, b) for i, a in enumerate(texts) for b in texts[i + 1 :] if overlap(placed[a], placed[b])
    ]
    assert clashes == []
    outside = [
        text
        for text, (left, top, right, bottom) in placed.items()
        if left < 0 or top < 0 or right > width or bottom > height
    ]
    assert outside == []
