"""The exercise's printed answers against the derivation: the errata the comparison finds."""

from __future__ import annotations

import sympy as sp

from models.answers.printed_answers import compare_all, errata, printed_answers
from models.derivation import symbols as s
from models.derivation.robot import DEFAULT_PARAMS

h = s.a1 * (s.m2 * s.lG2 + s.m3 * s.a2) * sp.sin(s.theta2)


def test_every_question_has_printed_answers():
    questions = {a.question for a in printed_answers()}
    assert questions == {"1b", "2a", "2b", "2c", "3a", "3b", "3c"}


def test_the_comparison_rejects_exactly_these_printed_results():
    """If the derivation or the transcription changes, this list must be re-examined."""
    assert [c.answer.id for c in errata()] == ["3a.2T3", "3c.tau1", "3c.tau3", "3c.B12", "3c.C1_12"]


def test_2T3_prints_d3_squared_where_the_velocity_is_meant():
    c = next(c for c in compare_all() if c.answer.id == "3a.2T3")
    assert sp.expand(c.difference - s.m3 * (s.d3**2 - s.d3_d**2)) == 0


def test_tau1_centrifugal_and_coriolis_terms_have_the_wrong_sign():
    by_id = {c.answer.id: c for c in compare_all()}
    assert sp.simplify(by_id["3c.B12"].derived + h) == 0
    assert sp.simplify(by_id["3c.B12"].printed - h) == 0
    assert sp.simplify(by_id["3c.C1_12"].derived + 2 * h) == 0
    assert (
        sp.expand(
            by_id["3c.tau1"].difference - 2 * h * (s.theta2_d**2 + 2 * s.theta1_d * s.theta2_d)
        )
        == 0
    )


def test_tau3_uses_the_constant_theta3_instead_of_d3():
    c = next(c for c in compare_all() if c.answer.id == "3c.tau3")
    assert c.difference == -s.m3 * s.d3_dd
    assert c.derived == s.m3 * s.d3_dd - s.m3 * s.g


def test_matching_answers_have_zero_difference():
    for c in compare_all():
        if c.matches and c.difference is not None:
            if isinstance(c.difference, sp.MatrixBase):
                assert c.difference.is_zero_matrix
            else:
                assert c.difference == 0


def test_printed_d4_is_the_robot_data():
    a = next(a for a in printed_answers() if a.id == "1b.A04_q0")
    assert a.extra["printed_d4_mm"] == round(DEFAULT_PARAMS["d4"] * 1000)
