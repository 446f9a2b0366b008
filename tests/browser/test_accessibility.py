"""Every student can use it: axe-core finds no critical or serious WCAG 2.1 A/AA violation,
and the keyboard alone does a student's round (``app/static/a11y.js``, ``app/html/style.py``).

axe-core (the engine of Lighthouse's accessibility audit; ``axe-playwright-python`` bundles
it) runs in the real page: the app in both languages on every part (1, 2, 3, Cycle,
Simulation) with every folder open, the classroom instructor's view, the phone layout and
the printed key. There is no allow-list: a violation fails, with its rule and element.
"""

from __future__ import annotations

import re
from collections.abc import Iterator
from typing import Any

import pytest

from app.i18n import t
from tests.browser.conftest import VIEWPORT, Lab, RunningApp, _free_port

#: The rules of WCAG 2.1 levels A and AA (axe-core's tags).
WCAG_21_AA = ["wcag2a", "wcag2aa", "wcag21a", "wcag21aa"]
SERIOUS = ("critical", "serious")
PARTS = ("1", "2", "3", "cycle", "sim")
PHONE = {"width": 390, "height": 844}
#: What shows that a part is built (its first question, its plots, its report).
PART_READY = {
    "1": "[data-testid=question-1a]",
    "2": "[data-testid=question-2a]",
    "3": "[data-testid=question-3a]",
    "cycle": ".uplot",
    "sim": "[data-testid=sim-report]",
}

#: Every folder header that is closed, opened (what the keyboard does: Enter on it).
_OPEN_FOLDERS = """() => {
  const closed = [...document.querySelectorAll('[role=button][aria-expanded=false]')];
  closed.forEach((header) => header.click());
  return closed.length;
}"""


def serious_violations(page: Any) -> list[str]:
    """Each critical or serious WCAG 2.1 A/AA violation: its rule, the element and why."""
    from axe_playwright_python.sync_playwright import Axe  # a test extra, like Playwright

    results = Axe().run(page, options={"runOnly": {"type": "tag", "values": WCAG_21_AA}})
    found = []
    for v in results.response["violations"]:
        if v["impact"] not in SERIOUS:
            continue
        for node in v["nodes"]:
            why = " ".join(node.get("failureSummary", "").split())
            found.append(f"{v['id']} ({v['impact']}) at {node['target']}: {why}")
    return found


def open_everything(lab: Lab) -> None:
    """Open every folder (twice: a folder can hold folders), and let the page settle."""
    for _ in range(2):
        lab.page.wait_for_timeout(600)  # the page script names what arrived (a few passes/s)
        lab.page.evaluate(_OPEN_FOLDERS)
    lab.page.wait_for_timeout(800)  # the folders' transition, then the script's next pass


def open_page(browser: Any, url: str, viewport: dict[str, int] | None = None, **kw: Any) -> Lab:
    context = browser.new_context(viewport=viewport or VIEWPORT, **kw)
    lab = Lab(context, url)
    lab.page.goto(url)
    lab.page.get_by_test_id("readout-q").wait_for(state="attached", timeout=90_000)
    return lab


@pytest.mark.parametrize("lang", ["fr", "en"])
def test_no_serious_violation_on_any_part(browser: Any, lab_url: str, lang: str) -> None:
    from playwright.sync_api import expect

    lab = open_page(browser, f"{lab_url}?lang={lang}")
    try:
        # The tab is built in French, then again in the address's language: wait for it.
        lab.page.wait_for_function("(lang) => document.documentElement.lang === lang", arg=lang)
        expect(lab.page).to_have_title(t("a11y_title", lang))
        assert lab.page.locator("main, [role=main]").count() == 1
        # Each slider and its number box are named with the unit, in the tab's language.
        unit = {"fr": "θ1 en degrés", "en": "θ1 in degrees"}[lang]
        expect(lab.thumb("θ1 (°)")).to_have_attribute("aria-label", unit)
        expect(lab.box("θ1 (°)")).to_have_attribute("aria-label", unit)
        heading = lab.page.get_by_role("heading", level=1)
        assert heading.count() == 1
        assert heading.inner_text() == t("a11y_title", lang)
        found: dict[str, list[str]] = {}
        for part in PARTS:
            lab.tab(t(f"part_{part}", lang))
            lab.page.locator(PART_READY[part]).first.wait_for(state="attached")
            button = lab.page.get_by_role("button", name=t(f"part_{part}", lang), exact=True)
            open_everything(lab)
            expect(button).to_have_attribute("aria-pressed", "true")
            found[part] = serious_violations(lab.page)
        assert found == {part: [] for part in PARTS}
        assert not lab.errors, lab.errors
    finally:
        lab.context.close()


