"""Each parameter's bounds are written once, on models.derivation.robot.Parameter, and everyone
reads them: models.evaluate refuses a value just outside and accepts the bounds themselves, the
API's schema carries the same numbers, and /api/robot lists them."""

from __future__ import annotations

import math

import pytest
from fastapi.testclient import TestClient

from app.api.main import create_app
from app.requests import Params
from models import evaluate
from models.derivation.robot import PARAMETERS

Q0 = [0.1, 0.5, 0.05, 0.2]


def _inside(value: float) -> float:
    """A value a relative 1e-9 inside a bound (towards zero or up from zero)."""
    return value * (1 - 1e-9) if value else 1e-9


@pytest.mark.parametrize("name", list(PARAMETERS))
def test_evaluate_accepts_values_at_and_inside_the_bounds(name: str) -> None:
    spec = PARAMETERS[name]
    lowest = _inside(spec.minimum) if spec.exclusive_minimum else spec.minimum
    for value in (lowest, spec.maximum, spec.default):
        r = evaluate(Q0, params={name: value})
        assert math.isfinite(r["T"]) and math.isfinite(float(r["tau"][0])), (name, value)


@pytest.mark.parametrize("name", list(PARAMETERS))
def test_evaluate_refuses_values_just_outside_the_bounds(name: str) -> None:
    spec = PARAMETERS[name]
    below = spec.minimum if spec.exclusive_minimum else spec.minimum - 1e-3 * abs(spec.maximum)
    above = spec.maximum * (1 + 1e-9)
    for value in (below, above):
        with pytest.raises(ValueError, match=rf"^params\.{name}: "):
            evaluate(Q0, params={name: value})


def test_api_schema_is_built_from_the_parameters() -> None:
    properties = Params.model_json_schema()["properties"]
    assert set(properties) == set(PARAMETERS)
    for name, spec in PARAMETERS.items():
        number = next(s for s in properties[name]["anyOf"] if s.get("type") == "number")
        assert number["maximum"] == spec.maximum
        key = "exclusiveMinimum" if spec.exclusive_minimum else "minimum"
        assert number[key] == spec.minimum, name


def test_api_refuses_what_evaluate_refuses_and_accepts_what_it_accepts() -> None:
    client = TestClient(create_app())
    for name, spec in PARAMETERS.items():
        ok = client.post("/api/panels", json={"q": Q0, "params": {name: spec.maximum}})
        assert ok.status_code == 200, (name, ok.text)
        bad = client.post("/api/panels", json={"q": Q0, "params": {name: spec.maximum * 2}})
        assert bad.status_code == 422
        assert bad.json()["detail"][0]["loc"][-2:] == ["params", name]


def test_robot_route_lists_the_same_bounds() -> None:
    listed = TestClient(create_app()).get("/api/robot").json()["parameters"]
    for item in listed:
        spec = PARAMETERS[item["name"]]
        assert (item["minimum"], item["maximum"]) == (spec.minimum, spec.maximum)
        assert item["exclusive_minimum"] is spec.exclusive_minimum


def test_a_validated_parameter_dict_is_not_mistaken_for_one_with_booleans() -> None:
    evaluate(Q0, params={"g": 1.0, "m3": 1.0})  # cached as validated
    with pytest.raises(ValueError, match=r"params\.g: expected a number, got bool"):
        evaluate(Q0, params={"g": True, "m3": 1.0})


def test_a_cached_parameter_dict_gives_the_same_numbers_as_a_fresh_one() -> None:
    params = {"m3": 4.5, "a1": 0.3}
    first = evaluate(Q0, [1, 2, 0.1, 0], params=params)["tau"]
    again = evaluate(Q0, [1, 2, 0.1, 0], params=dict(params))["tau"]
    other = evaluate(Q0, [1, 2, 0.1, 0], params={"m3": 4.6, "a1": 0.3})["tau"]
    assert first.tolist() == again.tolist()
    assert first.tolist() != other.tolist()
