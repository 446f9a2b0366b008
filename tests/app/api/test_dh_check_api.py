"""POST /api/check with "quantity": "dh_table" (question 1a): the verdict, the convention, the
free choices, the problems with row and column, the student's frames at q; an unreadable or
hostile table is "invalid" naming the row and the column, never a 500."""

from __future__ import annotations

from collections.abc import Iterator
from typing import Any

import numpy as np
import pytest
from fastapi.testclient import TestClient

from app import check
from app.api.main import create_app
from models.answers.dh_table import figure_frames, printed_cells

PRINTED = printed_cells()


@pytest.fixture(scope="module")
def client() -> Iterator[TestClient]:
    with TestClient(create_app()) as c:
        assert check.pool().wait_ready(), "the check workers did not start"
        yield c


def post(client: TestClient, answer: Any, **extra: Any) -> tuple[int, dict[str, Any]]:
    body = {"question": "1a", "quantity": "dh_table", "answer": answer, "lang": "en", **extra}
    r = client.post("/api/check", json=body)
    return r.status_code, r.json()


def with_cell(row: int, column: int, text: Any) -> list[list[Any]]:
    table = [list(r) for r in PRINTED]
    table[row - 1][column] = text
    return table


def test_the_printed_table_is_right_and_its_frames_are_the_figures(client: TestClient) -> None:
    q = [0.4, -0.7, 0.12, 1.3]
    status, body = post(client, PRINTED, q=q)
    assert status == 200
    assert (body["status"], body["verdict"], body["convention"]) == ("checked", "right", "figure")
    assert (body["choices"], body["problems"], body["hints"]) == ([], [], [])
    assert body["message"] == "Right: your frames are the figure&#x27;s, up to the free choices."
    assert np.allclose(body["frames"], figure_frames(q), atol=1e-12)
    assert body["echo"]["cells"] == PRINTED


def test_frames_default_to_q_zero(client: TestClient) -> None:
    _, body = post(client, PRINTED)
    assert body["q"] == [0.0, 0.0, 0.0, 0.0]
    assert np.allclose(body["frames"], figure_frames([0, 0, 0, 0]), atol=1e-12)


def test_the_nb_variant_names_its_choice(client: TestClient) -> None:
    import sympy as sp

    _, body = post(client, printed_cells(sp.pi / 2))
    assert (body["verdict"], body["convention"]) == ("right", "figure")
    assert [c["code"] for c in body["choices"]] == ["theta3"]
    assert body["choices"][0]["message"].startswith("You chose θ3 = π/2: x3 is x2 turned")


def test_z1_down_is_another_convention_saying_how(client: TestClient) -> None:
    table = with_cell(1, 0, "π")
    table[1][0] = "0"
    _, body = post(client, table)
    assert (body["verdict"], body["convention"]) == ("right", "other")
    assert "your θ2 is the figure&#x27;s −θ2" in body["message"]


def test_alpha2_zero_is_wrong_and_names_row_2(client: TestClient) -> None:
    _, body = post(client, with_cell(2, 0, "0"), lang="fr")
    assert (body["verdict"], body["convention"]) == ("wrong", None)
    assert [(p["row"], p["column"], p["rule"]) for p in body["problems"]] == [
        (2, "alpha", "sense_axis"),
        (4, "d", "origin_E"),
    ]
    assert body["problems"][0]["message"].startswith("Ligne 2, colonne α : z2 pointe vers le haut")
    assert body["hint"] == "rule.sense_axis"


@pytest.mark.parametrize(
    ("answer", "kind", "row", "column"),
    [
        (with_cell(2, 2, "x" * 2000), "too_long", 2, "theta"),
        (with_cell(3, 1, "[[[[[[[[[[1"), "notation", 3, "a"),
        (with_cell(1, 3, "NaN"), "notation", 1, "d"),
        (with_cell(4, 2, "__import__('os').system('id')"), "notation", 4, "theta"),
        (with_cell(2, 0, "[[1, 0], [0, 1]]"), "notation", 2, "alpha"),
        (with_cell(2, 0, [["1", "0"], ["0", "1"]]), "not_text", 2, "alpha"),
        (with_cell(2, 1, 275), "not_text", 2, "a"),
        (with_cell(2, 0, "<script>alert(1)</script>"), "notation", 2, "alpha"),
        ([*PRINTED[:3], ["π", "0", "θ4"]], "row_shape", 4, None),
        (PRINTED[:2], "shape", None, None),
        ("0 a1 θ1 0", "shape", None, None),
        ([PRINTED[0]] * 10_000, "shape", None, None),
    ],
)
def test_an_unreadable_table_is_invalid_naming_row_and_column(
    client: TestClient, answer: Any, kind: str, row: int | None, column: str | None
) -> None:
    status, body = post(client, answer)
    assert status == 200
    assert body["status"] == "invalid"
    assert (body["error"]["kind"], body["error"]["row"], body["error"]["column"]) == (
        kind,
        row,
        column,
    )
    if row is not None:
        assert body["message"].startswith(f"Row {row}")
    assert "<script>" not in str(body)
    # the server is still up and right about the printed table
    assert post(client, PRINTED)[1]["verdict"] == "right"


@pytest.mark.parametrize(
    ("extra", "field"),
    [
        ({"q": [0, 0, 0]}, "q"),
        ({"q": [0, 0, 0, 1e9]}, "q"),
        ({"quantity": "A04[0,0]"}, "quantity"),
        ({"lang": "de"}, "lang"),
    ],
)
def test_a_bad_field_is_a_422_naming_it(
    client: TestClient, extra: dict[str, Any], field: str
) -> None:
    status, body = post(client, PRINTED, **extra)
    assert status == 422
    assert field in str(body["detail"][0]["loc"]) + body["detail"][0]["msg"]


def test_a_table_for_another_question_is_a_422(client: TestClient) -> None:
    r = client.post(
        "/api/check", json={"question": "1b", "quantity": "A04[0,0]", "answer": PRINTED}
    )
    assert r.status_code == 422
    assert r.json()["detail"][0]["loc"][-1] == "answer"


def test_the_quantities_list_1a_and_its_table(client: TestClient) -> None:
    questions = client.get("/api/check/quantities", params={"lang": "en"}).json()["questions"]
    assert questions[0]["id"] == "1a"
    assert [q["id"] for q in questions[0]["quantities"]] == ["dh_table"]
