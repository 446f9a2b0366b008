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
from app.gui.scene_labels import SINGULAR_LABEL
from app.values.panels import NEAR_SINGULAR_INDEX, panel_values
from app.values.state import StudentState


class Node:
    """A stand-in for a viser handle that records which properties were written."""

    def __init__(self, name: str, log: list[str]) -> None:
        object.__setattr__(self, "name", name)
        object.__setattr__(self, "log", log)

    def __setattr__(self, key: str, value: Any) -> None:
        self.log.append(f"{self.name}.{key}")


class Labels(dict[str, Node]):
    """Label stand-ins, made as they are asked for (named as the singular cue is named)."""

    def __init__(self, log: list[str]) -> None:
        super().__init__()
        self.log = log

    def __missing__(self, name: str) -> Node:
        short = "singular_label" if name == SINGULAR_LABEL.name else name
        self[name] = node = Node(short, self.log)
        return node


def fake_arm(log: list[str]) -> ArmScene:
    return ArmScene(
        frames=[Node(f"R{i}", log) for i in range(5)],
        frame_labels=[[Node(f"R{i}_label{k}", log) for k in range(3)] for i in range(5)],
        link2=Node("link2", log),
        labels=Labels(log),  # type: ignore[arg-type]
        leaders=Node("leaders", log),  # type: ignore[arg-type]
        velocity=Node("velocity", log),  # type: ignore[arg-type]
        omega=Node("omega", log),  # type: ignore[arg-type]
        ellipse=Node("ellipse", log),  # type: ignore[arg-type]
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
    """... and, of the labels, only those whose place the layout changed."""
    before, after = geometry(10.0, 60.0), geometry(10.5, 60.0)
    moved = {
        p.spec.name
        for p, q in zip(before.labels, after.labels, strict=True)
        if (p.spec, p.position) != (q.spec, q.position)
    }
    labels = {f"{name}.{k}" for name in moved for k in ("text", "position", "anchor")}
    leaders = {"leaders.points", "leaders.visible"} if moved else set()
    written = written_by_step(before, after)
    assert written - labels - leaders == {
        "R1.wxyz",
        "R1.position",
        "ellipse.points",
    }


def test_a_step_near_the_singularity_moves_its_label() -> None:
    before, after = geometry(10.0, 0.0), geometry(10.5, 0.0)
    assert before.singular_text is not None  # θ2 = 0: the label is shown
    written = written_by_step(before, after)
    assert "singular_label.position" in written
    assert "singular_label.visible" not in written  # shown before and after: not rewritten


def test_the_label_hides_when_the_arm_leaves_the_singularity() -> None:
    written = written_by_step(geometry(10.0, 0.0), geometry(10.0, 60.0))
    assert "singular_label.visible" in written
    assert "singular_label.position" not in written


def test_nothing_is_written_for_the_same_pose() -> None:
    assert written_by_step(geometry(10.0, 60.0), geometry(10.0, 60.0)) == set()
