"""Resolved rate near the singularity: damped least squares, the axes J never blocks, and
reported speeds that are the motion that happens."""

from __future__ import annotations

import math

import numpy as np
import pytest

from models import evaluate
from models.derivation.robot import JOINTS
from models.simulation import scenarios as sc
from models.simulation.resolved_rate import DAMPING_MAX, damped_rates

MAX_SPEED = np.array([j.max_speed for j in JOINTS])


def _e(q: np.ndarray) -> np.ndarray:
    return np.array([np.asarray(evaluate(x.tolist())["A04"])[:3, 3] for x in q])


def _radial(q0: list[float]) -> np.ndarray:
    e = np.asarray(evaluate(q0)["A04"])[:3, 3]
    return np.array([e[0], e[1], 0.0]) / math.hypot(e[0], e[1])


@pytest.fixture(scope="module")
def into_the_singularity() -> dict:
    """E driven radially outwards at 0.2 m/s from θ2 = 0.3 rad, for 2 s."""
    q0 = [0.0, 0.3, 0.1, 0.0]
    v = 0.2 * _radial(q0)
    return sc.resolved_rate(q0, velocity=(v[0], v[1], 0.0, 0.0), duration=2.0, samples=4001)


def test_the_reported_joint_rates_are_the_motion_that_happens(into_the_singularity) -> None:
    out = into_the_singularity
    t, q, qd = out["t"], out["q"], out["qd"]
    central = (q[2:] - q[:-2]) / (t[2:, None] - t[:-2, None])
    # Central differences at 0.5 ms: error ~ dt² q⃛ / 6, q̇ changing over ~0.05 s.
    np.testing.assert_allclose(central, qd[1:-1], atol=2e-3 * np.max(np.abs(qd)) + 1e-9)


def test_the_reported_e_velocity_is_the_velocity_of_e(into_the_singularity) -> None:
    out = into_the_singularity
    t, e = out["t"], _e(out["q"])
    central = (e[2:] - e[:-2]) / (t[2:, None] - t[:-2, None])
    np.testing.assert_allclose(central, out["v_achieved"][1:-1, :3], atol=2e-4)


def test_the_arm_never_freezes_while_a_bar_reads_its_limit(into_the_singularity) -> None:
    out = into_the_singularity
    t, q = out["t"], out["q"]
    actual = np.abs(np.gradient(q, t, axis=0)) / MAX_SPEED
    at_limit = out["speed_ratio"] >= 0.999
    assert np.all(actual[at_limit] >= 0.95)
    assert np.all(out["speed_ratio"] <= 1 + 1e-12)


def test_e_slows_down_radially_and_the_damping_is_reported(into_the_singularity) -> None:
    out = into_the_singularity
    radial = np.einsum("ni,i->n", out["v_achieved"][:, :3], _radial([0.0, 0.3, 0.1, 0.0]))
    assert radial[0] == pytest.approx(0.2, rel=1e-9)  # undamped at first: the command
    assert radial[-1] < 0.01  # near θ2 = 0 it cannot move radially
    assert abs(out["q"][-1, 1]) < math.radians(1)
    assert out["damping"][0] == 0.0 and out["damping"][-1] == pytest.approx(DAMPING_MAX, rel=1e-3)
    assert np.all(np.isfinite(out["qd"]))
    assert out["integration"]["completed"]


@pytest.mark.parametrize(
    ("v", "moves"),
    [((0.0, 0.0, 0.1, 0.0), 2), ((0.0, 0.0, -0.05, 0.0), 2), ((0.0, 0.0, 0.0, 0.5), 3)],
)
def test_at_the_singular_pose_the_axes_j_never_blocks_move(v, moves) -> None:
    out = sc.resolved_rate([0.5, 0.0, 0.1, 0.3], velocity=v, duration=0.2)
    np.testing.assert_allclose(out["v_achieved"], np.tile(v, (len(out["t"]), 1)), atol=1e-12)
    change = out["q"][-1] - out["q"][0]
    assert abs(change[moves]) > 1e-3
    assert np.all(np.delete(np.abs(change), moves) < 1e-12)


def test_damped_least_squares_is_the_exact_inverse_away_from_the_singularity() -> None:
    from models.numeric.validate import param_values

    q, v = [0.2, 1.2, 0.1, 0.3], [0.05, -0.1, 0.02, 0.4]
    qd, lam = damped_rates(q, v, param_values(None))
    jac = np.asarray(evaluate(q)["J_R0"])[[0, 1, 2, 5], :]
    assert lam == 0.0
    np.testing.assert_allclose(jac @ qd, v, atol=1e-12)


def test_a_fast_command_is_scaled_to_the_speed_limits_and_names_the_joint() -> None:
    out = sc.resolved_rate([0.0, 1.5, 0.1, 0.0], velocity=(0.0, 3.0, 0.0, 0.0), duration=0.05)
    assert np.all(out["qd"] <= MAX_SPEED * (1 + 1e-12))
    assert out["scale"][0] < 1 and out["saturating"][0] is not None
    j = [x.name for x in JOINTS].index(out["saturating"][0])
    assert out["speed_ratio"][0, j] == pytest.approx(1.0)
    # Away from the singularity the direction is kept, at the scale.
    np.testing.assert_allclose(out["v_achieved"][0], out["scale"][0] * out["v_command"], atol=1e-9)


def test_resolved_rate_away_from_singularity_follows_the_command() -> None:
    out = sc.resolved_rate([0.0, 1.5, 0.1, 0.0], velocity=(0.0, 0.05, -0.02, 0.1), duration=0.5)
    assert all(s is None for s in out["saturating"])
    np.testing.assert_allclose(
        out["v_achieved"], np.tile(out["v_command"], (len(out["t"]), 1)), atol=1e-9
    )
    e0 = np.asarray(evaluate(out["q"][0].tolist())["A04"])[:3, 3]
    e1 = np.asarray(evaluate(out["q"][-1].tolist())["A04"])[:3, 3]
    np.testing.assert_allclose(e1 - e0, [0.0, 0.025, -0.01], atol=1e-9)


@pytest.mark.parametrize(
    ("q0", "v"),
    [
        ([0.5, 0.05, 0.05, 0.0], (0.2, 0.0, 0.0, 0.0)),
        ([0.0, -0.2, 0.1, 0.0], (-0.1, 0.1, 0.0, 0.3)),
    ],
)
def test_near_the_singularity_the_reported_e_velocity_is_the_real_one(q0, v) -> None:
    """The command's direction is not kept there, and the report says what happens."""
    out = sc.resolved_rate(q0, velocity=v, duration=0.5, samples=1001)
    t, e = out["t"], _e(out["q"])
    central = (e[2:] - e[:-2]) / (t[2:, None] - t[:-2, None])
    np.testing.assert_allclose(central, out["v_achieved"][1:-1, :3], atol=2e-4)
    assert np.any(out["damping"] > 0)
