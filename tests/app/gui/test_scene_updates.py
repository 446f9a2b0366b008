"""A move writes only the scene nodes whose drawing changed (``app.gui.scene.apply_scene``).

Every property written is one message to the tab, and every node changed is drawn again
in the browser, in software WebGL here: so a θ1 step must move R1 (the frames below it
follow by nesting) and E's arrows and ellipse, and nothing else. In particular a hidden
singularity label is not moved along with E.
"""

from __future__ import annotations

import math
from typing import Any

from app.gui.scene import ArmScene, apply_scene, scene_geometry
from app.values.panels import NEAR_SINGULAR_INDEX, panel_values
from app.values.state import StudentState


class Node:
    """A stand-in for a viser handle that records which properties were written."""

    def __init__(self, name: str, log: list[str]) -> None:
        object.__setattr__(self, "name", name)
        object.__setattr__(self, "log", log)

    def __setattr__(self, key: str, value: Any) -> None:
        self.log.append(f"{self.name}.{key}")


def fake_arm(log: list[str]) -> ArmScene:
    return ArmScene(
        frames=[Node(f"R{i}", log) for i in range(5)],
        frame_labels=[[Node(f"R{i}_label{k}", log) for k in range(3)] for i in range(5)],
        link2=Node("link2", log),
        d3_label=Node("d3_label", log),
        velocity=Node("velocity", log),
        omega=Node("omega", log),
        ellipse=Node("ellipse", log),
        singular_label=Node("singular_label", log),
    )


def geometry(theta1_deg: float, theta2_deg: float) -> Any:
    state = StudentState(q=(math.radians(theta1_deg), math.radians(theta2_deg), 0.1, 0.0))
    values = panel_values(state)
    return scene_geometry(
        values["numbers"], values["status"], "0", state.q, NEAR_SINGULAR_INDEX, "fr"
    )


def written_by_step(before: Any, after: Any) -> set[str]:
    log: list[str] = []
    arm = fake_arm(log)
    apply_scene(arm, before)
    log.clear()
    apply_scene(arm, after)
    return set(log)


def test_a_theta1_step_far_from_singular_moves_r1_and_the_ellipse_only() -> None:
    written = written_by_step(geometry(10.0, 60.0), geometry(10.5, 60.0))
    assert written == {"R1.wxyz", "R1.position", "ellipse.points"}


def test_a_step_near_the_singularity_moves_its_label() -> None:
    before, after = geometry(10.0, 0.0), geometry(10.5, 0.0)
    assert before.singular_text is not None  # θ2 = 0: the label is shown
    written = written_by_step(before, after)
    assert {"singular_label.position", "singular_label.visible"} <= written


def test_the_label_hides_when_the_arm_leaves_the_singularity() -> None:
    written = written_by_step(geometry(10.0, 0.0), geometry(10.0, 60.0))
    assert "singular_label.visible" in written
    assert "singular_label.position" not in written


def test_nothing_is_written_for_the_same_pose() -> None:
    assert written_by_step(geometry(10.0, 60.0), geometry(10.0, 60.0)) == set()
