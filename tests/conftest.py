"""Shared fixtures: the derivation (cached) and hypothesis strategies over the i600's ranges."""

from __future__ import annotations

import math

import pytest
from hypothesis import settings
from hypothesis import strategies as st

from models.derivation import Derivation, derive
from models.robot import JOINTS

settings.register_profile("default", deadline=None, max_examples=60)
settings.load_profile("default")


@pytest.fixture(scope="session")
def derivation() -> Derivation:
    return derive()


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
