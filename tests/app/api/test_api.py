"""The JSON API through FastAPI's TestClient (and once over real HTTP): results, errors, docs."""

from __future__ import annotations

import contextlib
import json
import math
import re
import socket
import threading
import time
from collections.abc import Iterator
from importlib.metadata import version
from typing import Any

import httpx
import numpy as np
import pytest
import uvicorn
from fastapi.testclient import TestClient
from hypothesis import given, settings
from hypothesis import strategies as st

from app.api import routers
from app.api.main import create_app
from app.requests import MAX_BATCH
from app.server import readiness
from app.values.panels import UNITS
from models import evaluate, evaluate_batch
from models.answers.printed_answers import compare_all
from models.derivation.robot import DEFAULT_PARAMS, JOINTS, PARAMETERS
from models.derivation.symbols import C_PAIRS
from models.errors import FieldError
from tests.conftest import accelerations, joint_speeds, joint_values

APP = create_app()
CLIENT = TestClient(APP, raise_server_exceptions=False)
GOOD = {"q": [0.3, -0.8, 0.1, 1.2], "qd": [0.5, 1.0, -0.2, 2.0], "qdd": [1.0, -2.0, 0.5, 0.0]}

#: Every field of models.evaluate, then the two the API adds.
EVALUATE_FIELDS = list(evaluate([0.0, 0.0, 0.0, 0.0]))
RESPONSE_FIELDS = {*EVALUATE_FIELDS, "units", "C_pairs"}


def post(path: str, body: Any) -> httpx.Response:
    return CLIENT.post(path, json=body)


def post_raw(
    path: str, content: bytes | str, content_type: str = "application/json"
) -> httpx.Response:
    return CLIENT.post(path, content=content, headers={"content-type": content_type})


def assert_same_as_evaluate(got: dict[str, Any], expected: Any) -> None:
    """Every field of ``models.evaluate``, unchanged (JSON floats round-trip exactly)."""
    assert set(got) == RESPONSE_FIELDS
    for name in EVALUATE_FIELDS:
        value = expected[name]
        if name == "tau_terms":
            assert set(got[name]) == {"inertial", "centrifugal", "coriolis", "gravity"}
            for term, array in value.items():
                np.testing.assert_allclose(got[name][term], array, rtol=1e-13, atol=1e-13)
        elif name == "singular":
            assert got[name] is bool(value)
        elif name in ("outside_limits", "over_speed_limits"):
            assert got[name] == list(value)
        else:
            np.testing.assert_allclose(got[name], value, rtol=1e-13, atol=1e-13, err_msg=name)
            assert np.shape(got[name]) == np.shape(value), name
    assert got["units"] == UNITS
    assert got["C_pairs"] == [list(p) for p in C_PAIRS]


def assert_mechanics(n: dict[str, Any], qd: list[float], qdd: list[float]) -> None:
    """The identities of questions 2 and 3, recomputed from the returned matrices."""
    H, B, C, G = (np.array(n[k]) for k in ("H", "B", "C", "G"))
    qd_a, qdd_a = np.array(qd), np.array(qdd)
    pairs = np.array([qd_a[i - 1] * qd_a[j - 1] for i, j in n["C_pairs"]])
    terms = {k: np.array(v) for k, v in n["tau_terms"].items()}
    scale = 1.0 + np.abs(H).max() * (1 + np.abs(qdd_a).max() + np.abs(qd_a).max() ** 2)
    tol = {"rtol": 1e-9, "atol": 1e-9 * scale}
    np.testing.assert_allclose(terms["inertial"], H @ qdd_a, **tol)
    np.testing.assert_allclose(terms["centrifugal"], B @ qd_a**2, **tol)
    np.testing.assert_allclose(terms["coriolis"], C @ pairs, **tol)
    np.testing.assert_allclose(terms["gravity"], G, **tol)
    np.testing.assert_allclose(n["tau"], sum(terms.values()), **tol)
    np.testing.assert_allclose(n["power"], np.array(n["tau"]) * qd_a, **tol)
    J = np.array(n["J_R0"])
    np.testing.assert_allclose(n["v_E"], J[:3] @ qd_a, rtol=1e-9, atol=1e-9)
    np.testing.assert_allclose(n["omega_4"], J[3:] @ qd_a, rtol=1e-9, atol=1e-9)
    np.testing.assert_allclose(n["T"], 0.5 * qd_a @ H @ qd_a, **tol)
    np.testing.assert_allclose(n["T"], sum(n["T_bodies"]), **tol)
    np.testing.assert_allclose(H, H.T, atol=1e-12)
    np.testing.assert_allclose(n["A04"], np.linalg.multi_dot(n["A"]), atol=1e-12)