def test_no_serious_violation_on_a_phone(browser: Any, lab_url: str, artefacts: Any) -> None:
    lab = open_page(browser, f"{lab_url}?tab=3", PHONE, is_mobile=True, has_touch=True)
    try:
        lab.page.get_by_test_id("question-3a").wait_for(state="attached")
        open_everything(lab)
        lab.page.screenshot(path=str(artefacts / "a11y-phone.png"))
        assert serious_violations(lab.page) == []
    finally:
        lab.context.close()


@pytest.mark.parametrize("lang", ["fr", "en"])
def test_no_serious_violation_on_the_key(browser: Any, lab_url: str, lang: str) -> None:
    context = browser.new_context(viewport=VIEWPORT)
    try:
        page = context.new_page()
        page.goto(f"{lab_url}key?lang={lang}")
        page.wait_for_load_state("load")
        assert page.locator("main").count() == 1
        assert page.get_by_role("heading", level=1).inner_text() == t("a11y_title", lang)
        assert serious_violations(page) == []
    finally:
        context.close()


@pytest.fixture(scope="module")
def classroom_app(chromium_executable: Any) -> Iterator[RunningApp]:
    """``scara-lab --classroom`` (its private instructor link is printed at start)."""
    app = RunningApp(_free_port(), ("--classroom",))
    url = app.wait_ready(90.0)
    if url is None:
        pytest.fail(f"scara-lab --classroom did not start:\n{app.output()}")
    yield app
    assert app.stop() == 0, app.output()


def test_no_serious_violation_in_the_instructor_view(
    browser: Any, classroom_app: RunningApp
) -> None:
    match = re.search(r"/instructor\?token=\S+", classroom_app.output())
    assert match, classroom_app.output()
    link = f"http://127.0.0.1:{classroom_app.port}{match.group(0)}"
    lab = open_page(browser, link)
    try:
        status = lab.page.locator("[data-testid=classroom-status][data-role=instructor]")
        status.wait_for(state="attached")
        open_everything(lab)
        assert serious_violations(lab.page) == []
    finally:
        lab.context.close()


# ---- the keyboard alone -----------------------------------------------------------------------
_FOCUSED = """() => {
  const e = document.activeElement;
  if (!e) return '';
  return (e.getAttribute('aria-label') || e.textContent || '').trim();
}"""


def tab_to(lab: Lab, name: str, limit: int = 120) -> int:
    """Press Tab until the focused element's name is ``name``; how many presses it took."""
    for presses in range(1, limit + 1):
        lab.page.keyboard.press("Tab")
        if lab.page.evaluate(_FOCUSED) == name:
            return presses
    pytest.fail(f"{name!r} not reached with {limit} Tabs")


