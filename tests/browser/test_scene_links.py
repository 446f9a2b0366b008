"""Hints linked to the scene: after checking the singular set, a button runs the statics
dual (a radial force at θ2 = 0 needs no effort); after ⁰A₄ at q = 0, a button moves to q = 0."""

from __future__ import annotations

from tests.browser.conftest import ARTEFACTS, Lab

#: The ``for`` of the visible <label> with this text (another question's folder, closed, has
#: the same labels).
_VISIBLE_LABEL_FOR = """(text) => {
  const l = [...document.querySelectorAll('label')]
    .filter(e => e.textContent.trim() === text && e.offsetParent !== null);
  return l.length ? l[l.length - 1].htmlFor : null;
}"""


def visible_label(lab: Lab, text: str) -> str:
    lab.page.wait_for_function(f"() => ({_VISIBLE_LABEL_FOR})({text!r}) !== null")
    return str(lab.page.evaluate(_VISIBLE_LABEL_FOR, text))


def check(lab: Lab, question: str, result: str, text: str) -> None:
    page = lab.page
    page.get_by_text(f"Vérifier ma réponse — {question}", exact=True).click()
    page.locator(f"[id='{visible_label(lab, 'Résultat')}']").click()
    page.get_by_role("option", name=result, exact=True).click()
    formula = visible_label(lab, "Ma formule")
    box = page.locator(f"label[for='{formula}']").locator("xpath=ancestor::div[2]")
    box.locator("input").first.fill(text)
    page.get_by_role("button", name="Vérifier", exact=True).click()
    page.locator("[data-testid=check-verdict][data-verdict=right]").last.wait_for()


def test_the_singular_set_links_the_statics_dual(lab: Lab) -> None:
    page = lab.page
    lab.set("θ1 (°)", 30)
    lab.set("θ2 (°)", 45)
    lab.wait_readout("θ1 = 30.0°", "θ2 = 45.0°")
    lab.tab("2 · MCD")
    check(lab, "2c", "det J = 0", "θ2 = 0 [π]")
    page.get_by_role("button", name="Voir le dual statique", exact=False).click()
    lab.wait_readout("θ1 = 30.0°", "θ2 = 0.0°")
    report = page.get_by_test_id("sim-report")
    page.wait_for_function(
        """() => (document.querySelector('[data-testid=sim-report]')?.textContent || '')
                 .includes('τ = Jᵀ F =')"""
    )
    # A radial force at the stretched arm: no effort on any joint.
    assert "τ = Jᵀ F = (+0.000, +0.000, +0.000, +0.000)" in report.inner_text()
    ARTEFACTS.mkdir(exist_ok=True)
    page.screenshot(path=str(ARTEFACTS / "scene_link_statics.png"))


def test_a04_at_q0_links_r4_drawn_at_q0(lab: Lab) -> None:
    page = lab.page
    lab.set("θ1 (°)", 20)
    lab.wait_readout("θ1 = 20.0°")
    lab.tab("1 · MGD")
    check(lab, "1b", "⁰A₄|q=0", "1, 0, 0, a1 + a2; 0, -1, 0, 0; 0, 0, -1, d4; 0, 0, 0, 1")
    page.get_by_role("button", name="Voir R4 à q = 0 dans la scène", exact=True).click()
    lab.wait_readout("θ1 = 0.0°", "θ2 = 0.0°", "d3 = 0.0 mm", "θ4 = 0.0°")