# Results.


def test_panels_returns_the_fields_of_evaluate_unchanged() -> None:
    r = post("/api/panels", GOOD)
    assert r.status_code == 200
    assert r.headers["content-type"] == "application/json"
    assert_same_as_evaluate(r.json(), evaluate(GOOD["q"], GOOD["qd"], GOOD["qdd"]))
    assert_mechanics(r.json(), GOOD["qd"], GOOD["qdd"])


def test_panels_q_zero_by_hand() -> None:
    """Question 1(b) at q = 0 with the defaults a1 = 0.325, a2 = 0.275, d4 = -0.02."""
    r = post("/api/panels", {"q": [0, 0, 0, 0]})  # JSON integers are numbers too
    assert r.status_code == 200
    n = r.json()
    np.testing.assert_allclose(
        n["A04"], [[1, 0, 0, 0.6], [0, -1, 0, 0], [0, 0, -1, -0.02], [0, 0, 0, 1]], atol=1e-12
    )
    assert n["det_J_R2"] == 0.0 and n["singular"] is True
    assert n["v_E"] == [0.0, 0.0, 0.0] and n["T"] == 0.0
    assert n["outside_limits"] == [] and n["over_speed_limits"] == []
    assert n["tau"][2] == pytest.approx(-DEFAULT_PARAMS["m3"] * DEFAULT_PARAMS["g"])


def test_optional_fields_default_to_zero_and_to_the_default_parameters() -> None:
    only_q = post("/api/panels", {"q": GOOD["q"]}).json()
    explicit = post(
        "/api/panels",
        {"q": GOOD["q"], "qd": [0.0] * 4, "qdd": [0.0] * 4, "params": dict(DEFAULT_PARAMS)},
    ).json()
    nulls = post("/api/panels", {"q": GOOD["q"], "qd": None, "qdd": None, "params": {}}).json()
    assert only_q == explicit == nulls


def test_params_override_the_defaults() -> None:
    params = {"a1": 0.4, "a2": 0.2, "d4": -0.05, "m3": 3.0, "g": 0.0}
    body = {**GOOD, "params": params}
    r = post("/api/panels", body)
    assert r.status_code == 200
    n = r.json()
    assert_same_as_evaluate(n, evaluate(GOOD["q"], GOOD["qd"], GOOD["qdd"], params))
    c1, c12 = math.cos(0.3), math.cos(0.3 - 0.8)
    assert n["A04"][0][3] == pytest.approx(0.4 * c1 + 0.2 * c12)
    assert n["A04"][2][3] == pytest.approx(-0.1 - 0.05)  # z_E = d4 - d3
    assert n["G"] == [0.0, 0.0, 0.0, 0.0]  # g = 0
    assert n["H"][2][2] == pytest.approx(3.0)  # H33 = m3


def test_limits_are_listed_not_refused() -> None:
    r = post("/api/panels", {"q": [2.0, math.pi, 0.3, 0.0], "qd": [7.0, 0.0, -1.2, 0.0]})
    assert r.status_code == 200
    assert r.json()["outside_limits"] == ["theta1", "theta2", "d3"]
    assert r.json()["over_speed_limits"] == ["theta1", "d3"]
    assert r.json()["singular"] is True  # θ2 = π


params_strategy = st.fixed_dictionaries(
    {},
    optional={
        name: st.floats(0.5 * p.default, 2.0 * p.default) if p.default > 0 else st.floats(-0.1, 0.0)
        for name, p in PARAMETERS.items()
    },
)


