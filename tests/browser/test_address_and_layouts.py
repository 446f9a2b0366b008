"""The address carries the state, and the app is usable on a phone and a tablet.

Real Chromium against ``scara-lab`` (the ``lab_url`` fixture). Each test opens its own
browser context, with the viewport it is about.
"""

from __future__ import annotations

import re
from typing import Any

import pytest
from playwright.sync_api import expect

from tests.browser.conftest import Lab

PHONE = {"width": 390, "height": 844}
TABLET = {"width": 1024, "height": 768}
PARTS_FR = ("1 · MGD", "2 · MCD", "3 · Dynamique")
QUESTIONS = {
    "1 · MGD": ("1a", "1b"),
    "2 · MCD": ("2a", "2b", "2c"),
    "3 · Dynamique": ("3a", "3b", "3c"),
}

_CANVAS_WIDTH = """() => Math.max(...[...document.querySelectorAll('canvas')]
                     .map(c => c.getBoundingClientRect().width))"""


def open_at(browser: Any, url: str, viewport: dict[str, int] | None = None, **kw: Any) -> Lab:
    context = browser.new_context(viewport=viewport or {"width": 1440, "height": 900}, **kw)
    lab = Lab(context, url)
    lab.page.goto(url)
    # A first load compiles the scene's shaders in software: allow for a loaded machine.
    lab.page.get_by_test_id("readout-q").wait_for(state="attached", timeout=90_000)
    return lab


def test_an_address_opens_at_its_state_and_follows_the_moves(browser: Any, lab_url: str) -> None:
    lab = open_at(browser, lab_url + "?q=30,45,100,10&lang=en&tab=2")
    try:
        lab.wait_readout("θ1 = 30.0°", "θ2 = 45.0°", "d3 = 100.0 mm", "θ4 = 10.0°")
        lab.page.get_by_test_id("question-2a").wait_for()  # the part the address named
        assert lab.page.get_by_test_id("question-1a").count() == 0  # only the open part
        lab.page.get_by_role("button", name="Reset", exact=True).wait_for()  # English
        # A move shows in the address...
        lab.set("θ2 (°)", 60)
        lab.wait_readout("θ2 = 60.0°")
        lab.page.wait_for_url(re.compile(r"q=30,60,100,10"))
        # ...so a reload comes back to the same place.
        lab.page.reload()
        lab.page.get_by_test_id("readout-q").wait_for(state="attached")
        lab.wait_readout("θ1 = 30.0°", "θ2 = 60.0°", "d3 = 100.0 mm")
        lab.page.get_by_test_id("question-2a").wait_for()
        assert "lang=en" in lab.page.url and "tab=2" in lab.page.url
        assert not lab.errors, lab.errors
    finally:
        lab.context.close()


def test_a_bad_address_opens_the_app_clamped_with_a_notice(browser: Any, lab_url: str) -> None:
    lab = open_at(browser, lab_url + "?q=500,abc,-40,1e308&tab=zzz&lang=xx")
    try:
        lab.wait_readout("θ1 = 105.0°", "θ2 = 0.0°", "d3 = 0.0 mm", "θ4 = 360.0°")
        notice = lab.page.locator("[class*=Notification]", has_text="Adresse corrigée")
        notice.first.wait_for()
        lab.page.get_by_test_id("question-1a").wait_for()
        lab.page.wait_for_url(re.compile(r"\?q=105,0,0,360$"))
        assert not lab.errors, lab.errors
    finally:
        lab.context.close()


@pytest.mark.parametrize(
    ("name", "viewport", "mobile"), [("phone", PHONE, True), ("tablet", TABLET, False)]
)
def test_every_panel_and_slider_can_be_reached(
    browser: Any, lab_url: str, artefacts: Any, name: str, viewport: dict[str, int], mobile: bool
) -> None:
    lab = open_at(browser, lab_url, viewport, is_mobile=mobile, has_touch=mobile)
    page = lab.page
    try:
        for label in ("θ1 (°)", "θ2 (°)", "d3 (mm)", "θ4 (°)"):
            thumb = lab.thumb(label)
            thumb.scroll_into_view_if_needed()
            assert thumb.is_visible(), label
        lab.set("θ2 (°)", 30)
        lab.wait_readout("θ2 = 30.0°")
        for part in PARTS_FR:
            button = page.get_by_role("button", name=part, exact=True)
            button.scroll_into_view_if_needed()
            button.click()
            for qid in QUESTIONS[part]:
                heading = page.get_by_test_id(f"question-{qid}")
                heading.scroll_into_view_if_needed()
                assert heading.is_visible(), (name, qid)
                box = heading.bounding_box()
                assert box is not None and 0 <= box["x"] < viewport["width"], (qid, box)
                live = page.get_by_test_id(f"live-{qid}")
                if live.count():
                    live.scroll_into_view_if_needed()
                    assert live.is_visible(), (name, qid)
        # The scene keeps a usable share of a tablet's screen (a canvas wider than half).
        width = page.evaluate(_CANVAS_WIDTH)
        if name == "tablet":
            assert width > viewport["width"] / 2, width
        page.screenshot(path=str(artefacts / f"layout-{name}.png"))
        assert not lab.errors, lab.errors
    finally:
        lab.context.close()


def test_an_address_corrected_back_to_the_start_is_rewritten(browser: Any, lab_url: str) -> None:
    """``?q=abc`` is corrected to q = 0, the state the tab already had: the page does not
    change, and the address bar is still rewritten to the corrected address."""
    lab = open_at(browser, lab_url + "?q=abc")
    try:
        lab.page.locator("[class*=Notification]", has_text="Adresse corrigée").first.wait_for()
        lab.page.wait_for_url(re.compile(r"\?q=0,0,0,0$"))
    finally:
        lab.context.close()


def test_theta3_from_the_address_shows_in_its_dropdown(browser: Any, lab_url: str) -> None:
    """After opening ``theta3=90`` the θ3 (NB) dropdown reads π/2, as the matrices use."""
    lab = open_at(browser, lab_url + "?q=0,0,0,0&theta3=90&lang=en")
    try:
        lab.page.get_by_role("button", name="Reset", exact=True).wait_for()
        label = lab.page.locator("label", has_text="θ3 (NB)").first
        label.wait_for()
        choice = lab.page.locator(f"[id='{label.get_attribute('for')}']")
        expect(choice).to_have_value("π/2")
        lab.page.wait_for_url(re.compile(r"theta3=90"))
    finally:
        lab.context.close()
