""" "Run my model" in 3(c): the printed τ typed in its four fields, run, and the energy drift
plotted beside the true model's flat T + V."""

from __future__ import annotations

import re
from typing import Any

from playwright.sync_api import expect

from models.answers.notation_matrix import split_matrix
from tests.browser.conftest import ARTEFACTS, Lab
from tests.browser.test_scene_links import check
from tests.support.run_model import RIGHT_B, printed_b_and_c, printed_tau


def test_run_my_model_on_the_printed_tau_plots_the_drift(lab: Lab) -> None:
    page = lab.page
    lab.tab("3 · Dynamique")
    page.get_by_text("Exécuter mon modèle — 3c", exact=True).click()
    for i, text in enumerate(printed_tau()):
        field = lab.slider_id(f"τ{i + 1}")
        box = page.locator(f"label[for='{field}']").locator("xpath=ancestor::div[2]")
        box.locator("input").first.fill(text)
    page.get_by_role("button", name="Exécuter mon modèle", exact=True).click()
    verdict = page.locator("[data-testid=run-model-verdict]:not([data-verdict=running])")
    verdict.wait_for(timeout=60_000)  # a run is 0.2 s of CPU; the machine may be busy
    assert verdict.get_attribute("data-verdict") == "drifts", verdict.inner_text()
    assert "crée ou détruit de l'énergie" in verdict.inner_text()
    drift = page.get_by_test_id("run-model-drift")
    student = float(drift.get_attribute("data-student") or "nan")
    true = float(drift.get_attribute("data-true") or "nan")
    assert student > 1.0 and true < 1e-6  # J: the printed signs of B12 and C112
    notes = page.get_by_test_id("run-model-note").all_inner_texts()
    assert any("q̇ actuel est nul" in n for n in notes)
    plot = page.locator(".uplot", has_text="T + V (J), mouvement libre, g = 0")
    plot.wait_for()
    assert "votre modèle (J)" in plot.inner_text() and "vrai modèle (J)" in plot.inner_text()
    assert plot.locator("canvas").count() >= 1
    ARTEFACTS.mkdir(exist_ok=True)
    plot.scroll_into_view_if_needed()
    page.screenshot(path=str(ARTEFACTS / "run_model.png"))
    assert not lab.errors


def matrix_field(lab: Lab, name: str) -> Any:
    """The text area of B or C in "run my model", its form "B et C" chosen."""
    page = lab.page
    if not page.get_by_test_id("run-model-help").is_visible():  # the tab may be shared
        page.get_by_text("Exécuter mon modèle — 3c", exact=True).click()
    page.locator(f"[id='{lab.slider_id('Mon modèle')}']").click()
    page.get_by_role("option", name="B et C", exact=True).click()
    page.get_by_test_id("run-model-help-coefficients").wait_for()
    field = lab.slider_id(name)
    box = page.locator(f"label[for='{field}']").locator("xpath=ancestor::div[2]")
    return box.locator("textarea").first


def test_run_my_model_on_the_printed_b_and_c_drifts(lab: Lab) -> None:
    page = lab.page
    lab.tab("3 · Dynamique")
    matrix_field(lab, "B")
    page.get_by_role("button", name="Exécuter mon modèle", exact=True).click()  # B, C empty
    missing = page.locator("[data-testid=run-model-verdict][data-verdict=invalid]")
    assert "Donnez B et C" in missing.inner_text()
    for name, grid in zip("BC", printed_b_and_c(), strict=True):
        matrix_field(lab, name).fill("\n".join(" & ".join(row) for row in grid))
    page.get_by_role("button", name="Exécuter mon modèle", exact=True).click()
    verdict = page.locator("[data-testid=run-model-verdict]:not([data-verdict=running])")
    verdict.wait_for(timeout=60_000)
    assert verdict.get_attribute("data-verdict") == "drifts", verdict.inner_text()
    drift = page.get_by_test_id("run-model-drift")
    assert float(drift.get_attribute("data-student") or "nan") > 1.0  # J
    assert float(drift.get_attribute("data-true") or "nan") < 1e-6
    plot = page.locator(".uplot", has_text="T + V (J), mouvement libre, g = 0")
    plot.wait_for()
    ARTEFACTS.mkdir(exist_ok=True)
    plot.scroll_into_view_if_needed()
    page.screenshot(path=str(ARTEFACTS / "run_model_b_and_c.png"))
    assert not lab.errors


def test_a_checked_entry_of_b_fills_its_place_in_run_my_model(lab: Lab) -> None:
    lab.tab("3 · Dynamique")
    right_b12 = split_matrix(RIGHT_B)[0][1]
    check(lab, "3c", "B₁₂", right_b12)
    textarea = matrix_field(lab, "B")
    expect(textarea).to_have_value(re.compile(re.escape(right_b12)))  # filled by the check
    grid = split_matrix(textarea.input_value())
    assert grid[0][1] == right_b12 and len(grid) == 4 and {len(r) for r in grid} == {4}
    assert not lab.errors