@settings(max_examples=40, deadline=None)
@given(q=joint_values(), qd=joint_speeds(1.2), qdd=accelerations(), params=params_strategy)
def test_panels_equals_evaluate_at_random_states(q, qd, qdd, params) -> None:
    r = post("/api/panels", {"q": q, "qd": qd, "qdd": qdd, "params": params})
    assert r.status_code == 200, r.text
    n = r.json()
    assert_same_as_evaluate(n, evaluate(q, qd, qdd, params))
    assert_mechanics(n, qd, qdd)
    assert n["singular"] is (abs(math.sin(q[1])) <= 1e-9)


state_strategy = st.fixed_dictionaries(
    {"q": joint_values()}, optional={"qd": joint_speeds(), "qdd": accelerations()}
)


@settings(max_examples=15, deadline=None)
@given(states=st.lists(state_strategy, min_size=1, max_size=6))
def test_batch_equals_one_request_each_and_evaluate_batch(states) -> None:
    r = post("/api/panels/batch", states)
    assert r.status_code == 200, r.text
    items = r.json()
    assert len(items) == len(states)
    zeros = [0.0] * 4
    Q = [s["q"] for s in states]
    Qd = [s.get("qd", zeros) for s in states]
    Qdd = [s.get("qdd", zeros) for s in states]
    batch = evaluate_batch(Q, Qd, Qdd)
    for k, (item, state) in enumerate(zip(items, states, strict=True)):
        assert item == post("/api/panels", state).json()
        assert_same_as_evaluate(item, evaluate(Q[k], Qd[k], Qdd[k]))
        for name in ("A04", "J_R0", "H", "C", "tau", "v_E", "T"):
            np.testing.assert_allclose(item[name], batch[name][k], rtol=1e-10, atol=1e-10)


def test_batch_of_exactly_max_batch_is_accepted() -> None:
    r = post("/api/panels/batch", [{"q": [0.1, 0.2, 0.05, 0.3]}] * MAX_BATCH)
    assert r.status_code == 200
    assert r.content.count(b'"C_pairs"') == MAX_BATCH == 10_000  # one per state


def test_batch_beyond_max_batch_is_refused_naming_the_limit() -> None:
    r = post("/api/panels/batch", [{"q": [0.0, 0.0, 0.0, 0.0]}] * (MAX_BATCH + 1))
    assert r.status_code == 422
    (error,) = r.json()["detail"]
    assert error["loc"] == ["body"]
    assert "10000" in error["msg"] and "10001" in error["msg"], error["msg"]


# Bad input: a 422 whose loc and message name the field; never a 500.

NAN_Q = '{"q": [NaN, 0, 0, 0]}'


def with_params(**values: Any) -> dict[str, Any]:
    return {"q": [0, 0, 0, 0], "params": values}


