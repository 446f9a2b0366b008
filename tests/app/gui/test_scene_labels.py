"""The scene's labels: in the tab's language, and no two of them overlap, at the presets and
at random poses across the workspace (seeded), in both languages.

viser 1.1.1 draws labels on the GPU (signed-distance-field glyphs, no DOM), so their boxes
are estimated here the way its client lays them out (``viser/client/src/label``):

* a label's anchor point is projected with the tab's camera (``app.gui.label_layout.CAMERA``:
  the position, look-at and up that ``Session`` gives it, viser's default vertical field of
  view of 75°) onto the canvas, which at 1440 × 900 is the viewport minus the two docked
  panels;
* a screen-size label is set at 12 × ``font_screen_scale`` CSS px whatever the canvas
  height (the 800 px reference height cancels with the projection);
* its box is the text block (width of the text in the font Chromium picks for the label
  font stack here, Liberation Sans for "Arial", measured here with the font file itself,
  not with the app's table; height ascent + descent) padded by 0.2 of the line height, and
  the box's ``anchor`` point sits on the projected point.
"""

from __future__ import annotations

import math
from functools import cache
from pathlib import Path
from typing import Any

import numpy as np
import pytest
from PIL import ImageFont

from app.gui.controls import CONTROL_PANEL_WIDTH, EXERCISE_PANEL_WIDTH, PRESETS
from app.gui.label_layout import CAMERA, Camera, LabelSpec, box_size
from app.gui.scene import placed_labels, scene_geometry
from app.values.panels import NEAR_SINGULAR_INDEX, panel_values
from app.values.state import THETA3_CHOICES, StudentState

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
    """Canvas pixel (x right, y down) and depth of a world point on a canvas of that size."""
    return Camera(width=width, height=height).project(point)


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
    q: tuple[float, ...], theta3: str, lang: str = "fr"
) -> tuple[dict[str, tuple[float, ...]], int, int]:
    state = StudentState(q=q, theta3=theta3, lang=lang)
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
    x, y, depth = project(np.array(CAMERA.look_at), 470, 900)
    assert (x, y) == pytest.approx((235.0, 450.0))
    distance = np.linalg.norm(np.subtract(CAMERA.look_at, CAMERA.position))
    assert depth == pytest.approx(float(distance))


def test_the_layout_is_for_the_canvas_of_the_wide_layout() -> None:
    width = VIEWPORT[0] - CONTROL_PANEL_WIDTH - EXERCISE_PANEL_WIDTH - 2 * PANEL_EDGE_PX
    assert (CAMERA.width, CAMERA.height) == (width, VIEWPORT[1])


@pytest.mark.parametrize(
    "text", ["R4 · O4 = E  (d4 = -20 mm, α4 = π)", "a2 = 275 mm  ·  α2 = π", "d3 = 100 mm"]
)
def test_the_apps_box_estimate_is_the_fonts(text: str) -> None:
    """The layout's table of advance widths gives the width the font file gives."""
    spec = LabelSpec("/x", None, text, (0.0, 0.0, 0.0), "top-left", 0.8)
    assert box_size(spec) == pytest.approx(text_box(spec), rel=0.01)


def test_label_box_matches_viser_sizing() -> None:
    """A 12 px em at scale 1: Liberation Sans's line is 1.117 em (ascent + descent of its
    hhea table: 1854 + 434 of 2048 units), padded by 0.2 of it."""
    spec = LabelSpec("/x", None, "x", (0.0, 0.0, 0.0), "top-left", 1.0)
    _, h = text_box(spec)
    assert h == pytest.approx(12 * (1854 + 434) / 2048 * 1.2, rel=0.02)


def visible(box: tuple[float, ...], width: int, height: int) -> bool:
    return box[2] > 0 and box[0] < width and box[3] > 0 and box[1] < height


def defects(q: tuple[float, ...], theta3: str, lang: str) -> tuple[list[Any], list[str]]:
    """The pairs of labels on the canvas that overlap, and the labels of points on the
    canvas that its edge cuts."""
    placed, width, height = boxes(q, theta3, lang)
    state = StudentState(q=q, theta3=theta3, lang=lang)
    values = panel_values(state)
    g = scene_geometry(
        values["numbers"], values["status"], theta3, state.q, NEAR_SINGULAR_INDEX, lang
    )
    points = {p.spec.text: project(p.point, width, height) for p in g.labels}
    texts = [text for text in placed if visible(placed[text], width, height)]
    clashes = [
        (a, b) for i, a in enumerate(texts) for b in texts[i + 1 :] if overlap(placed[a], placed[b])
    ]
    cut = [
        text
        for text, (left, top, right, bottom) in placed.items()
        if 0 <= points[text][0] <= width
        and 0 <= points[text][1] <= height
        and (left < 0 or top < 0 or right > width or bottom > height)
    ]
    return clashes, cut


@pytest.mark.parametrize("lang", ["fr", "en"])
@pytest.mark.parametrize("theta3", THETA3_CHOICES)
@pytest.mark.parametrize("name", list(PRESETS))
def test_no_two_labels_overlap_at_the_presets(name: str, theta3: str, lang: str) -> None:
    assert defects(PRESETS[name], theta3, lang) == ([], [])


#: The poses of the issue's report: the labels piled up at the first, R4's was cut at the
#: canvas's edge at the second.
REPORTED = [(30.0, 45.0, 100.0, 10.0), (0.0, 150.0, 0.0, 0.0)]


def _si(pose: tuple[float, float, float, float]) -> tuple[float, ...]:
    t1, t2, d3, t4 = pose
    return (math.radians(t1), math.radians(t2), d3 / 1000, math.radians(t4))


@pytest.mark.parametrize("lang", ["fr", "en"])
@pytest.mark.parametrize("pose", REPORTED)
def test_no_two_labels_overlap_at_the_reported_poses(pose: Any, lang: str) -> None:
    assert defects(_si(pose), "0", lang) == ([], [])


def random_poses(count: int, seed: int) -> list[tuple[float, ...]]:
    """Poses drawn uniformly within the i600's joint limits."""
    rng = np.random.default_rng(seed)
    limits = [(-105.0, 105.0), (-150.0, 150.0), (0.0, 210.0), (-360.0, 360.0)]
    return [_si(tuple(rng.uniform(lo, hi) for lo, hi in limits)) for _ in range(count)]  # type: ignore[arg-type]


@pytest.mark.parametrize("lang", ["fr", "en"])
@pytest.mark.parametrize("theta3", THETA3_CHOICES)
def test_no_two_labels_overlap_at_random_poses(theta3: str, lang: str) -> None:
    """120 poses across the workspace for each θ3 and language: no two labels on the canvas
    overlap, and no label of a point on the canvas is cut by its edge."""
    found = {}
    for q in random_poses(120, seed=24):
        clashes, cut = defects(q, theta3, lang)
        if clashes or cut:
            found[tuple(round(math.degrees(v), 1) for v in q)] = (clashes, cut)
    assert found == {}
