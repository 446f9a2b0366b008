"""At 1440 × 900 part 3's wide formulas fit their boxes: 2T, H and the derived τ1, τ2, and
the printed 2T, H and τ1, broken over lines by terms (app/html/linebreak.py) rather than
cut at the right. Screenshot: tests/artefacts/scara-lab-wide-formulas.png."""

from __future__ import annotations

from pathlib import Path

from tests.browser.conftest import Lab

#: The math boxes (overflow-x: auto) that held each formula, and the printed results' cards.
DERIVED = ("derived-twice_T-0", "derived-H-0", "derived-tau-0", "derived-tau-1")
PRINTED = ("verdict-3a.2T", "verdict-3a.H", "verdict-3c.tau1")

_OVERFLOW = """(el) => {
  const box = el.closest('[data-testid^="derived-"]') || el.closest('div[style*="border-left"]');
  const blocks = [...box.querySelectorAll('div[style*="overflow-x"]')];
  if (box.matches('div[style*="overflow-x"]')) blocks.push(box);
  return blocks.map(b => b.scrollWidth - b.clientWidth);
}"""


def test_part_3s_wide_formulas_fit_their_boxes(lab: Lab, artefacts: Path) -> None:
    lab.tab("3 · Dynamique")
    for testid in (*DERIVED, *PRINTED):
        element = lab.page.get_by_test_id(testid)
        element.wait_for()
        overflow = element.evaluate(_OVERFLOW)
        assert overflow and max(overflow) <= 1, (testid, overflow)
    lab.page.get_by_test_id("derived-twice_T-0").scroll_into_view_if_needed()
    lab.page.screenshot(path=str(artefacts / "scara-lab-wide-formulas.png"))