BAD_BODIES: list[tuple[str, Any, list[Any], str]] = [
    # (id, JSON body or raw text/bytes, expected loc, a piece of the message)
    ("q_too_short", {"q": [0, 0, 0]}, ["body", "q"], "at least 4"),
    ("q_too_long", {"q": [0, 0, 0, 0, 0]}, ["body", "q"], "at most 4"),
    ("q_empty", {"q": []}, ["body", "q"], "at least 4"),
    ("qd_too_short", {"q": [0] * 4, "qd": [0, 0]}, ["body", "qd"], "at least 4"),
    ("qdd_too_long", {"q": [0] * 4, "qdd": [0] * 6}, ["body", "qdd"], "at most 4"),
    ("q_nan_literal", NAN_Q, ["body", "q", 0], "finite"),
    ("q_inf_literal", '{"q": [0, Infinity, 0, 0]}', ["body", "q", 1], "finite"),
    (
        "qd_minus_inf_literal",
        '{"q": [0,0,0,0], "qd": [0,0,-Infinity,0]}',
        ["body", "qd", 2],
        "finite",
    ),
    ("q_overflow_to_inf", '{"q": [0, 0, 0, 1e400]}', ["body", "q", 3], "finite"),
    ("q_nan_string", {"q": ["NaN", 0, 0, 0]}, ["body", "q", 0], "valid number"),
    ("q_inf_string", {"q": [0, "inf", 0, 0]}, ["body", "q", 1], "valid number"),
    (
        "qdd_infinity_string",
        {"q": [0] * 4, "qdd": [0, 0, 0, "Infinity"]},
        ["body", "qdd", 3],
        "valid number",
    ),
    ("q_numeric_string", {"q": [0, 0, "0.1", 0]}, ["body", "q", 2], "valid number"),
    ("q_word", {"q": [0, 0, 0, "abc"]}, ["body", "q", 3], "valid number"),
    ("q_boolean", {"q": [True, 0, 0, 0]}, ["body", "q", 0], "valid number"),
    ("q_entry_null", {"q": [0, None, 0, 0]}, ["body", "q", 1], "valid number"),
    ("q_null", {"q": None}, ["body", "q"], "valid list"),
    ("q_string", {"q": "0,0,0,0"}, ["body", "q"], "valid list"),
    ("q_object", {"q": {"theta1": 0}}, ["body", "q"], "valid list"),
    ("q_missing", {"qd": [0] * 4}, ["body", "q"], "Field required"),
    ("q_too_large", {"q": [0, 0, 1e9, 0]}, ["body", "q", 2], "less than or equal to 1000"),
    ("unknown_field", {"q": [0] * 4, "theta3": "0"}, ["body", "theta3"], "Extra inputs"),
    ("unknown_param", with_params(m4=1.0), ["body", "params", "m4"], "Extra"),
    ("params_not_object", {"q": [0] * 4, "params": [1, 2]}, ["body", "params"], "valid dictionary"),
    ("m1_zero", with_params(m1=0), ["body", "params", "m1"], "greater than 0"),
    ("m2_negative", with_params(m2=-8.4), ["body", "params", "m2"], "greater than 0"),
    ("m3_nan", '{"q": [0,0,0,0], "params": {"m3": NaN}}', ["body", "params", "m3"], "finite"),
    ("I4_zero", with_params(I4=0.0), ["body", "params", "I4"], "greater than 0"),
    ("a1_zero", with_params(a1=0), ["body", "params", "a1"], "greater than"),
    ("a2_negative", with_params(a2=-0.275), ["body", "params", "a2"], "greater than"),
    # Positive but so small that a1·a2 underflows to 0: was a ZeroDivisionError, a 500.
    (
        "a1_a2_underflow",
        with_params(a1=1e-200, a2=1e-200),
        ["body", "params", "a1"],
        "greater than or equal to 0.000001",
    ),
    ("lG1_zero", with_params(lG1=0), ["body", "params", "lG1"], "than or equal to 0.000001"),
    ("lG2_negative", with_params(lG2=-1), ["body", "params", "lG2"], "than or equal to 0.000001"),
    ("g_negative", with_params(g=-9.81), ["body", "params", "g"], "greater than or equal to 0"),
    ("mass_string", with_params(m1="16"), ["body", "params", "m1"], "valid number"),
    ("body_array", [0, 0, 0, 0], ["body"], "valid dictionary"),
    ("body_number", 5, ["body"], "valid dictionary"),
    ("body_null", None, ["body"], "Field required"),
    ("not_json", "q = [0, 0, 0, 0]", ["body", 0], "JSON decode error"),
    ("truncated_json", '{"q": [0, 0, 0, 0]', ["body", 18], "JSON decode error"),
    ("empty_body", "", ["body"], "Field required"),
    ("not_utf8", b'{"q": [0, 0, 0, "\xff"]}', ["body"], "not valid JSON ('utf-8' codec"),
    ("nested_too_deeply", "[" * 100_000, ["body"], "not valid JSON (nested too deeply)"),
    ("integer_of_5000_digits", '{"q": [' + "1" * 5000 + ", 0, 0, 0]}", ["body"], "4300 digits"),
]


@pytest.mark.parametrize(
    ("body", "loc", "message"),
    [pytest.param(b, loc, m, id=name) for name, b, loc, m in BAD_BODIES],
)
def test_bad_request_is_a_422_naming_the_field(body: Any, loc: list[Any], message: str) -> None:
    if isinstance(body, str | bytes):
        r = post_raw("/api/panels", body)
    else:
        r = post("/api/panels", body)
    assert r.status_code == 422, r.text
    detail = r.json()["detail"]
    assert detail[0]["loc"] == loc, detail
    assert message in detail[0]["msg"], detail
    assert all(e["loc"][0] == "body" and e["msg"] for e in detail)


