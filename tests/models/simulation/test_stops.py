"""Stops only push, at impacts as at rest: the impulse complementarity, checked against a
solution computed here from the evaluator's H, and as a property of the contact model."""

from __future__ import annotations

import itertools

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from models import evaluate
from models.derivation.robot import JOINTS
from models.simulation import contact
from models.simulation import scenarios as sc
from models.simulation.integrators import Options

#: θ4 reaches +360° and is held; θ1 then hits +105° while θ4 rests on its upper stop.
START = ([0.0, 2.0, 0.1, 0.0], [1.0, 4.0, 0.0, 2.0])
NO_GRAVITY = {"g": 0.0}


def _run(duration: float, samples: int = 2) -> dict:
    return sc.free(*START, duration, Options(params=NO_GRAVITY, samples=samples))


@pytest.fixture(scope="module")
def whole() -> dict:
    return sc.free(*START, 2.0, Options(params=NO_GRAVITY, samples=2001))


def test_the_two_contact_impact_releases_theta4_instead_of_pulling_it(whole) -> None:
    contacts = whole["integration"]["contacts"]
    theta1 = next(c for c in contacts if c["joint"] == "theta1" and c["kind"] == "impact")
    assert theta1["t"] == pytest.approx(1.1479, abs=1e-4)
    before = _run(theta1["t"])  # its last sample: just before the impact
    q, qd = np.array(before["q"][-1]), np.array(before["qd"][-1])
    assert q[0] == pytest.approx(JOINTS[0].upper, abs=1e-9) and qd[0] > 0
    assert q[3] == pytest.approx(JOINTS[3].upper, abs=1e-12) and qd[3] == 0.0  # θ4 held
    h = np.asarray(evaluate(q.tolist(), params=NO_GRAVITY)["H"])

    # Both joints stopped: the impulse on θ4 would have to pull at its upper stop.
    both = [0, 3]
    p_both = np.linalg.solve(np.linalg.inv(h)[np.ix_(both, both)], -qd[both])
    assert p_both[1] == pytest.approx(0.00857, abs=5e-5)  # > 0 at an upper stop: a pull

    # θ1 alone stopped: an impulse p e1 with q̇⁺1 = 0; θ4 then leaves its stop.
    m = np.linalg.inv(h)
    p1 = -qd[0] / m[0, 0]
    after = qd + m[:, 0] * p1
    assert p1 < 0  # pushes, at θ1's upper stop
    assert after[3] == pytest.approx(-1.74, abs=0.01)  # away from θ4's upper stop
    lost = 0.5 * qd @ h @ qd - 0.5 * after @ h @ after
    assert lost == pytest.approx(1.6420, abs=5e-5)

    # The app's impact: the same energy, the same impulse, θ4 released at that instant.
    assert theta1["energy_lost"] == pytest.approx(lost, rel=1e-7)
    assert theta1["impulse"] == pytest.approx(p1, rel=1e-7)
    assert any(
        (c["joint"], c["side"], c["kind"]) == ("theta4", "upper", "release")
        and c["t"] == theta1["t"]
        for c in contacts
    )
    just_after = _run(theta1["t"] + 1e-9)
    qd_after = np.array(just_after["qd"][-1])
    np.testing.assert_allclose(qd_after, after, atol=1e-6)
    # The momentum of the joints the impulse does not act on is kept.
    free = [1, 2, 3]
    np.testing.assert_allclose((h @ qd_after)[free], (h @ qd)[free], atol=1e-6)


def test_every_impulse_at_a_stop_pushes(whole) -> None:
    for c in whole["integration"]["contacts"]:
        if c["kind"] == "impact":
            sign = 1.0 if c["side"] == "lower" else -1.0
            assert sign * c["impulse"] > 0, c


def test_the_stops_hold_only_by_pushing(whole) -> None:
    """Where a joint is held its reaction pushes; the terms add up to τ plus the reaction."""
    reaction = np.asarray(whole["tau_stop"])
    q = np.asarray(whole["q"])
    for j, joint in enumerate(JOINTS):
        at_lower = np.isclose(q[:, j], joint.lower, atol=1e-12)
        at_upper = np.isclose(q[:, j], joint.upper, atol=1e-12)
        assert np.all(reaction[at_lower, j] >= -1e-9)
        assert np.all(reaction[at_upper, j] <= 1e-9)
        assert np.all(reaction[~(at_lower | at_upper), j] == 0.0)
    total = sum(np.asarray(whole["tau_terms"][k]) for k in whole["tau_terms"])
    np.testing.assert_allclose(total, np.asarray(whole["tau"]) + reaction, atol=1e-8)


sides = st.sampled_from(["lower", "upper"])


@settings(max_examples=60, deadline=None, derandomize=True)
@given(
    st.lists(st.floats(-1.0, 1.0), min_size=4, max_size=4),
    st.lists(st.floats(-3.0, 3.0), min_size=4, max_size=4),
    st.dictionaries(st.integers(0, 3), sides, min_size=1, max_size=4),
)
def test_the_impact_is_the_one_complementary_solution(unit, qd, stops) -> None:
    """Locked joints: q̇⁺ = 0 and an impulse that pushes; other touching joints leave; the
    joints not touching keep their momentum. No other subset satisfies all of it."""
    q = [
        (j.lower + j.upper) / 2 + u * (j.upper - j.lower) / 2
        for j, u in zip(JOINTS, unit, strict=True)
    ]
    h = np.asarray(evaluate(q)["H"])
    qd = np.array(qd)
    out = contact.impact(h, qd, stops)
    slack = 1e-9
    for j, side in stops.items():
        sign = contact.sign(side)
        if j in out.locked:
            assert out.qd[j] == 0.0 and sign * out.impulse[j] >= -slack
        else:
            assert sign * out.qd[j] >= -slack and out.impulse[j] == 0.0
    np.testing.assert_allclose(h @ (out.qd - qd), out.impulse, atol=1e-9)
    assert out.energy_lost >= -1e-12
    # Unique: every other subset breaks a condition.
    m = np.linalg.inv(h)
    for size in range(len(stops) + 1):
        for subset in itertools.combinations(sorted(stops), size):
            if set(subset) == set(out.locked):
                continue
            cols = list(subset)
            p = np.zeros(4)
            if cols:
                p[cols] = np.linalg.solve(m[np.ix_(cols, cols)], -qd[cols])
            v = qd + m @ p
            ok = all(contact.sign(stops[j]) * p[j] >= -slack for j in cols) and all(
                contact.sign(stops[j]) * v[j] >= -slack for j in stops if j not in cols
            )
            assert not ok or np.allclose(v, out.qd, atol=1e-6)  # a tie within the slack
