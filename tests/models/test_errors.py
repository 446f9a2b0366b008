"""models.errors.FieldError: a ValueError that carries its field, whole across processes."""

from __future__ import annotations

import pickle

import pytest

from models import evaluate
from models.errors import FieldError


def test_a_field_error_crosses_a_process_boundary_whole():
    err = pickle.loads(pickle.dumps(FieldError("control.bandwidth", "control.bandwidth: > 0")))
    assert (err.field, err.loc, str(err)) == (
        "control.bandwidth",
        ("control", "bandwidth"),
        "control.bandwidth: > 0",
    )


@pytest.mark.parametrize(
    ("kwargs", "field"),
    [
        ({"q": [0.0, float("nan"), 0.0, 0.0]}, "q"),
        ({"q": [0.0] * 4, "params": {"m1": -1.0}}, "params.m1"),
        ({"q": [0.0] * 4, "params": {"zz": 1.0}}, "params"),
    ],
)
def test_the_evaluator_names_the_field_of_a_bad_argument(kwargs, field):
    with pytest.raises(FieldError) as caught:
        evaluate(**kwargs)
    assert caught.value.field == field
    assert str(caught.value).startswith(f"{field}: ")