@pytest.mark.parametrize(
    ("body", "loc", "message"),
    [
        pytest.param([], ["body"], "at least 1", id="empty"),
        pytest.param({"q": [0] * 4}, ["body"], "valid list", id="object_not_list"),
        pytest.param(
            [{"q": [0] * 4}, {"q": [0] * 4}, {"q": [0, 0, 0]}],
            ["body", 2, "q"],
            "at least 4",
            id="item",
        ),
        pytest.param([with_params(m1=-1)], ["body", 0, "params", "m1"], "greater", id="param"),
        pytest.param('[{"q": [0, 0, 0, NaN]}]', ["body", 0, "q", 3], "finite", id="nan"),
        pytest.param("[{]", ["body", 2], "JSON decode error", id="not_json"),
    ],
)
def test_bad_batch_is_a_422_naming_the_item_and_field(
    body: Any, loc: list[Any], message: str
) -> None:
    r = (
        post_raw("/api/panels/batch", body)
        if isinstance(body, str)
        else post("/api/panels/batch", body)
    )
    assert r.status_code == 422, r.text
    detail = r.json()["detail"]
    assert detail[0]["loc"] == loc, detail
    assert message in detail[0]["msg"], detail


def test_every_error_is_listed_with_its_place() -> None:
    r = post("/api/panels", {"q": [0, "x", 0, 0], "qd": [0], "params": {"m1": 0}})
    assert r.status_code == 422
    locs = [e["loc"] for e in r.json()["detail"]]
    assert locs == [["body", "q", 1], ["body", "qd"], ["body", "params", "m1"]]


def test_a_body_of_another_content_type_is_refused() -> None:
    r = post_raw("/api/panels", json.dumps(GOOD), content_type="text/plain")
    assert r.status_code == 422
    assert r.json()["detail"][0]["loc"] == ["body"]


def test_wrong_method_and_unknown_route() -> None:
    assert CLIENT.get("/api/panels").status_code == 405
    assert CLIENT.delete("/api/panels/batch").status_code == 405
    assert CLIENT.post("/api/robot", json={}).status_code == 405
    r = CLIENT.get("/api/nothing")
    assert r.status_code == 404 and r.json() == {"detail": "Not Found"}


def test_value_error_from_the_model_names_its_field(monkeypatch: pytest.MonkeyPatch) -> None:
    """The handler for a FieldError the model raises (pydantic catches the known cases first):
    the field comes from the error, never from its text; a plain ValueError is the body's."""

    def fails(error: ValueError):
        def numbers(_state: Any) -> Any:
            raise error

        return numbers

    message = "params.m1: must be positive, got 0"
    monkeypatch.setattr(routers.panels, "numbers", fails(FieldError("params.m1", message)))
    r = post("/api/panels", GOOD)
    assert r.status_code == 422
    assert r.json()["detail"] == [
        {
            "loc": ["body", "params", "m1"],
            "msg": "params.m1: must be positive, got 0",
            "type": "value_error",
        }
    ]
    for text in ("no field named here", message):
        monkeypatch.setattr(routers.panels, "numbers", fails(ValueError(text)))
        r = post("/api/panels", GOOD)
        assert r.status_code == 422 and r.json()["detail"][0]["loc"] == ["body"]
        assert r.json()["detail"][0]["msg"] == text


def test_an_internal_error_is_a_json_500_and_the_next_request_is_served(
    monkeypatch: pytest.MonkeyPatch,
) -> None:
    def broken(_state: Any) -> Any:
        raise RuntimeError("boom")

    with monkeypatch.context() as m:
        m.setattr(routers.panels, "numbers", broken)
        r = post("/api/panels", GOOD)
    assert r.status_code == 500
    assert r.json() == {
        "detail": [{"loc": [], "msg": "internal error: RuntimeError", "type": "internal"}]
    }
    assert post("/api/panels", GOOD).status_code == 200


# The other routes.


