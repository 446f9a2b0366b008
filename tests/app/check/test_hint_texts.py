"""The hints as a student reads them: the course's notation, no sympy words, in fr and en."""

from __future__ import annotations

import sympy as sp

from app.check import render, texts
from models.answers import answer_check as ac
from models.derivation import symbols as s


def _hints(quantity: str, text: str, lang: str = "en") -> list[dict[str, str]]:
    _expr, result = ac.check_text(quantity, text)
    out = []
    for issue in result.issues:
        r = render.render_issue(issue)
        out.append(texts.hint(r["template"], r["values"], lang))
    return out


def test_an_absolute_value_is_written_with_bars_not_abs() -> None:
    assert render.plain(s.a1 * sp.Abs(sp.cos(s.theta1))) == "a1*|c1|"
    for hint in _hints("A04[0,3]", "a1*sqrt(c1^2) + a2*c12"):
        assert "Abs" not in hint["text"] and "Abs" not in hint["html"], hint
    assert any("a1*|c1|" in h["text"] for h in _hints("A04[0,3]", "a1*sqrt(c1^2) + a2*c12"))


def test_the_condition_on_a_summed_angle_is_written_in_the_course_notation() -> None:
    hints = _hints("A04[0,0]", "sqrt(1 - s124^2)")
    assert hints[0]["text"] == (
        "Your expression equals the result only for −π/2 ≤ θ1 + θ2 + θ4 ≤ π/2,"
        " not in every configuration."
    ).replace("−", "-")


def test_the_sign_of_g_names_the_convention() -> None:
    for lang in ("fr", "en"):
        (hint,) = _hints("G[2]", "m3*g", lang)
        assert "G = ∂V/∂q" in hint["text"] and "3(b)" in hint["text"]


def test_a_tiny_difference_is_shown_as_a_decimal() -> None:
    (hint,) = _hints("tau4", "I4*(th1dd + th2dd + th4dd) + 1e-9")
    assert "1.00e-9" in hint["text"] and hint["text"].startswith("Nearly right")
