"""The numeric evaluator: equal to the symbolic expressions, batch equal to a loop, bad input."""

from __future__ import annotations

import math
import random

import numpy as np
import pytest
import sympy as sp
from hypothesis import given

from models import evaluate, evaluate_batch
from models.derivation import symbols as s
from models.derivation.robot import DEFAULT_PARAMS, JOINTS
from models.numeric.evaluate import joint_names
from models.numeric.layout import fields
from tests.conftest import accelerations, joint_speeds, joint_values


def _subs(q, qd, qdd, params):
    values = dict(zip(s.q, q, strict=True))
    values |= dict(zip(s.qd, qd, strict=True))
    values |= dict(zip(s.qdd, qdd, strict=True))
    values |= {s.PARAMETERS[k]: v for k, v in params.items()}
    return values


def test_evaluate_equals_the_symbolic_expressions_at_random_points(derivation):
    rng = random.Random(7)
    for _ in range(5):
        q = [rng.uniform(j.lower, j.upper) for j in JOINTS]
        qd = [rng.uniform(-j.max_speed, j.max_speed) for j in JOINTS]
        qdd = [rng.uniform(-10, 10) for _ in JOINTS]
        params = {k: v * rng.uniform(0.5, 2.0) for k, v in DEFAULT_PARAMS.items()}
        result = evaluate(q, qd, qdd, params)
        values = _subs(q, qd, qdd, params)
        for field in fields(derivation):
            symbolic = np.array([float(sp.N(e.subs(values), 30)) for e in field.exprs])
            numeric = field_value(result, field.name)
            assert np.allclose(numeric.ravel(), symbolic, rtol=1e-11, atol=1e-11), field.name


def field_value(result, name):
    if name.startswith("tau_"):
        return np.asarray(result["tau_terms"][name[4:]])
    return np.asarray(result[name])


@given(st_q=joint_values(), st_qd=joint_speeds(), st_qdd=accelerations())
def test_batch_equals_a_loop_of_evaluate(st_q, st_qd, st_qdd):
    rng = np.random.default_rng(abs(hash(tuple(st_q))) % 2**32)
    Q = np.vstack([st_q, rng.uniform(-1, 1, (4, 4))])
    Qd = np.vstack([st_qd, rng.uniform(-1, 1, (4, 4))])
    Qdd = np.vstack([st_qdd, rng.uniform(-1, 1, (4, 4))])
    batch = evaluate_batch(Q, Qd, Qdd)
    for n in range(len(Q)):
        one = evaluate(Q[n], Qd[n], Qdd[n])
        for key in one:
            if key == "tau_terms":
                for t, v in one[key].items():
                    assert np.allclose(batch[key][t][n], v, rtol=1e-14, atol=1e-12)
            elif key in ("outside_limits", "over_speed_limits"):
                assert joint_names(batch[key][n]) == one[key]
            else:
                assert np.allclose(batch[key][n], one[key], rtol=1e-14, atol=1e-15), key


def test_result_carries_the_contract_names():
    r = evaluate([0.1, 0.2, 0.05, 0.3])
    for name in [
        "A04",
        "A",
        "J_R0",
        "J_R2",
        "det_J_R0",
        "det_J_R2",
        "singular",
        "v_E",
        "omega_4",
        "T",
        "T_bodies",
        "H",
        "B",
        "C",
        "G",
        "tau",
        "tau_terms",
        "outside_limits",
    ]:
        assert name in r
    assert r["A"].shape == (4, 4, 4) and r["C"].shape == (4, 6) and r["J_R2"].shape == (6, 4)
    assert set(r["tau_terms"]) == {"inertial", "centrifugal", "coriolis", "gravity"}


def test_values_outside_limits_are_computed_and_flagged():
    r = evaluate([math.radians(120), 0.5, 0.3, 0.0], qd=[0.0, 20.0, 0.0, 0.0])
    assert r["outside_limits"] == ["theta1", "d3"]
    assert r["over_speed_limits"] == ["theta2"]
    assert np.isfinite(r["tau"]).all()


@pytest.mark.parametrize(
    ("kwargs", "field"),
    [
        ({"q": [0, 0, 0]}, "q"),
        ({"q": [0, 0, 0, 0, 0]}, "q"),
        ({"q": [0, float("nan"), 0, 0]}, "q"),
        ({"q": [0, 0, float("inf"), 0]}, "q"),
        ({"q": ["0", 0, 0, 0]}, "q"),
        ({"q": None}, "q"),
        ({"q": [0, 0, 0, 0], "qd": [0, 0, None, 0]}, "qd"),
        ({"q": [0, 0, 0, 0], "qdd": "abcd"}, "qdd"),
        ({"q": [0, 0, 0, 0], "params": {"m1": -1.0}}, "params.m1"),
        ({"q": [0, 0, 0, 0], "params": {"a1": 0.0}}, "params.a1"),
        ({"q": [0, 0, 0, 0], "params": {"lG2": float("nan")}}, "params.lG2"),
        ({"q": [0, 0, 0, 0], "params": {"mass": 1.0}}, "params"),
        ({"q": [0, 0, 0, 0], "params": {"m3": "heavy"}}, "params.m3"),
        ({"q": [True, 0, 0, 0]}, "q"),
    ],
)
def test_bad_input_raises_a_value_error_naming_the_argument(kwargs, field):
    with pytest.raises(ValueError, match=f"^{field.replace('.', '[.]')}"):
        evaluate(**kwargs)


@pytest.mark.parametrize(
    ("args", "field"),
    [
        ((np.zeros((3, 3)),), "Q"),
        ((np.array([[0, 0, np.nan, 0]]),), "Q"),
        ((np.zeros((2, 4)), np.zeros((3, 4))), "Qd"),
        ((np.array([["a", "b", "c", "d"]]),), "Q"),
    ],
)
def test_batch_bad_input_names_the_argument(args, field):
    with pytest.raises(ValueError, match=f"^{field}"):
        evaluate_batch(*args)


def test_negative_d4_is_allowed_and_gravity_can_be_switched_off():
    r = evaluate([0, 0.5, 0.1, 0], params={"d4": -0.05, "g": 0.0})
    assert math.isclose(r["A04"][2, 3], -0.15)
    assert np.allclose(r["G"], 0)


@pytest.mark.parametrize(
    ("params", "message"),
    [
        ({"a1": 1e-200, "a2": 1e-200}, "params.a1: at least"),
        ({"lG2": 1e-9}, "params.lG2: at least"),
        ({"m2": 1e300}, "params.m2: at most"),
        ({"d4": -1e9}, "params.d4: at most"),
        ({"g": 1e5}, "params.g: at most"),
    ],
)
def test_extreme_parameters_are_refused_not_divided_by(params, message):
    with pytest.raises(ValueError, match=f"^{message.replace('.', '[.]')}"):
        evaluate([0.0, 0.0, 0.0, 0.0], params=params)
