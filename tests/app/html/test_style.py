"""The project's colours are readable on the panels' light backgrounds (WCAG 2.1 AA: text at
4.5:1, the marks of a plot or a bar at 3:1), and the panels' HTML names its formula boxes."""

from __future__ import annotations

import json
import re

import pytest

from app.html import render, style
from app.html.live import live_html
from app.i18n import t
from app.values.panels import panel_values
from app.values.state import StudentState


def relative_luminance(colour: str) -> float:
    """WCAG 2.1's relative luminance of ``#rgb`` or ``#rrggbb``."""
    hex_digits = colour.lstrip("#")
    if len(hex_digits) == 3:
        hex_digits = "".join(c * 2 for c in hex_digits)
    channels = [int(hex_digits[i : i + 2], 16) / 255 for i in (0, 2, 4)]
    linear = [c / 12.92 if c <= 0.04045 else ((c + 0.055) / 1.055) ** 2.4 for c in channels]
    return 0.2126 * linear[0] + 0.7152 * linear[1] + 0.0722 * linear[2]


def contrast(a: str, b: str) -> float:
    la, lb = sorted((relative_luminance(a), relative_luminance(b)), reverse=True)
    return (la + 0.05) / (lb + 0.05)


def test_the_contrast_formula_on_known_pairs() -> None:
    assert contrast("#000000", "#ffffff") == pytest.approx(21.0)
    assert contrast("#ffffff", "#ffffff") == pytest.approx(1.0)
    # Mantine's "dimmed" grey on white: what axe-core reported on viser's labels.
    assert contrast("#868e96", "#ffffff") == pytest.approx(3.32, abs=0.01)


TEXT_COLOURS = {
    "GOOD": style.GOOD,
    "WARNING": style.WARNING,
    "BAD": style.BAD,
    "TAU_COLOUR": style.TAU_COLOUR,
    "DIMMED_TEXT": style.DIMMED_TEXT,
}


@pytest.mark.parametrize("name", sorted(TEXT_COLOURS))
@pytest.mark.parametrize("background", style.LIGHT_BACKGROUNDS)
def test_text_colours_reach_4_5_to_1(name: str, background: str) -> None:
    assert contrast(TEXT_COLOURS[name], background) >= 4.5, (name, background)


GRAPHIC_COLOURS = {
    **{f"TERM_COLOURS[{k}]": v for k, v in style.TERM_COLOURS.items()},
    **{f"JOINT_COLOURS[{i}]": v for i, v in enumerate(style.JOINT_COLOURS)},
    "NEUTRAL": style.NEUTRAL,
    "TAU_COLOUR": style.TAU_COLOUR,
}


@pytest.mark.parametrize("name", sorted(GRAPHIC_COLOURS))
@pytest.mark.parametrize("background", style.LIGHT_BACKGROUNDS)
def test_bars_and_curves_reach_3_to_1(name: str, background: str) -> None:
    """A τ bar on its track, a curve on a plot: graphics that carry meaning (1.4.11)."""
    assert contrast(GRAPHIC_COLOURS[name], background) >= 3.0, (name, background)


def test_white_text_on_a_red_button_and_the_focus_ring() -> None:
    assert contrast("#ffffff", style.DANGER) >= 4.5
    for background in style.LIGHT_BACKGROUNDS:
        assert contrast(style.FOCUS, background) >= 3.0  # a visible focus (non-text, 3:1)


def test_the_page_css_carries_the_colours_of_style() -> None:
    css = style.page_css()
    for colour in (style.DIMMED_TEXT, style.DANGER, style.FOCUS):
        assert colour in css
    assert ".scara-sr-only" in css


def test_the_title_carries_the_page_scripts_words_in_its_language() -> None:
    for lang, degrees in (("fr", "en degrés"), ("en", "in degrees")):
        html = render.title_html(lang)
        assert html.startswith("<h1 ")
        raw = re.search(r'data-scara-a11y="([^"]*)"', html)
        assert raw is not None
        words = json.loads(raw.group(1).replace("&quot;", '"').replace("&#x27;", "'"))
        assert words["lang"] == lang
        assert words["units"]["°"] == degrees
        assert words["parts"][t("part_3", lang)] == "3"
        assert set(words["singularity"]) == {"ok", "near", "singular"}


def test_every_formula_box_of_the_panels_is_named() -> None:
    """Each live and derived formula box carries a name a screen reader says."""
    for lang, at_pose in (("fr", "à la pose actuelle"), ("en", "at the current pose")):
        values = panel_values(StudentState(lang=lang))
        for question in ("1a", "1b", "2a", "2b", "2c", "3a", "3b", "3c"):
            html = live_html(question, values) + render.derived_html(question, values, lang)
            boxes = re.findall(r'<div style="overflow-x:auto;overflow-y:hidden[^>]*>', html)
            assert boxes, question
            for box in boxes:
                assert 'role="group" aria-label="' in box, (question, box)
        live = live_html("1b", values)
        assert f'aria-label="⁰A₄ {at_pose}"' in live
