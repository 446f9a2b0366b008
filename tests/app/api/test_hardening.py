"""The API's answers are hardened: security headers, a CSP on the two pages, only ASCII
numbers in the URDF query, escaped echoes, bounded error lists and early refusals."""

from __future__ import annotations

import json
from collections.abc import Iterator

import pytest
from fastapi.testclient import TestClient

from app.api.headers import KEY_CSP
from app.api.main import create_app
from app.requests import MAX_ERRORS, MAX_KEYS
from app.server.page import attach_viser
from app.server.relay import RelayPolicy

JSON = {"content-type": "application/json"}


@pytest.fixture(scope="module")
def client() -> Iterator[TestClient]:
    api = create_app()
    policy = RelayPolicy(origins=frozenset())
    api.state.relay = policy
    attach_viser(api, 1, policy)  # the page at "/" (no viser behind it: not needed here)
    with TestClient(api) as c:
        yield c


@pytest.mark.parametrize("path", ["/", "/key", "/api/health", "/api/robot", "/openapi.json"])
def test_every_answer_has_the_security_headers(client: TestClient, path: str) -> None:
    r = client.get(path)
    assert r.headers["x-content-type-options"] == "nosniff"
    assert r.headers["x-frame-options"] == "DENY"
    assert r.headers["referrer-policy"] == "no-referrer"


def test_the_key_and_the_page_have_a_content_security_policy(client: TestClient) -> None:
    key = client.get("/key").headers["content-security-policy"]
    assert key == KEY_CSP
    assert "default-src 'none'" in key and "frame-ancestors 'none'" in key
    page = client.get("/").headers["content-security-policy"]
    assert "default-src 'self'" in page and "frame-ancestors 'none'" in page
    assert "object-src 'none'" in page and "base-uri 'none'" in page
    assert "http:" not in page and "https:" not in page and "*" not in page  # no elsewhere
    assert "content-security-policy" not in client.get("/api/health").headers


@pytest.mark.parametrize("text", ["١", "１", "٣.٥", " 3", "3 ", "1_000", "0x10", "infinity", "nan"])
def test_the_urdf_query_reads_only_ascii_numbers(client: TestClient, text: str) -> None:
    r = client.get("/api/robot/urdf", params={"m3": text})
    assert r.status_code == 422, r.text
    assert r.json()["detail"][0]["loc"] == ["query", "m3"]


@pytest.mark.parametrize("text", ["3.5", "+3.5", "3.50", ".35e1", "35e-1", "3.5E0"])
def test_the_urdf_query_reads_plain_numbers(client: TestClient, text: str) -> None:
    r = client.get("/api/robot/urdf", params={"m3": text})
    assert r.status_code == 200, r.text
    assert 'mass value="3.5"' in r.text


def test_errors_escape_what_the_client_sent(client: TestClient) -> None:
    hostile = "<img src=x onerror=alert(1)>"
    r = client.get("/api/robot/urdf", params={hostile: "1"})
    assert r.status_code == 422
    assert "<img" not in r.text and "&lt;img" in r.text
    r = client.post("/api/check", json={"question": "1b", "quantity": "<b>q</b>", "answer": "1"})
    assert r.status_code == 422
    assert "<b>" not in r.text and "&lt;b&gt;" in r.text


def test_an_object_with_too_many_keys_is_refused_before_validation(client: TestClient) -> None:
    body = {"q": [0, 0, 0, 0], **{f"k{k}": 0 for k in range(50_000)}}
    r = client.post("/api/panels", content=json.dumps(body), headers=JSON)
    assert r.status_code == 422
    assert r.json()["detail"] == [
        {
            "loc": ["body"],
            "msg": f"body: an object with 50,001 keys; at most {MAX_KEYS} are read",
            "type": "value_error",
        }
    ]


def test_many_errors_are_the_first_few_and_a_count(client: TestClient) -> None:
    body = {"q": [0, 0, 0, 0], **{f"k{k}": 0 for k in range(MAX_KEYS - 1)}}
    r = client.post("/api/panels", content=json.dumps(body), headers=JSON)
    assert r.status_code == 422
    detail = r.json()["detail"]
    assert len(detail) == MAX_ERRORS + 1
    assert detail[-1] == {
        "loc": ["body"],
        "msg": f"and {MAX_KEYS - 1 - MAX_ERRORS:,} more errors",
        "type": "too_many_errors",
    }
    assert all("input" not in e for e in detail)


def test_a_batch_with_many_errors_is_answered_the_same_way(client: TestClient) -> None:
    r = client.post("/api/panels/batch", content=json.dumps([{"q": [0, 0, 0]}] * 500), headers=JSON)
    assert r.status_code == 422
    detail = r.json()["detail"]
    assert len(detail) == MAX_ERRORS + 1 and detail[0]["loc"] == ["body", 0, "q"]
    assert detail[-1]["msg"] == f"and {500 - MAX_ERRORS:,} more errors"
    # The batch's later states are wrong in the same field of each: the count names the body.
    assert detail[-1]["loc"] == ["body"]


def test_the_count_of_more_errors_names_where_they_are(client: TestClient) -> None:
    """Schemathesis found it (CI, stop 28): 11 errors, and the count's ``loc`` was empty."""
    body = {
        "params": {"0": None, "1": None, "2": None, "00": None, "000": None, "": None},
        "q": [-1001.0, -1001.0, -1001.0, -1001.0],
        "qd": False,
    }
    r = client.post("/api/panels", content=json.dumps(body), headers=JSON)
    assert r.status_code == 422
    detail = r.json()["detail"]
    assert len(detail) == MAX_ERRORS + 1
    assert all(e["loc"] and e["loc"][0] == "body" for e in detail), detail
    assert detail[-1]["type"] == "too_many_errors"
    # One error is counted, and the count is at its place: a field of the body.
    assert detail[-1]["msg"] == "and 1 more error"
    assert len(detail[-1]["loc"]) >= 2, detail[-1]


def test_a_graded_sheet_escapes_the_student_as_each_answer(client: TestClient) -> None:
    sheet = {
        "student": "<i>Zoé</i>",
        "student_id": '"42"',
        "answers": [{"question": "1b", "quantity": "A04[3,3]", "answer": "<1>"}],
    }
    r = client.post("/api/grade", json=sheet)
    assert r.status_code == 200, r.text
    body = r.json()
    assert body["student"] == "&lt;i&gt;Zoé&lt;/i&gt;"
    assert body["student_id"] == "&quot;42&quot;"
    assert body["items"][0]["answer"] == "&lt;1&gt;"
