"""Shared fixtures: the derivation (cached) and hypothesis strategies over the i600's ranges."""

from __future__ import annotations

import math
import weakref
from typing import Any

import pytest
from hypothesis import settings
from hypothesis import strategies as st

from models.derivation.derive import Derivation, derive
from models.derivation.robot import JOINTS

settings.register_profile("default", deadline=None, max_examples=60)
settings.load_profile("default")


@pytest.fixture(scope="session")
def derivation() -> Derivation:
    return derive()


@pytest.fixture
def sessions_built(monkeypatch: pytest.MonkeyPatch) -> list[weakref.ref[Any]]:
    """A weak reference to every GUI Session (browser tab) built while the test runs."""
    from app.gui import session as session_module

    refs: list[weakref.ref[Any]] = []
    original = session_module.Session.__init__

    def init(self: Any, *args: Any, **kwargs: Any) -> None:
        refs.append(weakref.ref(self))
        original(self, *args, **kwargs)

    monkeypatch.setattr(session_module.Session, "__init__", init)
    return refs


def joint_values() -> st.SearchStrategy[list[float]]:
    """q within the Cobra i600's joint limits."""
    return st.tuples(
        *(st.floats(j.lower, j.upper, allow_nan=False, allow_infinity=False) for j in JOINTS)
    ).map(list)


def joint_speeds(scale: float = 1.0) -> st.SearchStrategy[list[float]]:
    """q̇ within the i600's speed limits (times ``scale``)."""
    return st.tuples(
        *(st.floats(-scale * j.max_speed, scale * j.max_speed, allow_nan=False) for j in JOINTS)
    ).map(list)


def accelerations() -> st.SearchStrategy[list[float]]:
    return st.lists(st.floats(-20.0, 20.0, allow_nan=False), min_size=4, max_size=4)


def away_from_singularity(q: list[float]) -> bool:
    return abs(math.sin(q[1])) > 1e-3
