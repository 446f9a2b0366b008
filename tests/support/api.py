"""The JSON API in-process, warm (the derivation done, the check workers started)."""

from __future__ import annotations

from collections.abc import Iterator
from contextlib import contextmanager

from fastapi.testclient import TestClient

from app import check
from app.api.main import create_app
from app.server import readiness


@contextmanager
def warm_api() -> Iterator[TestClient]:
    """A test client of a new API application, once it answers as warm."""
    with TestClient(create_app()) as client:
        assert readiness.current().wait(check.STARTUP_TIMEOUT_S), "not warm"
        assert check.pool().wait_ready(), "the check workers did not start"
        yield client
