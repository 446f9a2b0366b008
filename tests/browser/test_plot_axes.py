"""The plots' value axes in a real browser (the Cycle part): read from uPlot's own charts
(viser's ``window.__viserTestpoints.uplots``), each axis's tick labels differ and fit in
the axis, τ4(t) is not on uPlot's 0–100 axis, the plots' cursors move together, and the
part's own time slider moves the arm."""

from __future__ import annotations

import math
from typing import TYPE_CHECKING, Any

from playwright.sync_api import TimeoutError as PlaywrightTimeout

from app.values.motion import cycle_state
from tests.browser.test_app_in_browser import readout_parts

if TYPE_CHECKING:
    from tests.browser.conftest import Lab

_CHARTS = """() => Object.values(window.__viserTestpoints?.uplots ?? {}).map(({chart}) => {
  const axis = chart.axes[1];
  const ctx = document.createElement('canvas').getContext('2d');
  ctx.font = axis.font[0];
  return {
    title: chart.root.querySelector('.u-title')?.textContent ?? '',
    labels: axis._values ?? [],
    widest: Math.max(...(axis._values ?? ['']).map((v) => ctx.measureText(v).width)),
    room: axis._size - axis.ticks.size - axis.gap,
    unit: axis.label ?? '',
    y: [chart.scales.y.min, chart.scales.y.max],
    cursor: chart.cursor.left,
    width: chart.over.clientWidth,
  };
})"""

_VISIBLE_LABEL_FOR = """(text) => {
  const l = [...document.querySelectorAll('label')]
    .find(e => e.textContent.trim() === text && e.offsetParent !== null);
  return l ? l.htmlFor : null;
}"""


_DRAWN = """() => {
  const charts = Object.values(window.__viserTestpoints?.uplots ?? {});
  return charts.length >= 9 && charts.every(({chart}) => (chart.axes[1]._values ?? []).length > 0);
}"""


def charts(lab: Lab) -> list[dict[str, Any]]:
    return list(lab.page.evaluate(_CHARTS))


def test_the_cycle_plots_axes_are_readable(lab: Lab) -> None:
    lab.tab("Cycle")
    # uPlot draws a chart's axes in an animation frame after the chart exists: wait for
    # every chart's first draw (a chart never drawn fails below, with its values).
    try:
        lab.page.wait_for_function(_DRAWN, timeout=30_000)
    except PlaywrightTimeout:
        pass
    shown = charts(lab)
    assert len(shown) == 9, [c["title"] for c in shown]
    for chart in shown:
        labels = chart["labels"]
        assert len(labels) >= 3, chart
        assert len(set(labels)) == len(labels), chart  # not 0, 0, 0, −0
        assert not any(v in ("−0", "-0") for v in labels), chart
        assert chart["widest"] <= chart["room"], chart  # a minus is never clipped
        assert chart["unit"], chart
    tau4 = next(c for c in shown if c["title"] == "τ4(t)")
    assert tau4["y"] != [0, 100]
    assert tau4["unit"] == "mN·m"  # τ4 is zero in the cycle: a small axis in a small unit
    assert tau4["y"][0] < 0 < tau4["y"][1]


def test_the_cycle_plots_share_one_time_cursor(lab: Lab) -> None:
    first = lab.page.locator(".uplot .u-over").first
    first.scroll_into_view_if_needed()
    box = first.bounding_box()
    assert box is not None
    lab.page.mouse.move(box["x"] + box["width"] * 0.5, box["y"] + box["height"] * 0.5)
    lab.page.wait_for_function(
        "() => Object.values(window.__viserTestpoints.uplots)"
        ".every(({chart}) => chart.cursor.left > 0)"
    )
    fractions = [c["cursor"] / c["width"] for c in charts(lab)]
    assert max(fractions) - min(fractions) < 0.02, fractions


def test_the_cycle_parts_time_slider_moves_the_arm(lab: Lab) -> None:
    lab.page.mouse.move(0, 0)
    slider = lab.page.evaluate(_VISIBLE_LABEL_FOR, "t (s)")
    assert slider, "no visible t (s) slider in the Cycle part"
    box = lab.page.locator(f"[id='{slider}'] + div input")
    box.fill("0.5")
    box.press("Enter")
    q, _, _ = cycle_state({}, 0.5)
    pose = tuple(math.degrees(v) if j != 2 else v * 1000 for j, v in enumerate(q))
    lab.wait_readout(*readout_parts(pose))  # type: ignore[arg-type]
    assert not lab.errors, lab.errors
