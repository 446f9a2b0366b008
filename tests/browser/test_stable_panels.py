"""A slider move changes the live numbers' text, never their panels' size.

Were a live matrix one pixel taller at one pose than at the next (a digit's height, a minus
sign's width), every move would lay the exercise panel out again and move its scrollbar a
frame or two after the new numbers: one more frame drawn in software WebGL before the move
is over (``benchmarks/bench_browser.py`` names the last change of a move). So at
poses whose numbers differ in every digit and sign, each live block of parts 1 to 3 must
have the same box, and the exercise panel the same scroll height.
"""

from __future__ import annotations

from typing import TYPE_CHECKING, Any

if TYPE_CHECKING:
    from tests.browser.conftest import Lab

JOINT_LABELS = ("θ1 (°)", "θ2 (°)", "d3 (mm)", "θ4 (°)")
SPEED_LABELS = ("θ̇1 (°/s)", "θ̇2 (°/s)", "ḋ3 (mm/s)", "θ̇4 (°/s)")
PARTS_FR = ("1 · MGD", "2 · MCD", "3 · Dynamique")
#: (θ1 °, θ2 °, d3 mm, θ4 °) and (θ̇1 °/s, θ̇2 °/s, ḋ3 mm/s, θ̇4 °/s): zeros, then numbers of
#: either sign and of other digits.
POSES = (
    ((0.0, 0.0, 0.0, 0.0), (0.0, 0.0, 0.0, 0.0)),
    ((33.5, -47.0, 120.0, -95.0), (50.0, -120.0, 300.0, 200.0)),
    ((-101.5, 118.0, 205.0, 170.0), (-300.0, 600.0, -900.0, -1000.0)),
)

#: The box of every live block in the open part, and the scroll height of its panel, once
#: the browser has laid the new numbers out (two animation frames after they arrived).
_BOXES = """async () => {
  await new Promise((r) => requestAnimationFrame(() => requestAnimationFrame(r)));
  const blocks = [...document.querySelectorAll('[data-testid^="live-"]')]
    .filter((el) => el.offsetParent !== null);
  const boxes = {};
  for (const el of blocks) {
    const r = el.getBoundingClientRect();
    boxes[el.getAttribute('data-testid')] = [r.width, r.height];
  }
  let panel = blocks.length ? blocks[0] : null;
  while (panel && !(panel.className || '').toString().includes('ScrollArea-viewport')) {
    panel = panel.parentElement;
  }
  return {boxes, scroll: panel ? [panel.scrollWidth, panel.scrollHeight] : null};
}"""


def _readout(pose: tuple[float, ...]) -> list[str]:
    t1, t2, d3, t4 = pose
    return [f"θ1 = {t1:.1f}°", f"θ2 = {t2:.1f}°", f"d3 = {d3:.1f} mm", f"θ4 = {t4:.1f}°"]


def _go(lab: Lab, q: tuple[float, ...], qd: tuple[float, ...]) -> None:
    """Type the speeds, then the joints, and wait until the readout shows the pose (the
    live panels come in the same batch of messages)."""
    for label, value in zip(SPEED_LABELS, qd, strict=True):
        lab.set(label, value)
    for label, value in zip(JOINT_LABELS, q, strict=True):
        lab.set(label, value)
    lab.wait_readout(*_readout(q))


def test_live_numbers_keep_their_box_across_poses(lab: Lab) -> None:
    for part in PARTS_FR:
        lab.tab(part)
        seen: list[dict[str, Any]] = []
        shown: list[list[str]] = []
        for q, qd in POSES:
            _go(lab, q, qd)
            lab.page.wait_for_timeout(300)  # the last of the typed values' messages
            seen.append(lab.page.evaluate(_BOXES))
            first = sorted(seen[-1]["boxes"])[0]
            shown.append(lab.numbers(first))
        # The poses did change the numbers (else this would prove nothing)...
        assert len({tuple(s) for s in shown}) == len(POSES), (part, shown)
        assert seen[0]["boxes"], f"no live block shown in {part}"
        # ... and not one box, nor the panel's scroll size, by as much as a tenth of a pixel.
        for other in seen[1:]:
            assert other["boxes"].keys() == seen[0]["boxes"].keys(), part
            for testid, (width, height) in seen[0]["boxes"].items():
                w, h = other["boxes"][testid]
                assert abs(w - width) < 0.1 and abs(h - height) < 0.1, (
                    part,
                    testid,
                    (width, height),
                    (w, h),
                )
            assert other["scroll"] == seen[0]["scroll"], (part, seen[0]["scroll"], other["scroll"])
