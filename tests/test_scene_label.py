"""The scene's singularity label speaks the tab's language (content/ui.toml)."""

from __future__ import annotations

import math

import pytest

from app.gui.scene import scene_geometry
from app.panels import NEAR_SINGULAR_INDEX, panel_values
from app.state import StudentState


@pytest.mark.parametrize(
    ("lang", "label"), [("fr", "singulier : det J = 0"), ("en", "singular: det J = 0")]
)
def test_singular_label_is_in_the_tab_language(lang: str, label: str) -> None:
    state = StudentState(q=(0.3, math.pi, 0.1, 0.0), lang=lang)
    values = panel_values(state)
    assert values["status"]["singular"] is True
    g = scene_geometry(
        values["numbers"], values["status"], state.theta3, state.q, NEAR_SINGULAR_INDEX, lang
    )
    assert g.singular_text == label
