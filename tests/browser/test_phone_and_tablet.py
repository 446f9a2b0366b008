"""What a person needs on a phone (390×844, mobile, touch) and a tablet (1024×768), measured.

Real Chromium against ``scara-lab``. One measure (:data:`MEASURE`, run in the page) gives
the figures, printed (``pytest -s``) and asserted:

* the scene: the canvas cut to the screen, less what viser's fixed bottom sheet covers;
* the exercise: open at start (its first question laid out, in no collapsed section), and
  the box it is read in (the nearest scrolling ancestor, cut to the screen);
* each slider: its track's length per unit (px per degree, per mm), and a number field on
  its line;
* each matrix of the open part: its last column inside every box that clips it, or its own
  box scrolls sideways (itself within the screen) and shows the shaded edge that says so.

Screenshots go to ``tests/artefacts`` (``phone-fr.png``, ``phone-en-part-3.png``, …).
"""

from __future__ import annotations

import json
import time
from typing import Any

import pytest

from tests.browser.conftest import Lab
from tests.browser.test_address_and_layouts import PHONE, TABLET, open_at

MEASURE = """() => {
  const vw = window.innerWidth, vh = window.innerHeight;
  const rect = (e) => e.getBoundingClientRect();
  const area = (r) => Math.max(0, r.width) * Math.max(0, r.height);
  const meet = (a, b) => {
    const left = Math.max(a.left, b.left), top = Math.max(a.top, b.top);
    const right = Math.min(a.right, b.right), bottom = Math.min(a.bottom, b.bottom);
    return { left, top, right, bottom, width: right - left, height: bottom - top };
  };
  const screen = { left: 0, top: 0, right: vw, bottom: vh, width: vw, height: vh };
  const canvas = [...document.querySelectorAll("canvas")].map((c) => meet(rect(c), screen))
    .sort((a, b) => area(b) - area(a))[0];
  const covers = [...document.querySelectorAll(".mantine-Paper-root")]
    .filter((e) => getComputedStyle(e).position === "fixed")
    .map((e) => meet(rect(e), canvas)).filter((r) => r.width > 0 && r.height > 0);
  const covered = covers.reduce((s, r) => s + area(r), 0);
  const q = document.querySelector('[data-testid^="question-"]');
  let open = !!q;
  for (let e = q; e && open; e = e.parentElement) {
    const s = getComputedStyle(e);
    if (s.display === "none" || s.visibility === "hidden" || rect(e).height < 1) open = false;
  }
  let reader = q && q.parentElement;
  while (reader && !["auto", "scroll"].includes(getComputedStyle(reader).overflowY)) {
    reader = reader.parentElement;
  }
  const read = reader ? meet(rect(reader), screen) : { width: 0, height: 0 };
  const sliders = [...document.querySelectorAll("label")].map((l) => {
    const root = l.htmlFor && document.getElementById(l.htmlFor);
    const thumb = root && root.querySelector("[role=slider]");
    const track = root && root.querySelector(".mantine-Slider-track");
    if (!thumb || !track || rect(track).width === 0) return null;
    const lo = +thumb.getAttribute("aria-valuemin"), hi = +thumb.getAttribute("aria-valuemax");
    const box = root.parentElement.querySelector(".mantine-NumberInput-input");
    const t = rect(track), b = box ? rect(box) : null;
    const beside = !!b && b.width > 0 && b.left >= t.right &&
      Math.abs((b.top + b.bottom) / 2 - (t.top + t.bottom) / 2) < 20;
    return { label: l.textContent.trim(), track_px: Math.round(t.width),
      px_per_unit: t.width / (hi - lo), number_beside: beside,
      number_px: b ? Math.round(b.width) : 0 };
  }).filter(Boolean);
  const clips = (e) => {
    const out = [];
    for (let a = e.parentElement; a; a = a.parentElement) {
      if (getComputedStyle(a).overflowX !== "visible") out.push(a);
    }
    return out;
  };
  const matrices = [...document.querySelectorAll("math mtable")]
    .filter((m) => !m.parentElement.closest("mtable") && rect(m).width > 0)
    .map((m, i) => {
      const rows = [...m.children].filter((r) => r.tagName.toLowerCase() === "mtr");
      const right = Math.max(...rows.map((r) => rect(r.lastElementChild).right));
      const chain = clips(m);
      const inside = chain.every((a) => right <= rect(a).right + 1) && right <= vw + 1;
      const own = chain[0];
      const s = own ? getComputedStyle(own) : null;
      const scrolls = !!own && ["auto", "scroll"].includes(s.overflowX) &&
        own.scrollWidth > own.clientWidth + 1 && rect(own).right <= vw + 1 &&
        chain.slice(1).every((a) => rect(own).right <= rect(a).right + 1);
      const cue = !!own && own.classList.contains("scara-scrolls") &&
        s.backgroundImage.includes("gradient");
      const named = m.closest("[data-testid]");
      return { matrix: (named ? named.getAttribute("data-testid") : "") + "#" + i,
        columns: Math.max(...rows.map((r) => r.children.length)), inside, scrolls, cue };
    });
  return {
    scene: { canvas: [canvas.left, canvas.top, canvas.width, canvas.height].map(Math.round),
      visible_share_of_screen: (area(canvas) - covered) / (vw * vh),
      covered_share_of_scene: covered / area(canvas) },
    exercise: { open, reading_box: [Math.round(read.width), Math.round(read.height)] },
    sliders, matrices };
}"""

