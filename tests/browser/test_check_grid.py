""" "Check my answer" with a whole ⁰A₄ typed in one field: the grid marks the wrong entry."""

from __future__ import annotations

from tests.browser.conftest import ARTEFACTS, Lab

#: ⁰A₄ with the sign of entry (3, 4) wrong (d3 − d4 for d4 − d3).
A04_ONE_WRONG = (
    "c124, s124, 0, a1 c1 + a2 c12; s124, -c124, 0, a1 s1 + a2 s12; 0, 0, -1, d3 - d4; 0, 0, 0, 1"
)


def test_a_whole_matrix_with_one_wrong_entry_is_marked_in_the_grid(lab: Lab) -> None:
    page = lab.page
    lab.tab("1 · MGD")
    page.get_by_text("Vérifier ma réponse — 1b", exact=True).click()
    page.locator(f"[id='{lab.slider_id('Résultat')}']").click()
    page.get_by_role("option", name="⁰A₄", exact=True).click()
    formula = lab.slider_id("Ma formule")
    box = page.locator(f"label[for='{formula}']").locator("xpath=ancestor::div[2]")
    box.locator("input").first.fill(A04_ONE_WRONG)
    page.get_by_role("button", name="Vérifier", exact=True).click()
    grid = page.get_by_test_id("check-grid")
    grid.wait_for()
    verdicts = page.evaluate(
        """() => Object.fromEntries([...document.querySelectorAll('[data-testid=check-cell]')]
                 .map(c => [c.dataset.quantity, c.dataset.verdict]))"""
    )
    assert len(verdicts) == 16
    assert {q for q, v in verdicts.items() if v != "right"} == {"A04[2,3]"}
    wrong = page.locator("[data-testid=check-cell][data-quantity='A04[2,3]']")
    assert "Erreur de signe" in wrong.inner_text()
    ARTEFACTS.mkdir(exist_ok=True)
    grid.scroll_into_view_if_needed()
    page.screenshot(path=str(ARTEFACTS / "check_grid.png"))


#: ⁰A₄ entry by entry, with the sign of entry (1, 4) wrong (a1 c1 − a2 c12).
A04_CELLS_ONE_WRONG = [
    ["c124", "s124", "0", "a1 c1 - a2 c12"],
    ["s124", "-c124", "0", "a1 s1 + a2 s12"],
    ["0", "0", "-1", "d4 - d3"],
    ["0", "0", "0", "1"],
]


def test_a_matrix_typed_one_field_per_entry_marks_the_wrong_entry(lab: Lab) -> None:
    page = lab.page
    lab.tab("1 · MGD")
    folder = page.get_by_text("Vérifier ma réponse — 1b", exact=True)
    if not page.get_by_text("Une case par coefficient", exact=True).is_visible():
        folder.click()
    page.locator(f"[id='{lab.slider_id('Résultat')}']").click()
    page.get_by_role("option", name="⁰A₄", exact=True).click()
    page.get_by_text("Une case par coefficient", exact=True).click()
    for i, row in enumerate(A04_CELLS_ONE_WRONG):
        for j, text in enumerate(row):
            field = lab.slider_id(f"({i + 1}, {j + 1})")
            box = page.locator(f"label[for='{field}']").locator("xpath=ancestor::div[2]")
            box.locator("input").first.fill(text)
            # viser 1.1.1's page sends every input's updates through one sender throttled
            # to 50 ms with a single pending slot: a field changed within 50 ms of another
            # replaces the other's pending update, which never reaches the server. A person
            # takes longer than that between two fields; so does this test.
            page.wait_for_timeout(120)
    # The one-field text is left as it was: a filled grid is the answer.
    page.get_by_role("button", name="Vérifier", exact=True).click()
    page.locator(
        "[data-testid=check-cell][data-quantity='A04[0,3]'][data-verdict=wrong]"
    ).wait_for()
    verdicts = page.evaluate(
        """() => Object.fromEntries([...document.querySelectorAll('[data-testid=check-cell]')]
                 .map(c => [c.dataset.quantity, c.dataset.verdict]))"""
    )
    assert len(verdicts) == 16
    assert {q for q, v in verdicts.items() if v != "right"} == {"A04[0,3]"}
    ARTEFACTS.mkdir(exist_ok=True)
    page.get_by_test_id("check-grid").last.scroll_into_view_if_needed()
    page.screenshot(path=str(ARTEFACTS / "check_entry_grid.png"))
