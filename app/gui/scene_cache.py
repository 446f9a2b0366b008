"""The scene of a state, computed once for every tab that shows it (the followers' shared
arm and each tab's own)."""

from __future__ import annotations

from functools import lru_cache

from app.gui.scene import SceneGeometry, scene_geometry
from app.values.panels import NEAR_SINGULAR_INDEX, panel_values
from app.values.state import StudentState


@lru_cache(maxsize=256)
def scene_of(state: StudentState) -> SceneGeometry:
    """The scene of a state, computed once for every tab that shows it."""
    values = panel_values(state)
    return scene_geometry(
        values["numbers"], values["status"], state.theta3, state.q, NEAR_SINGULAR_INDEX, state.lang
    )