#: The part buttons, by language (content/ui.toml part_1, part_2, part_3).
PARTS = {
    "fr": ("1 · MGD", "2 · MCD", "3 · Dynamique"),
    "en": ("1 · Geometry", "2 · Kinematics", "3 · Dynamics"),
}
#: The joint sliders, whose resolution is what a finger gets.
JOINTS = ("θ1 (°)", "θ2 (°)", "d3 (mm)", "θ4 (°)")


def measure(lab: Lab) -> dict[str, Any]:
    return dict(lab.page.evaluate(MEASURE))


def unreadable(figures: dict[str, Any]) -> list[dict[str, Any]]:
    """The matrices whose last column can be neither seen nor scrolled to with a cue."""
    return [m for m in figures["matrices"] if not (m["inside"] or (m["scrolls"] and m["cue"]))]


def report(name: str, figures: dict[str, Any]) -> None:
    sliders = {s["label"]: (s["track_px"], round(s["px_per_unit"], 2)) for s in figures["sliders"]}
    counts = {
        key: sum(bool(m[key]) for m in figures["matrices"]) for key in ("inside", "scrolls", "cue")
    }
    print(f"\n[{name}] scene {json.dumps(figures['scene'])}")
    print(f"[{name}] exercise {json.dumps(figures['exercise'])}")
    print(f"[{name}] sliders (track px, px per unit) {sliders}")
    print(f"[{name}] matrices {len(figures['matrices'])} {counts}")


def check_parts(lab: Lab, name: str, lang: str, artefacts: Any) -> None:
    """Every matrix of every part is readable; one screenshot per part."""
    page = lab.page
    for n, part in enumerate(PARTS[lang], start=1):
        button = page.get_by_role("button", name=part, exact=True)
        button.scroll_into_view_if_needed()
        button.click()
        page.get_by_test_id(f"question-{n}a").wait_for()
        # A part's formulas arrive and are typeset, and the page's script marks the boxes that
        # scroll, a moment after the part opens: wait for that, not for a fixed time.
        deadline = time.monotonic() + 15
        figures = measure(lab)
        while (not figures["matrices"] or unreadable(figures)) and time.monotonic() < deadline:
            page.wait_for_timeout(500)
            figures = measure(lab)
        report(f"{name} part {n}", figures)
        assert figures["matrices"], part
        assert unreadable(figures) == [], (part, unreadable(figures))
        live = page.locator("[data-testid^='live-']").first
        live.scroll_into_view_if_needed()
        page.screenshot(path=str(artefacts / f"{name}-part-{n}.png"))


#: Each plot's size (px): its box, and uPlot's canvas in it (the axes and curves).
PLOTS = """() => [...document.querySelectorAll('.uplot-container')].map((c) => {
  const canvas = c.querySelector('canvas');
  const r = c.getBoundingClientRect(), k = canvas ? canvas.getBoundingClientRect() : r;
  return { box: [Math.round(r.width), Math.round(r.height)],
    canvas: [Math.round(k.width), Math.round(k.height)] };
})"""