def test_robot() -> None:
    r = CLIENT.get("/api/robot")
    assert r.status_code == 200
    robot = r.json()
    assert robot["name"] == "Adept (Omron) Cobra i600"
    assert [(row["alpha"], row["a"], row["theta"], row["d"]) for row in robot["dh_table"]] == [
        ("0", "a_{1}", r"\theta_{1}", "0"),
        (r"\pi", "a_{2}", r"\theta_{2}", "0"),
        (r"\pi", "0", "0", "d_{3}"),
        (r"\pi", "0", r"\theta_{4}", "d_{4}"),
    ]
    joints = {j["name"]: j for j in robot["joints"]}
    assert list(joints) == [j.name for j in JOINTS]
    for j in JOINTS:
        assert (joints[j.name]["lower"], joints[j.name]["upper"]) == (j.lower, j.upper)
        assert joints[j.name]["max_speed"] == j.max_speed
    assert (joints["theta1"]["lower_human"], joints["theta1"]["upper_human"]) == (-105.0, 105.0)
    assert (joints["theta2"]["lower_human"], joints["theta2"]["upper_human"]) == (-150.0, 150.0)
    assert (joints["d3"]["upper_human"], joints["d3"]["human_unit"]) == (210.0, "mm")
    assert joints["theta4"]["max_speed_human"] == 1200.0
    params = {p["name"]: p for p in robot["parameters"]}
    assert {k: p["default"] for k, p in params.items()} == DEFAULT_PARAMS
    assert params["a1"]["default"] == 0.325 and params["a1"]["illustrative"] is False
    assert params["m1"]["illustrative"] is True and params["m1"]["unit"] == "kg"


def test_exercise() -> None:
    r = CLIENT.get("/api/exercise")
    assert r.status_code == 200
    body = r.json()
    comparisons = compare_all()
    answers = [a for q in body["questions"] for a in q["answers"]]
    assert [a["id"] for a in answers] == [c.answer.id for c in comparisons]
    assert body["errata"] == [c.answer.id for c in comparisons if not c.matches]
    for a in answers:
        assert a["printed"]["mathml"].startswith("<math") and a["printed"]["latex"]
        assert a["matches"] is (a["difference"] is None)
    assert [q["id"] for q in body["questions"]] == ["1a", "1b", "2a", "2b", "2c", "3a", "3b", "3c"]
    assert body["questions"][0]["dh_table"]["rows"][0]["a"] == "$a_1 = 325$"
    assert {a["id"] for a in answers if a["explanation"]} == set(body["errata"])
    english = CLIENT.get("/api/exercise", params={"lang": "en"}).json()
    assert english["questions"][1]["statement"] != body["questions"][1]["statement"]
    assert [a["id"] for q in english["questions"] for a in q["answers"]] == [
        a["id"] for a in answers
    ]
    assert CLIENT.get("/api/exercise", params={"lang": "de"}).status_code == 422


def test_health_is_ok_once_warm() -> None:
    assert readiness.current().wait(120), "the warm-up did not finish"
    r = CLIENT.get("/api/health")
    assert r.status_code == 200
    assert r.json() == {"status": "ok", "version": version("scara-lab")}


def test_openapi_lists_the_routes() -> None:
    r = CLIENT.get("/openapi.json")
    assert r.status_code == 200
    spec = r.json()
    paths = {path: set(ops) for path, ops in spec["paths"].items()}
    for path, method in [
        ("/api/panels", "post"),
        ("/api/panels/batch", "post"),
        ("/api/robot", "get"),
        ("/api/exercise", "get"),
        ("/api/health", "get"),
    ]:
        assert method in paths.get(path, set()), path
    schemas = spec["components"]["schemas"]
    request = schemas["PanelRequest"]
    assert request["required"] == ["q"] and request["additionalProperties"] is False
    q = request["properties"]["q"]
    assert (q["minItems"], q["maxItems"]) == (4, 4)
    batch = spec["paths"]["/api/panels/batch"]["post"]
    assert "10,000" in batch["description"]
    assert batch["requestBody"]["content"]["application/json"]["schema"]["maxItems"] == MAX_BATCH
    assert set(schemas["PanelResponse"]["properties"]) == RESPONSE_FIELDS