def test_the_keyboard_alone_moves_a_joint_opens_part_3_and_checks_an_answer(
    browser: Any, lab_url: str, artefacts: Any
) -> None:
    """From page load, with Tab, the arrow keys and Enter (and typing the answer): θ1 by 5°,
    part 3 open, a right answer checked and its verdict read, as text."""
    from playwright.sync_api import expect

    lab = open_page(browser, lab_url)
    page = lab.page
    try:
        page.get_by_test_id("question-1a").wait_for()
        page.wait_for_timeout(800)  # the page script's first passes (names)
        tab_to(lab, "θ1 en degrés")
        for _ in range(10):  # 0.5° a step
            page.keyboard.press("ArrowRight")
        lab.wait_readout("θ1 = 5.0°")
        live = page.get_by_test_id("a11y-live")
        page.wait_for_function(
            "() => document.querySelector('[data-testid=a11y-live]').textContent"
            ".includes('θ1 = 5.0°')"
        )
        assert "Singularité" in live.inner_text()  # θ2 = 0: the status, in words

        tab_to(lab, t("part_3", "fr"))
        page.keyboard.press("Enter")
        page.get_by_test_id("question-3a").wait_for()
        part = page.get_by_role("button", name=t("part_3", "fr"), exact=True)
        expect(part).to_have_attribute("aria-pressed", "true")

        tab_to(lab, "Vérifier ma réponse — 3a")
        page.keyboard.press("Enter")
        page.wait_for_function(
            "() => document.activeElement.getAttribute('aria-expanded') === 'true'"
        )
        # The result: 2T₁, chosen in the list with the arrow keys and Enter.
        tab_to(lab, "Résultat")
        page.keyboard.press("ArrowDown")  # opens the list
        for _ in range(60):
            highlighted = page.evaluate(
                "() => (document.querySelector('[data-combobox-selected]') || {}).textContent"
            )
            if highlighted == "2T₁":
                break
            page.keyboard.press("ArrowDown")
        page.keyboard.press("Enter")
        expect(page.get_by_label("Résultat").first).to_have_value("2T₁")
        tab_to(lab, "Ma formule")
        page.keyboard.type("m1*lG1^2*th1d^2")
        page.keyboard.press("Enter")
        verdict = page.get_by_test_id("check-verdict")
        verdict.wait_for()
        assert verdict.get_attribute("data-verdict") == "right"
        assert verdict.inner_text() == "Juste !"  # text, not only a colour
        page.wait_for_function(  # and said (the live region)
            "() => document.querySelector('[data-testid=a11y-live]').textContent === 'Juste !'"
        )
        page.screenshot(path=str(artefacts / "a11y-keyboard.png"))
        assert not lab.errors, lab.errors
    finally:
        lab.context.close()


def test_with_reduced_motion_a_run_does_not_play_by_itself(browser: Any, lab_url: str) -> None:
    """prefers-reduced-motion: the page says so in its address, and the simulation of E's
    velocity, which otherwise plays as soon as it is run, waits for Play."""
    from playwright.sync_api import expect

    from tests.browser.test_simulation_tab import choose, run

    context = browser.new_context(viewport=VIEWPORT, reduced_motion="reduce")
    lab = Lab(context, lab_url)
    try:
        lab.page.goto(f"{lab_url}?q=0,60,50,0&tab=sim")
        lab.page.get_by_test_id("sim-report").wait_for(state="attached", timeout=90_000)
        lab.wait_readout("θ2 = 60.0°")
        # The server's address comes back, and the page keeps its own setting in it.
        lab.page.wait_for_url(re.compile(r"\?q=0,60,50,0&tab=sim&motion=reduced$"))
        choose(lab, t("sim_scenario", "fr"), t("sim_resolved_rate", "fr"))
        run(lab)
        integration = t("sim_report_rate", "fr", lam="", method="").split(" (")[0]
        report = lab.page.get_by_test_id("sim-report")
        expect(report).to_contain_text(integration, timeout=30_000)
        lab.page.wait_for_timeout(1500)  # it would have played 0.3 s of motion by now
        expect(lab.thumb(t("sim_time", "fr"))).to_have_attribute("aria-valuenow", "0")
        assert "θ1 = 0.0°" in lab.readout()
        assert not lab.errors, lab.errors
    finally:
        context.close()