def check_plots(lab: Lab, name: str, artefacts: Any) -> None:
    """The cycle's plots take the sheet's width and are tall enough for several ticks on
    their value axis (in a 20em card they were 230×105 px, and showed a single "0")."""
    page = lab.page
    button = page.get_by_role("button", name="Cycle", exact=True)
    button.scroll_into_view_if_needed()
    button.click()
    page.locator(".uplot-container canvas").first.wait_for()
    plots = page.evaluate(PLOTS)
    print(f"[{name} cycle] plots (box, canvas) {plots}")
    assert plots
    for plot in plots:
        assert plot["canvas"][0] >= 0.85 * PHONE["width"], plot
        assert plot["canvas"][1] >= 120, plot
    page.locator(".uplot-container").first.scroll_into_view_if_needed()
    page.screenshot(path=str(artefacts / f"{name}-cycle.png"))


@pytest.mark.parametrize("lang", ["fr", "en"])
def test_a_phone_shows_the_scene_above_a_sheet_of_controls_and_the_exercise(
    browser: Any, lab_url: str, artefacts: Any, lang: str
) -> None:
    lab = open_at(browser, f"{lab_url}?lang={lang}", PHONE, is_mobile=True, has_touch=True)
    name = f"phone-{lang}"
    try:
        lab.close_notification()
        figures = measure(lab)
        report(name, figures)
        lab.page.screenshot(path=str(artefacts / f"{name}.png"))
        scene = figures["scene"]
        # The scene is the top of the screen, and the sheet covers (almost) none of it.
        assert scene["canvas"][1] == 0 and scene["canvas"][2] == PHONE["width"], scene
        assert scene["visible_share_of_screen"] >= 0.35, scene
        assert scene["covered_share_of_scene"] <= 0.05, scene
        assert figures["exercise"]["open"], figures["exercise"]
        # The sheet is the whole width: the exercise is read across the screen.
        assert figures["exercise"]["reading_box"][0] >= PHONE["width"] - 2, figures["exercise"]
        sliders = {s["label"]: s for s in figures["sliders"]}
        for label in JOINTS:
            assert sliders[label]["number_beside"], sliders[label]
            assert sliders[label]["number_px"] >= 56, sliders[label]  # "−105.5" fits
        # A finger moves θ1 by less than a degree per pixel (it was 0.42 px/°, 2.4°/px).
        assert sliders["θ1 (°)"]["px_per_unit"] >= 1.2, sliders["θ1 (°)"]
        assert sliders["d3 (mm)"]["px_per_unit"] >= 1.2, sliders["d3 (mm)"]
        check_parts(lab, name, lang, artefacts)
        check_plots(lab, name, artefacts)
        assert not lab.errors, lab.errors
    finally:
        lab.context.close()


def test_a_tablet_reads_the_exercise_in_a_full_column(
    browser: Any, lab_url: str, artefacts: Any
) -> None:
    lab = open_at(browser, lab_url, TABLET)
    try:
        lab.close_notification()
        figures = measure(lab)
        report("tablet", figures)
        lab.page.screenshot(path=str(artefacts / "tablet.png"))
        assert figures["scene"]["visible_share_of_screen"] > 0.5, figures["scene"]
        assert figures["exercise"]["open"], figures["exercise"]
        width, height = figures["exercise"]["reading_box"]
        # It was a window of 330×330 px.
        assert width >= 440 and height >= 0.85 * TABLET["height"], figures["exercise"]
        sliders = {s["label"]: s for s in figures["sliders"]}
        assert sliders["θ1 (°)"]["px_per_unit"] >= 1.0, sliders["θ1 (°)"]
        assert all(sliders[label]["number_beside"] for label in JOINTS), sliders
        check_parts(lab, "tablet", "fr", artefacts)
        c = lab.page.get_by_test_id("live-C")
        c.scroll_into_view_if_needed()
        inside = c.evaluate("(e) => e.scrollWidth <= e.clientWidth + 1")
        assert inside, "the live 4×6 C matrix is cut on a tablet"
        assert not lab.errors, lab.errors
    finally:
        lab.context.close()