@pytest.mark.parametrize(("page_path", "marker"), [("/docs", "swagger-ui"), ("/redoc", "redoc")])
def test_docs_work_with_no_internet(page_path: str, marker: str) -> None:
    r = CLIENT.get(page_path)
    assert r.status_code == 200 and "text/html" in r.headers["content-type"]
    page = r.text
    assert marker in page.lower()
    assert "cdn" not in page.lower()
    assert not re.search(r"https?://", page), re.findall(r"https?://\S+", page)
    assets = re.findall(r"""(?:src|href)=["']([^"']+)["']""", page)
    assert any(a.endswith(".js") for a in assets), assets
    if page_path == "/docs":
        assert any(a.endswith(".css") for a in assets), assets
    for asset in assets:
        assert asset.startswith("/") and not asset.startswith("//"), asset  # this host
        got = CLIENT.get(asset)
        assert got.status_code == 200 and len(got.content) > 1000, asset
        if asset.endswith(".js"):
            assert "javascript" in got.headers["content-type"]
        if asset.endswith(".css"):
            assert "text/css" in got.headers["content-type"]
    # The page loads the schema from this host too.
    assert "'/openapi.json'" in page or '"/openapi.json"' in page


# Over real HTTP: the server stays up after bad requests.


@contextlib.contextmanager
def live_server() -> Iterator[str]:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        port = s.getsockname()[1]
    server = uvicorn.Server(
        uvicorn.Config(
            create_app(), host="127.0.0.1", port=port, log_level="critical", lifespan="off"
        )
    )
    thread = threading.Thread(target=server.run, daemon=True)
    thread.start()
    deadline = time.monotonic() + 20
    while not server.started:
        assert time.monotonic() < deadline, "uvicorn did not start"
        time.sleep(0.02)
    try:
        yield f"http://127.0.0.1:{port}"
    finally:
        server.should_exit = True
        thread.join(timeout=10)


def test_the_server_stays_up_after_bad_requests() -> None:
    bad = [
        ("/api/panels", b"not json"),
        ("/api/panels", NAN_Q.encode()),
        ("/api/panels", b'{"q": ["NaN", 0, 0, 0]}'),
        ("/api/panels", b"[" * 100_000),
        ("/api/panels", b'{"q": [' + b"9" * 5000 + b", 0, 0, 0]}"),
        ("/api/panels", b'{"q": [0, 0, 0, 0], "params": {"a1": 1e-200, "a2": 1e-200}}'),
        ("/api/panels", b"\xff\xfe\xfa"),
        ("/api/panels/batch", b"[]"),
        ("/api/panels/batch", json.dumps([{"q": [0] * 4}] * (MAX_BATCH + 1)).encode()),
    ]
    assert readiness.current().wait(120), "the warm-up did not finish"
    with live_server() as base, httpx.Client(base_url=base, timeout=30) as http:
        for path, content in bad:
            r = http.post(path, content=content, headers={"content-type": "application/json"})
            assert r.status_code == 422, (content[:40], r.status_code, r.text[:200])
            assert r.json()["detail"][0]["loc"][0] == "body"
        assert http.get("/api/health").json()["status"] == "ok"
        r = http.post("/api/panels", json=GOOD)
        assert r.status_code == 200
        assert_same_as_evaluate(r.json(), evaluate(GOOD["q"], GOOD["qd"], GOOD["qdd"]))


def test_a_body_over_the_size_limit_is_refused_with_413_and_the_server_stays_up():
    from fastapi.testclient import TestClient

    from app.api.limits import MAX_BODY_BYTES
    from app.api.main import create_app

    client = TestClient(create_app())
    big = b'{"q": [0, 0, 0, 0], "pad": "' + b"x" * (MAX_BODY_BYTES + 10) + b'"}'
    r = client.post("/api/panels", content=big, headers={"content-type": "application/json"})
    assert r.status_code == 413
    assert r.json()["detail"][0]["loc"] == ["body"] and "MiB" in r.json()["detail"][0]["msg"]

    def chunks():  # no Content-Length: counted while it streams
        yield b'{"q": [0, 0, 0, 0], "pad": "'
        for _ in range(MAX_BODY_BYTES // 65536 + 2):
            yield b"x" * 65536
        yield b'"}'

    r = client.post("/api/panels", content=chunks(), headers={"content-type": "application/json"})
    assert r.status_code == 413
    assert client.post("/api/panels", json={"q": [0, 0, 0, 0]}).status_code == 200
