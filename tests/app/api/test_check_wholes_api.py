"""``POST /api/check`` for matrices and vectors checked whole, sizes and the singular set:
the grid of verdicts, the sentence of a wrong size, JSON arrays, the student's own factors,
and the GUI's rendering of the grid."""

from __future__ import annotations

from collections.abc import Iterator
from typing import Any

import pytest
from fastapi.testclient import TestClient

from app import check
from app.api.main import create_app
from app.gui.check_panel import result_html
from app.server import readiness

A04 = [
    ["c124", "s124", "0", "a1 c1 + a2 c12"],
    ["s124", "-c124", "0", "a1 s1 + a2 s12"],
    ["0", "0", "-1", "d4 - d3"],
    ["0", "0", "0", "1"],
]
A1 = "c1, -s1, 0, a1 c1; s1, c1, 0, a1 s1; 0, 0, 1, 0; 0, 0, 0, 1"
A2_WRONG = "c2, s2, 0, a2 c2; s2, c2, 0, a2 s2; 0, 0, -1, 0; 0, 0, 0, 1"  # (2, 2)
A02_CARRIED = (
    "c12, -sin(th1 - th2), 0, a1 c1 + a2 c12; s12, cos(th1 - th2), 0, a1 s1 + a2 s12;"
    " 0, 0, -1, 0; 0, 0, 0, 1"
)


@pytest.fixture(scope="module")
def client() -> Iterator[TestClient]:
    with TestClient(create_app()) as c:
        assert readiness.current().wait(check.STARTUP_TIMEOUT_S), "not warm"
        assert check.pool().wait_ready(), "the check workers did not start"
        yield c


def post(client: TestClient, **body: Any) -> dict[str, Any]:
    r = client.post("/api/check", json={"lang": "en", **body})
    assert r.status_code == 200, r.text
    return r.json()  # type: ignore[no-any-return]


def test_a_whole_a04_as_a_json_array_with_one_wrong_entry(client: TestClient) -> None:
    rows = [list(r) for r in A04]
    rows[1][3] = "a1 s1 - a2 s12"
    body = post(client, question="1b", quantity="A04", answer=rows)
    assert body["status"] == "checked" and body["verdict"] == "wrong"
    verdicts = [[e["verdict"] for e in row] for row in body["grid"]]
    assert verdicts[1][3] == "wrong" and sum(v == "right" for r in verdicts for v in r) == 15
    cell = body["grid"][1][3]
    assert cell["quantity"] == "A04[1,3]" and cell["hints"][0]["code"] == "sign_terms"
    assert body["hints"][0]["text"] == "Wrong entry: ⁰A₄ (2, 4)."
    html = result_html(body, "en")
    assert html.count('data-testid="check-cell"') == 16
    assert 'data-quantity="A04[1,3]" data-verdict="wrong"' in html


def test_a_whole_as_latex_text_is_right(client: TestClient) -> None:
    latex = r"\begin{pmatrix}" + r" \\ ".join(" & ".join(r) for r in A04) + r"\end{pmatrix}"
    body = post(client, question="1b", quantity="A04", answer=latex)
    assert body["verdict"] == "right" and body["hints"] == []


def test_a_wrong_size_is_a_sentence(client: TestClient) -> None:
    body = post(client, question="1b", quantity="A04", answer="c124, s124, 0; s124, -c124, 0")
    assert body["verdict"] == "wrong" and body["grid"] is None
    assert body["hints"][0]["text"] == "⁰A₄ is 4×4; you gave 2 rows of 3 entries."


@pytest.mark.parametrize(
    ("answer", "sentence"),
    [
        ("c124, s124, 0, a1 c1 + a2 c12", "⁰A₄ is 4×4; you gave 1 row of 4 entries."),
        ("c124; s124", "⁰A₄ is 4×4; you gave 2 rows of 1 entry."),
        ("c124, s124; s124, c124", "⁰A₄ is 4×4; you gave 2 rows of 2 entries."),
    ],
)
def test_the_sizes_sentence_counts_rows_and_entries_in_the_singular_or_plural(
    client: TestClient, answer: str, sentence: str
) -> None:
    body = post(client, question="1b", quantity="A04", answer=answer)
    assert body["verdict"] == "wrong" and body["hints"][0]["text"] == sentence


def test_two_wrong_entries_are_counted_in_the_plural(client: TestClient) -> None:
    rows = [list(r) for r in A04]
    rows[1][3], rows[2][3] = "a1 s1 - a2 s12", "d3 - d4"
    body = post(client, question="1b", quantity="A04", answer=rows, lang="fr")
    assert body["hints"][0]["text"] == "Coefficients faux (2) : ⁰A₄ (2, 4), ⁰A₄ (3, 4)."


@pytest.mark.parametrize("lang", ["fr", "en"])
def test_one_formula_for_a_whole_matrix_is_invalid_with_a_sentence(
    client: TestClient, lang: str
) -> None:
    body = post(client, question="1b", quantity="A04", answer="a1 c1 + a2 c12", lang=lang)
    assert body["status"] == "invalid" and body["verdict"] is None
    assert body["error"]["kind"] == "matrix_expected"
    sentence = body["hints"][0]["text"]
    assert sentence.startswith("⁰A₄ " + ("est une matrice 4×4" if lang == "fr" else "is a 4×4"))
    assert "1 coefficients" not in sentence and "1 entries" not in sentence


def test_the_students_own_factors_make_a_carried_forward_hint(client: TestClient) -> None:
    body = post(
        client,
        question="1b",
        quantity="A02",
        answer=A02_CARRIED,
        own={"A1": A1, "A2": A2_WRONG},
    )
    assert body["verdict"] == "wrong" and body["consistent"] is True
    assert body["hints"][0]["text"] == (
        "Consistent with your ⁰A₁, ¹A₂: it is their product; the error is in ¹A₂ (2, 2)."
    )


def test_a_vector_with_unit_vectors_and_a_condition(client: TestClient) -> None:
    body = post(client, question="2a", quantity="v_E", answer="a1 th1d y1 - a2 (th1d + th2d) y2")
    assert [row[0]["verdict"] for row in body["grid"]] == ["right", "right", "wrong"]
    body = post(client, question="2c", quantity="singular_set", answer="θ2 = 0 [π]")
    assert body["verdict"] == "right"
    body = post(client, question="2c", quantity="singular_set", answer="θ2 = 0")
    assert body["hints"][0]["code"] == "set_missing"
    assert "the folded arm θ2 = π is singular too" in body["hints"][0]["text"]
    body = post(client, question="2b", quantity="J_vec_shape", answer="(2, 4)")
    assert body["verdict"] == "right"


@pytest.mark.parametrize(
    ("body", "loc"),
    [
        ({"question": "1b", "quantity": "A04", "answer": [["a"] * 9]}, ["body", "answer"]),
        ({"question": "1b", "quantity": "A04", "answer": [[1]]}, ["body", "answer"]),
        ({"question": "1b", "quantity": "A04[0,0]", "answer": [["c124"]]}, ["body", "answer"]),
        (
            {"question": "1b", "quantity": "A02", "answer": "0", "own": {"X9": "0"}},
            ["body", "own"],
        ),
    ],
)
def test_bad_whole_requests_are_a_422_naming_the_field(
    client: TestClient, body: dict[str, Any], loc: list[str]
) -> None:
    r = client.post("/api/check", json=body)
    assert r.status_code == 422, r.text
    assert r.json()["detail"][0]["loc"][: len(loc)] == loc
