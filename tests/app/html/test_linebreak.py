"""Long display formulas are broken over lines by terms, nothing lost, each line within the
panel's width (:mod:`app.html.linebreak`)."""

from __future__ import annotations

import re

import pytest

from app.html.linebreak import LINE_WIDTH, break_lines, split_terms, width
from app.html.typeset import mathml
from app.values.panels import typeset_formulas
from models.answers.printed_answers import printed_answers


def _same_formula(tex: str) -> str:
    """``tex`` without what line breaking adds (line ends, alignment, opened brackets)."""
    out = re.sub(r"\\begin\{(aligned|array)\}(\{l\})?|\\end\{(aligned|array)\}", "", tex)
    out = re.sub(r"\\right\.|\\left\.|\\quad|&|\\\\", "", out)
    return re.sub(r"\s+", "", out)


def _lines(broken: str) -> list[str]:
    body = re.sub(r"\\(begin|end)\{aligned\}", "", broken)
    return [line for line in body.split(r"\\") if line.strip()]


def test_a_short_formula_is_left_as_it_is() -> None:
    assert break_lines(r"V = -m_3 g d_3") == r"V = -m_3 g d_3"


def test_terms_are_cut_at_top_level_signs_only() -> None:
    assert split_terms(r"(m_2 + m_3) a_1^2 - \left[a + b\right] c + x^{-1}") == [
        "(m_2 + m_3) a_1^2",
        r"- \left[a + b\right] c",
        "+ x^{-1}",
    ]


FORMULAS = typeset_formulas()
WIDE = {
    "2T": FORMULAS["twice_T"]["latex"],
    "tau1": FORMULAS["tau"][0]["latex"],
    "tau2": FORMULAS["tau"][1]["latex"],
    "H": FORMULAS["H"]["latex"],
    **{a.id: a.latex for a in printed_answers() if a.id in ("3a.2T", "3a.H", "3c.tau1")},
}


@pytest.mark.parametrize("name", list(WIDE))
def test_a_wide_formula_keeps_every_term_and_each_line_fits(name: str) -> None:
    tex = WIDE[name]
    assert width(tex) > LINE_WIDTH  # it was too wide
    broken = break_lines(tex)
    assert broken != tex
    assert _same_formula(broken) == _same_formula(tex)  # nothing lost, nothing reordered
    if r"\begin{aligned}" in broken:
        lines = _lines(broken)
        assert len(lines) >= 2
        # A line is as wide as the panel at most, unless it is one term that cannot be cut.
        for line in lines:
            assert width(line) <= LINE_WIDTH or len(split_terms(line.split("&=")[-1])) == 1
    else:  # a matrix: its long entries are stacked in their cells
        assert r"\begin{array}{l}" in broken
    assert "<math" in mathml(tex)  # typesets
