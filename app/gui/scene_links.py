"""Hints linked to the scene: after a check of ⁰A₄ at q = 0 or of the singular set, buttons
under the verdict set the scene to show what the hint is about.

* ⁰A₄|q=0: "show R4 at q = 0" moves the arm to q = 0 (R4 is drawn there, at E);
* the singular set: "the ellipse at the stretched arm" moves θ2 to 0 (the manipulability
  ellipse of E flattens into a segment: the radial direction is lost), and "the statics
  dual" moves θ2 to 0, opens the Simulation part and runs the statics scenario with a
  radial force at E (τ = Jᵀ F is then zero: the stretched arm holds it with no effort).

A button only moves this tab's scene and controls, as a slider does.
"""

from __future__ import annotations

import contextlib
import math
from typing import TYPE_CHECKING, Any

from app.i18n import table

if TYPE_CHECKING:
    import viser

#: The links shown after a check of each result.
LINKS: dict[str, tuple[str, ...]] = {
    "A04_q0": ("q0",),
    "singular_set": ("ellipse", "statics"),
    "det_J_R2": ("ellipse", "statics"),
    "det_J_R0": ("ellipse", "statics"),
}
#: The radial force of the statics dual (N).
RADIAL_FORCE_N = 20.0


class SceneLinks:
    """The link buttons of one question's "check my answer" (hidden until a check)."""

    def __init__(self, gui: viser.GuiApi, session: Any, lang: str) -> None:
        self.session = session
        w = table("scene_link", lang)
        self.buttons = {
            key: gui.add_button(w[key], visible=False) for key in ("q0", "ellipse", "statics")
        }
        self.buttons["q0"].on_click(lambda _: self.at_zero())
        self.buttons["ellipse"].on_click(lambda _: self.stretched())
        self.buttons["statics"].on_click(lambda _: self.statics_dual())

    def show(self, quantity: str | None) -> None:
        """Show the links of ``quantity`` (those of its whole, for an entry), hide the others."""
        whole = (quantity or "").split("[", 1)[0]
        wanted = LINKS.get(whole, ())
        with contextlib.suppress(Exception):  # the tab may have closed meanwhile
            for key, button in self.buttons.items():
                button.visible = key in wanted

    def at_zero(self) -> None:
        self.session.set_pose((0.0, 0.0, 0.0, 0.0), (0.0, 0.0, 0.0, 0.0))

    def stretched(self) -> None:
        q = self.session.state.q
        self.session.set_pose((q[0], 0.0, q[2], q[3]))

    def statics_dual(self) -> None:
        self.stretched()
        theta1 = float(self.session.state.q[0])
        radial = (RADIAL_FORCE_N * math.cos(theta1), RADIAL_FORCE_N * math.sin(theta1), 0.0)
        self.session.exercise.show("sim")
        self.session.simulation.run_statics(radial)
