"""Schemathesis against the API's own OpenAPI schema: no server error, ever, on ≥ 1,000 requests.

Positive and negative data (schemathesis's coverage and fuzzing phases), every default
check of ``case.call_and_validate`` (``not_a_server_error``, status code, content type and
response schema conformance, negative data rejected, positive data accepted…), plus ours:
every 422 names a place in the body, and a 200 of ``POST /api/panels`` holds the numbers of
``models.evaluate`` at the state that was sent.

Requests made, counted by the ``after_call`` hook and checked after each test by the
autouse fixture ``_counted`` (so each test checks its own requests, whatever the order the
tests run in, alone or together): ``POST /api/panels`` about 200 coverage cases + 600 fuzzed
(about 800 in our runs, at least 700 asserted), ``POST /api/panels/batch`` about 200 coverage
cases + 100 fuzzed (about 310, at least 270: each batch response is ~3 kB per state, so fewer
there), and 10 to 36 for each GET route: about 1,160 in all, the minimums adding up to ≥ 1,000.
"""

from __future__ import annotations

import collections
from collections.abc import Iterator
from typing import Any

import numpy as np
import pytest
import schemathesis
from hypothesis import HealthCheck, settings

from app.api.main import create_app
from app.requests import MAX_BATCH
from app.server import readiness
from models import evaluate

APP = create_app()
#: Health answers as a warm server does (its "starting" 503 is tested in test_readiness.py):
#: a warm-up with nothing to do, done.
_WARM = readiness.WarmUp(steps=())
_WARM.wait()
APP.dependency_overrides[readiness.current] = lambda: _WARM
schema = schemathesis.openapi.from_asgi("/openapi.json", APP)
schema.config.generation.update(
    modes=[schemathesis.GenerationMode.POSITIVE, schemathesis.GenerationMode.NEGATIVE]
)

#: The GET routes of the panels issue (``/api/check…``, another feature, has its own tests).
GET_ROUTES = ("/api/robot", "/api/exercise", "/api/health")

#: HTTP requests made by the running test, by operation label ("POST /api/panels"…) and
#: status code.
REQUESTS: collections.Counter[tuple[str, int]] = collections.Counter()

#: The fewest requests a test must have made to each operation it fuzzed.
MINIMUM_REQUESTS = {
    "POST /api/panels": 700,
    "POST /api/panels/batch": 270,
    "GET /api/robot": 10,
    "GET /api/exercise": 20,
    "GET /api/health": 10,
}
#: Operations whose requests must include both accepted (200) and refused (422) data, 50 each.
BOTH_OUTCOMES = ("POST /api/panels", "POST /api/panels/batch")

#: A positive batch longer than this is cut to this length before it is sent (still a valid
#: batch). The coverage phase sends 9,999- and 10,000-long batches, ~12 s for those two
#: alone (32 MB of JSON each); tests/app/api/test_api.py sends the 10,000-long one once.
LONG_BATCH = 50

FUZZ_SETTINGS = {
    "deadline": None,
    "suppress_health_check": [HealthCheck.too_slow, HealthCheck.filter_too_much],
}


@schema.hook
def after_call(context: Any, case: schemathesis.Case, response: schemathesis.Response) -> None:
    REQUESTS[(case.operation.label, response.status_code)] += 1


def _check_response(case: schemathesis.Case, response: schemathesis.Response) -> None:
    assert response.status_code < 500, response.text[:500]
    if response.status_code == 422:
        detail = response.json()["detail"]
        assert detail, response.text
        for error in detail:
            assert error["loc"] and error["loc"][0] in ("body", "query"), error
            assert error["msg"], error
    if case.operation.label == "POST /api/panels" and response.status_code == 200:
        body = case.body
        got = response.json()
        # A null parameter keeps its default, as an omitted one.
        params = {k: v for k, v in (body.get("params") or {}).items() if v is not None}
        expected = evaluate(body["q"], body.get("qd"), body.get("qdd"), params)
        for name in ("A04", "J_R0", "H", "tau", "v_E", "G"):
            np.testing.assert_allclose(got[name], expected[name], rtol=1e-12, atol=1e-12)
        assert got["singular"] == bool(expected["singular"])
        assert got["outside_limits"] == expected["outside_limits"]


def _run(case: schemathesis.Case) -> None:
    if (
        case.operation.label == "POST /api/panels/batch"
        and case.meta is not None
        and case.meta.generation.mode == schemathesis.GenerationMode.POSITIVE
        and isinstance(case.body, list)
        and LONG_BATCH < len(case.body) <= MAX_BATCH
    ):
        case.body = case.body[:LONG_BATCH]
    response = case.call_and_validate()
    _check_response(case, response)


@schema.include(path="/api/panels", method="POST").parametrize()
@settings(max_examples=600, **FUZZ_SETTINGS)
def test_panels_never_a_server_error(case: schemathesis.Case) -> None:
    _run(case)


@schema.include(path="/api/panels/batch", method="POST").parametrize()
@settings(max_examples=100, **FUZZ_SETTINGS)
def test_panels_batch_never_a_server_error(case: schemathesis.Case) -> None:
    _run(case)


@schema.include(path=list(GET_ROUTES), method="GET").parametrize()
@settings(max_examples=20, **FUZZ_SETTINGS)
def test_get_routes_never_a_server_error(case: schemathesis.Case) -> None:
    _run(case)


@pytest.fixture(autouse=True)
def _counted() -> Iterator[None]:
    """After each test: its requests reached one operation, often enough, with no 5xx."""
    REQUESTS.clear()
    yield
    by_operation: collections.Counter[str] = collections.Counter()
    for (label, _), n in REQUESTS.items():
        by_operation[label] += n
    if not by_operation:  # a test that makes no request (the one below)
        return
    assert len(by_operation) == 1, dict(by_operation)
    ((label, total),) = by_operation.items()
    assert total >= MINIMUM_REQUESTS[label], (label, dict(REQUESTS))
    assert not [key for key in REQUESTS if key[1] >= 500], REQUESTS
    if label in BOTH_OUTCOMES:
        assert REQUESTS[(label, 200)] >= 50, REQUESTS
        assert REQUESTS[(label, 422)] >= 50, REQUESTS


def test_the_fuzzing_makes_at_least_1000_requests_and_covers_every_route() -> None:
    """The per-test minimums checked by ``_counted`` add up to ≥ 1,000 requests, over every
    operation fuzzed here."""
    fuzzed = {"POST /api/panels", "POST /api/panels/batch", *(f"GET {p}" for p in GET_ROUTES)}
    assert set(MINIMUM_REQUESTS) == fuzzed
    assert sum(MINIMUM_REQUESTS.values()) >= 1000
