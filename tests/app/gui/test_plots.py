"""The value axes of the plots: a range around the data with a minimum span, a unit scaled
to the signal, ticks whose labels all differ and never read "−0", an axis wide enough for
its longest label."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

from app.gui.plots import (
    CHAR_PX,
    MINUS,
    RELATIVE_MIN_SPAN,
    axis_width,
    number,
    scaled_units,
    ticks,
    unit_of,
    value_range,
)


def test_a_zero_signal_gets_an_axis_of_the_minimum_span_about_zero() -> None:
    """τ4 of the cycle is 0 throughout: not uPlot's 0–100, but ±min_span/2."""
    assert value_range([np.zeros(50)], 0.01) == pytest.approx((-0.005, 0.005))


def test_a_constant_signal_is_centred_on_a_span_relative_to_its_size() -> None:
    lo, hi = value_range([np.full(10, 0.0894)], 1e-4)
    assert (lo + hi) / 2 == pytest.approx(0.0894)
    assert hi - lo == pytest.approx(RELATIVE_MIN_SPAN * 0.0894)


def test_a_signal_wider_than_the_minimum_keeps_its_own_range() -> None:
    assert value_range([np.array([-3.0, 1.0]), np.array([2.0, np.nan])], 0.01) == (-3.0, 2.0)


def test_a_small_torque_is_shown_in_millinewton_metres() -> None:
    scales, (lo, hi) = scaled_units(["N·m", "N·m"], [np.zeros(5), np.full(5, 0.002)], 0.01)
    assert [u for _, u in scales] == ["mN·m", "mN·m"]
    assert lo < 0.0 and hi > 2.0


def test_a_small_control_error_is_shown_in_milliradians_and_micrometres() -> None:
    e_theta = np.array([0.0, 2e-4])  # °
    e_d3 = np.array([0.0, -3e-4])  # mm
    scales, (lo, hi) = scaled_units(["°", "mm"], [e_theta, e_d3], 1e-4)
    assert scales == [(pytest.approx(math.pi / 180 * 1e3), "mrad"), (1e3, "µm")]
    assert lo <= -0.3 and hi >= 2e-4 * math.pi / 180 * 1e3


def test_a_large_signal_keeps_its_unit() -> None:
    scales, _ = scaled_units(["°", "mm"], [np.array([0.0, 150.0]), np.array([0.0, 210.0])], 0.01)
    assert [u for _, u in scales] == ["°", "mm"]


def test_unit_of_reads_the_bracketed_unit_at_the_end() -> None:
    assert unit_of("τ1 (N·m)") == "N·m"
    assert unit_of("θ̇1 (°/s)") == "°/s"
    assert unit_of("H q̈") is None


def test_number_never_writes_minus_zero_and_uses_a_true_minus() -> None:
    assert number(-0.0001, 3) == "0.000"
    assert number(-1000.0, 0) == f"{MINUS}1000"


@given(
    st.floats(-1e4, 1e4, allow_nan=False),
    st.floats(1e-6, 1e4, allow_nan=False),
)
def test_tick_labels_all_differ_and_cover_the_range(lo: float, span: float) -> None:
    """The defect was 0, 0, 0, −0 on an axis of a small signal: every label must differ,
    none is "−0…", and the ticks bracket the data."""
    hi = lo + span
    (top_lo, top_hi), splits, labels = ticks(lo, hi)
    slack = 1e-8 * span  # a bound within 1e-9 of a step of a round value is that value
    assert top_lo <= lo + slack and top_hi >= hi - slack
    assert 2 <= len(splits) <= 8
    assert len(set(labels)) == len(labels)
    assert not any(s.startswith(MINUS) and float(s.replace(MINUS, "-")) == 0 for s in labels)
    assert [float(s.replace(MINUS, "-")) for s in labels] == pytest.approx(splits, abs=span * 1e-6)


def test_the_axis_is_wide_enough_for_a_minus_thousand() -> None:
    """ "−1,000" lost its minus in uPlot's fixed 50 px axis: the width follows the labels."""
    (_, _), _, labels = ticks(-1000.0, 1000.0)
    assert f"{MINUS}1000" in labels
    assert axis_width(labels) >= 5 * CHAR_PX + 10
    assert axis_width(["0"]) < axis_width(labels)
