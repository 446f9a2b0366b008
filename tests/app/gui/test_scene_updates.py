"""A move writes only the scene nodes whose drawing changed (``app.gui.scene.apply_scene``).

Every property written is one message to the tab, and every node changed is drawn again
in the browser, in software WebGL here: so a θ1 step must move R1 (the frames below it
follow by nesting) and E's arrows and ellipse, and nothing else. In particular the
singularity label hangs in R4 and moves with E by nesting, a label's leader line hangs in
its label's frame, and a label moved away from its point stays where it is drawn for small
moves (its place is snapped to a grid of its frame).
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np

from app.gui.scene import ArmScene, apply_scene, scene_geometry
from app.gui.scene_labels import SINGULAR_LABEL, SINGULAR_LIFT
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
        leaders=[Node(f"R{i}_leaders", log) for i in range(5)],  # type: ignore[misc]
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
    moved = [
        p.spec
        for p, q in zip(before.labels, after.labels, strict=True)
        if (p.spec, p.position) != (q.spec, q.position)
    ]
    labels = {f"{spec.name}.{k}" for spec in moved for k in ("text", "position", "anchor")}
    # A leader hangs in its label's frame: only the frames of the labels that moved.
    leaders = {f"R{spec.frame}_leaders.{k}" for spec in moved for k in ("points", "visible")}
    written = written_by_step(before, after)
    assert written - labels - leaders == {
        "R1.wxyz",
        "R1.position",
        "ellipse.points",
    }


def test_the_singularity_label_moves_with_e_by_nesting() -> None:
    """The cue hangs in R4 above E: a θ1 step carries it along with R1, and rewrites none
    of its properties (it was one message to every tab at every step)."""
    before, after = geometry(10.0, 0.0), geometry(10.5, 0.0)
    assert before.singular_text is not None  # θ2 = 0: the label is shown
    for theta1, g in ((10.0, before), (10.5, after)):
        state = StudentState(q=(math.radians(theta1), 0.0, 0.1, 0.0))
        e = np.asarray(panel_values(state)["numbers"]["A04"], dtype=float)[:3, 3]
        cue = next(p for p in g.labels if p.spec.name == SINGULAR_LABEL.name)
        np.testing.assert_allclose(cue.point, e + SINGULAR_LIFT, atol=1e-12)
    written = written_by_step(before, after)
    assert not {w for w in written if w.startswith("singular_label.")}, written


def test_the_label_hides_when_the_arm_leaves_the_singularity() -> None:
    written = written_by_step(geometry(10.0, 0.0), geometry(10.0, 60.0))
    assert "singular_label.visible" in written
    assert "singular_label.position" not in written


def test_nothing_is_written_for_the_same_pose() -> None:
    assert written_by_step(geometry(10.0, 60.0), geometry(10.0, 60.0)) == set()


def test_a_theta1_sweep_rewrites_few_labels() -> None:
    """The instructor's sweep at the singular start pose (θ2 = 0, the cue shown), in steps
    of 0.5°: on average at most one label or leader property per step (the labels placed in
    screen space, unsnapped, wrote 8.2 a step)."""
    log: list[str] = []
    arm = fake_arm(log)
    apply_scene(arm, geometry(-100.0, 0.0))
    log.clear()
    steps = [-100.0 + 0.5 * k for k in range(1, 200)]
    for theta1 in steps:
        apply_scene(arm, geometry(theta1, 0.0))
    labels = [w for w in log if not w.startswith(("R1.", "ellipse."))]
    assert len(labels) / len(steps) <= 1.0, sorted(set(labels))
