"""Question 2(b)'s live panel shows the statics dual of the Jacobian: τ = ⁰Jᵀ F_ρ."""

from __future__ import annotations

import math
import re

import numpy as np

from app.html.live import live_html
from app.values.panels import panel_values
from app.values.state import StudentState
from models import evaluate


def _numbers(mathml: str) -> list[float]:
    return [float(x.replace("−", "-")) for x in re.findall(r"<mn>([^<]+)</mn>", mathml)]


def test_the_radial_force_needs_no_torque_at_the_stretched_arm_only() -> None:
    for theta2, zero in ((0.0, True), (math.radians(60), False), (math.pi, True)):
        q = (0.4, theta2, 0.1, 0.3)
        values = panel_values(StudentState(q=q))
        html = live_html("2b", values)
        assert 'data-testid="live-tau-radial"' in html
        shown = _numbers(values["live"]["tau_radial"])
        # The same as ⁰Jᵀ applied to the horizontal unit vector from z0 to E, computed here.
        r = evaluate(q)
        e = np.asarray(r["A04"])[:3, 3]
        u = np.array([e[0], e[1], 0.0]) / math.hypot(e[0], e[1])
        expected = np.asarray(r["J_R0"]).T @ np.array([*u, 0.0, 0.0, 0.0])
        assert np.allclose(shown[-4:], expected, atol=6e-5), (shown, expected)
        assert (np.abs(expected) < 1e-12).all() == zero
