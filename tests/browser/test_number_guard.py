"""A number field left with text that is not a number ("abc", which the field empties)
gets its value back and the tab shows the guard's notice (``app/static/number_guard.js``)."""

from __future__ import annotations

from typing import Any

from playwright.sync_api import expect

from tests.browser.test_address_and_layouts import open_at


def test_abc_in_a_number_field_keeps_the_value_with_a_notice(browser: Any, lab_url: str) -> None:
    lab = open_at(browser, lab_url + "?q=30,0,0,0")
    try:
        lab.wait_readout("θ1 = 30.0°")
        box = lab.box("θ1 (°)")
        expect(box).to_have_value("30")
        box.click()
        box.press("Control+A")
        lab.page.keyboard.type("abc")
        box.press("Enter")
        notice = lab.page.locator("[class*=Notification]", has_text="ce n'est pas un nombre")
        notice.first.wait_for()
        expect(notice.first).to_contain_text("θ1 (°)")
        expect(box).to_have_value("30")  # not blank
        lab.wait_readout("θ1 = 30.0°")
        assert not lab.errors, lab.errors
    finally:
        lab.context.close()
