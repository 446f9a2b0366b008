"""The "Simulation" tab in a real browser: statics at the stretched arm (the radial force
needs no torque), then a free motion played in the scene, checked against POST /api/simulate."""

from __future__ import annotations

import math
from typing import TYPE_CHECKING

from app.i18n import t
from tests.browser.test_app_in_browser import api_post, expect, readout_parts, set_pose

if TYPE_CHECKING:
    from tests.browser.conftest import Lab


def choose(lab: Lab, label: str, option: str) -> None:
    lab.page.locator(f"[id='{lab.slider_id(label)}']").click()
    lab.page.get_by_role("option", name=option, exact=True).click()


def run(lab: Lab) -> None:
    lab.page.get_by_role("button", name="Lancer depuis la pose actuelle").click()


def test_statics_at_the_stretched_arm_explains_the_radial_force(lab: Lab, lab_url: str) -> None:
    set_pose(lab, (30.0, 0.0, 100.0, 0.0))
    lab.tab("Simulation")
    choose(lab, "Scénario", "statique τ = Jᵀ F")
    run(lab)
    report = lab.page.get_by_test_id("sim-report")
    expect(report).to_contain_text("Bras tendu (θ₂ = 0)", timeout=20_000)
    expected = api_post(
        lab_url,
        "/api/simulate",
        {
            "scenario": "statics",
            "q0": [math.radians(30), 0.0, 0.1, 0.0],
            "statics": {"force": [20.0, 0.0, 0.0]},
        },
    )
    shown = "(" + ", ".join(f"{x:+.3f}" for x in expected["tau_F"]) + ")"
    expect(report).to_contain_text(f"τ = Jᵀ F = {shown}")


def test_a_free_motion_is_run_played_and_scrubbed_in_the_scene(lab: Lab) -> None:
    set_pose(lab, (0.0, 60.0, 50.0, 0.0))
    choose(lab, "Scénario", "libre (τ = 0)")
    run(lab)
    report = lab.page.get_by_test_id("sim-report")
    expect(report).to_contain_text("Intégration : DOP853", timeout=30_000)
    # The quill falls from 50 mm to its stop at 210 mm: one impact.
    expect(report).to_contain_text("1 contact(s)")
    lab.set("t simulé (s)", 1.0)  # scrub: the arm in the scene and the readout follow
    lab.wait_readout(*readout_parts((0.0, 60.0, 210.0, 0.0)))
    bars = lab.page.get_by_test_id("sim-bars-3")
    expect(bars).to_contain_text("τ3")
    # The quill rests on its stop: the fifth bar, the stop's reaction, makes the bars add
    # up to τ3 = 0 (G3 = −m3 g, −λ = +m3 g).
    expect(bars).to_contain_text("butée −λ")
    values = {
        name: float(bars.locator(f"[data-term={name}]").get_attribute("data-value") or "nan")
        for name in ("inertial", "centrifugal", "coriolis", "gravity", "stop", "tau")
    }
    assert values["tau"] == 0.0
    assert values["stop"] == -values["gravity"] > 20.0
    assert abs(sum(v for k, v in values.items() if k != "tau") - values["tau"]) < 2e-3
    assert not lab.errors, lab.errors


def test_pd_says_whether_it_compensates_gravity(lab: Lab) -> None:
    set_pose(lab, (0.0, 60.0, 50.0, 0.0))
    choose(lab, "Scénario", "commande du cycle")
    choose(lab, "Commande", t("sim_controller_pd", "fr"))
    run(lab)
    report = lab.page.get_by_test_id("sim-report")
    expect(report).to_contain_text("sans compensation de la pesanteur", timeout=60_000)
    expect(report).to_contain_text("l'erreur de d3 se fixe à -2.48 mm")
    choose(lab, "Commande", t("sim_controller_pd_gravity", "fr"))
    run(lab)
    expect(report).to_contain_text("avec compensation de la pesanteur", timeout=60_000)
    assert not lab.errors, lab.errors
