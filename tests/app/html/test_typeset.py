"""Typesetting: the live numbers' MathML is well-formed and shows the values, rounded."""

from __future__ import annotations

import xml.etree.ElementTree as ET

import numpy as np
from hypothesis import given
from hypothesis import strategies as st
from hypothesis.extra.numpy import arrays

from app.html.typeset import NUMBER_DEPTH_EM, NUMBER_HEIGHT_EM, numeric, rich_text

NS = "{http://www.w3.org/1998/Math/MathML}"


@given(
    arrays(
        float,
        st.sampled_from([(4, 4), (6, 4), (4,), ()]),
        elements=st.floats(-1e4, 1e4, allow_nan=False),
    )
)
def test_numeric_mathml_is_well_formed_and_shows_each_value(values):
    tree = ET.fromstring(numeric(values, r"{}^{0}A_{4}", unit="N·m"))
    cells = tree.findall(f".//{NS}mtd//{NS}mn") or tree.findall(f".//{NS}mn")[-1:]
    shown = [float(c.text.replace("\u2212", "-")) for c in cells]
    assert np.allclose(shown, np.ravel(values), atol=0.5e-4 + 1e-12)
    assert tree.findall(f".//{NS}mtext")[-1].text == "N·m"


def test_rich_text_escapes_html_and_typesets_maths():
    out = rich_text("<b>x</b> and $a_1 c_1$")
    assert "<b>" not in out and "&lt;b&gt;" in out
    assert "<math" in out and "<msub>" in out


def test_rich_text_shows_the_texts_bold_as_bold():
    out = rich_text("sous leur **forme vectorielle la plus simple**, $a_1$")
    assert "<b>forme vectorielle la plus simple</b>" in out and "**" not in out


@given(
    arrays(
        float,
        st.sampled_from([(4, 4), (4,), ()]),
        elements=st.floats(-99.0, 99.0, allow_nan=False),
    )
)
def test_every_live_number_sits_in_the_same_box(values):
    """A slider move changes the digits, not the size of a panel: each number is in a box
    of one fixed height and depth, and holds exactly one sign's place (its minus, or an
    invisible one), so 0.5 and −0.5 take as much room."""
    tree = ET.fromstring(numeric(values, r"{}^{0}A_{4}"))
    boxes = tree.findall(f".//{NS}mpadded")
    assert len(boxes) == np.size(values)
    for box in boxes:
        assert (box.get("height"), box.get("depth")) == (
            f"{NUMBER_HEIGHT_EM}em",
            f"{NUMBER_DEPTH_EM}em",
        )
        (digits,) = box.findall(f"{NS}mn")
        phantoms = box.findall(f"{NS}mphantom")
        negative = digits.text.startswith("\u2212")
        assert len(phantoms) == (0 if negative else 1)
        if phantoms:
            assert "".join(phantoms[0].itertext()) == "\u2212"
        assert "-" not in digits.text and digits.text.count("\u2212") == int(negative)


def test_plain_text_in_the_course_notation() -> None:
    import sympy as sp

    from app.html.typeset import plain
    from models.derivation import symbols as s

    assert plain(s.m3 * s.d3_d**2) == "m3 ḋ3²"
    assert plain(s.theta2_dd + s.d3_dd) == "θ̈2 + d̈3" or plain(s.theta2_dd + s.d3_dd) == "d̈3 + θ̈2"
    assert plain(s.lG2 * s.m2 * sp.sin(s.theta2)) in ("lG2 m2 s2", "m2 lG2 s2", "s2 lG2 m2")
    assert plain(-s.a1 * s.theta1_d) == "−a1 θ̇1"
