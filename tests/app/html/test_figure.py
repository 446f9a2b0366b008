"""The exercise's figure is drawn from the model, in part 1 and in the key."""

from __future__ import annotations

import xml.etree.ElementTree as ET

import numpy as np
import pytest

from app.html.figure import POSE, arm_figure_svg, frames
from app.html.texts import question_texts
from app.instructor.key_page import key_html
from models import evaluate


def test_the_figure_s_frames_are_the_model_s() -> None:
    T = frames()
    assert len(T) == 5 and np.allclose(T[0], np.eye(4))
    assert np.allclose(T[4], evaluate(list(POSE))["A04"])  # ⁰A₄ composed from A1…A4


@pytest.mark.parametrize("lang", ["fr", "en"])
def test_the_figure_shows_r0_to_r4_in_part_1_and_in_the_key(lang: str) -> None:
    figure = arm_figure_svg(lang)
    svg = ET.fromstring(figure[figure.index("<svg") : figure.index("</svg>") + 6])
    texts = ["".join(e.itertext()) for e in svg.iter("{http://www.w3.org/2000/svg}text")]
    for i in range(5):
        assert any(t.startswith(f"R{i} · O{i}") for t in texts), i
        for axis in "xyz":
            assert f"{axis}{i}" in texts
    assert 'data-testid="arm-figure"' in question_texts(lang)["1a"]
    assert key_html(lang).count('data-testid="arm-figure"') == 1
