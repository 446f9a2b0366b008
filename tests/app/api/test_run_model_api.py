"""``POST /api/check/run-model``: the printed τ drifts, a right τ conserves T + V, a τ that
cannot make a model is named, a bad body is a 422 naming its field."""

from __future__ import annotations

import html
from collections.abc import Iterator
from typing import Any

import pytest
from fastapi.testclient import TestClient

from models.answers.student_model import DEFAULT_QD
from tests.support.api import warm_api
from tests.support.run_model import RIGHT, RIGHT_B, RIGHT_C, printed_b_and_c, printed_tau


@pytest.fixture(scope="module")
def client() -> Iterator[TestClient]:
    with warm_api() as c:
        yield c


def post(client: TestClient, **body: Any) -> dict[str, Any]:
    r = client.post("/api/check/run-model", json={"lang": "en", **body})
    assert r.status_code == 200, r.text
    return r.json()  # type: ignore[no-any-return]


def test_the_printed_tau_drifts_beside_the_conserving_true_model(client: TestClient) -> None:
    body = post(client, tau=printed_tau(), q=[0.0, 0.0, 0.1, 0.0])
    assert body["status"] == "ran" and body["conserves"] is False
    assert body["qd0"] == list(DEFAULT_QD) and body["default_qd"] is True
    assert body["held"] == [2]
    codes = [n["code"] for n in body["notes"]]
    assert codes == ["default_qd", "held", "theta3"]
    e_student, e_true = body["energy"]["student"], body["energy"]["true"]
    assert len(body["t"]) == len(e_student) == len(e_true) == 201
    assert body["t"][-1] == pytest.approx(2.0)
    start = e_true[0]
    assert max(abs(e - start) for e in e_true) < 1e-7 * start
    assert max(abs(e - start) for e in e_student) > 0.1 * start
    assert body["drift"]["relative"] > 0.1
    assert "creates or destroys energy" in body["message"]


def test_a_right_tau_conserves_energy_from_a_given_velocity(client: TestClient) -> None:
    body = post(client, tau=RIGHT, q=[0.3, 1.0, 0.1, 0.2], qd=[0.5, -1.0, 0.0, 2.0], lang="fr")
    assert body["status"] == "ran" and body["conserves"] is True
    assert body["default_qd"] is False and body["notes"] == []
    assert body["drift"]["relative"] < 1e-6
    assert "conserve l'énergie" in html.unescape(body["message"])  # escaped: for a page


def test_a_tau_that_cannot_be_read_is_named_and_escaped(client: TestClient) -> None:
    body = post(client, tau=["0", "<b>", "0", "0"])
    assert body["status"] == "invalid" and body["energy"] is None
    assert body["error"]["field"] == "tau.1" and body["error"]["kind"] == "unreadable"
    assert body["message"].startswith("τ2: ") and "<b>" not in body["message"]
    body = post(client, tau=["th1dd^2", "0", "0", "0"])
    assert body["error"] == {
        "kind": "not_affine",
        "field": "tau.0",
        "message": body["error"]["message"],
    }


@pytest.mark.parametrize(
    ("body", "field"),
    [
        ({"tau": ["0", "0", "0"]}, ["body", "tau"]),
        ({"tau": ["0", "0", "0", 1]}, ["body", "tau", 3]),
        ({"tau": ["0"] * 4, "q": [0, 0, "x", 0]}, ["body", "q", 2]),
        ({"tau": ["0"] * 4, "qd": [0, 0, 0, 1e300]}, ["body", "qd", 3]),
        ({"tau": ["x" * 2001, "0", "0", "0"]}, ["body", "tau", 0]),
        ({"tau": ["0"] * 4, "extra": 1}, ["body", "extra"]),
    ],
)
def test_a_bad_body_is_a_422_naming_the_field(
    client: TestClient, body: dict[str, Any], field: list[Any]
) -> None:
    r = client.post("/api/check/run-model", json=body)
    assert r.status_code == 422, r.text
    assert r.json()["detail"][0]["loc"] == field


def test_the_printed_b_and_c_drift_and_the_right_ones_conserve(client: TestClient) -> None:
    b, c = printed_b_and_c()
    body = post(client, B=b, C=c, q=[0.0, 0.0, 0.1, 0.0])
    assert body["status"] == "ran" and body["conserves"] is False
    assert body["held"] == [] and [n["code"] for n in body["notes"]] == ["default_qd"]
    start = body["energy"]["true"][0]
    assert max(abs(e - start) for e in body["energy"]["true"]) < 1e-7 * start
    assert body["drift"]["relative"] > 0.1
    right = post(client, B=RIGHT_B, C=RIGHT_C, q=[0.3, 1.0, 0.1, 0.2], qd=[0.5, -1.0, 0.0, 2.0])
    assert right["status"] == "ran" and right["conserves"] is True
    assert right["drift"]["relative"] < 1e-6
    assert set(right) == set(body)  # the same answer as a run of τ


def test_b_or_c_of_the_wrong_size_or_unreadable_is_named(client: TestClient) -> None:
    body = post(client, B="0 & 0; 0 & 0", C=RIGHT_C)
    assert body["status"] == "invalid" and body["energy"] is None
    assert body["error"]["kind"] == "wrong_shape" and body["error"]["field"] == "B"
    assert body["error"]["message"].startswith("B is 4×4")
    assert "you gave 2 rows of 2 entries" in body["error"]["message"]
    c = [["0"] * 6 for _ in range(4)]
    c[1][3] = "<b>"
    body = post(client, B=RIGHT_B, C=c)
    assert body["error"]["kind"] == "unreadable" and body["error"]["field"] == "C.1.3"
    assert "<b>" not in body["message"]
    body = post(client, B=RIGHT_B, C=RIGHT_C, H="1 & 0; 0 & 1", lang="fr")
    assert body["error"]["kind"] == "wrong_shape" and body["error"]["field"] == "H"
    assert body["error"]["message"].startswith("H est 4×4")


def test_an_empty_h_is_the_true_one(client: TestClient) -> None:
    body = post(client, B=RIGHT_B, C=RIGHT_C, H="", q=[0.3, 1.0, 0.1, 0.2])
    assert body["status"] == "ran" and body["conserves"] is True


@pytest.mark.parametrize(
    ("body", "field"),
    [
        ({"tau": ["0"] * 4, "B": RIGHT_B, "C": RIGHT_C}, ["body", "tau"]),
        ({}, ["body", "tau"]),
        ({"B": RIGHT_B}, ["body", "C"]),
        ({"C": RIGHT_C}, ["body", "B"]),
        ({"tau": ["0"] * 4, "H": "1"}, ["body", "tau"]),
        ({"B": RIGHT_B, "C": [["0"] * 9]}, ["body", "C"]),  # 9 columns: more than a grid holds
    ],
)
def test_not_exactly_one_form_is_a_422_naming_the_field(
    client: TestClient, body: dict[str, Any], field: list[Any]
) -> None:
    r = client.post("/api/check/run-model", json=body)
    assert r.status_code == 422, r.text
    detail = r.json()["detail"][0]
    assert detail["loc"][:2] == field and detail["msg"]
