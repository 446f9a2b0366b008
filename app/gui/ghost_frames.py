"""The ghost frames R1′…R4′ of a student's DH table, drawn over the arm.

Four nodes ``/dh_ghost/R1`` … ``/dh_ghost/R4``, each placed by the student's frame in R0
(the scene's world), each holding thin axes (line segments: x, y, z, paler than the arm's
own frames) and a label R1′…R4′. The axis that breaks a rule of the DH convention is drawn
in :data:`app.html.style.GHOST_BROKEN_RGB`. The nodes are written only when they change.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass, field

import numpy as np
import viser
import viser.transforms as tf

from app.html.style import GHOST_AXIS_RGB, GHOST_BROKEN_RGB

#: The nodes of the ghost frames R1′…R4′, in the scene's world (R0).
GHOST_NAMES: tuple[str, ...] = tuple(f"/dh_ghost/R{i}" for i in range(1, 5))
#: Length of a ghost axis (m): longer than the arm's frames (0.09 m), so that it shows.
AXIS_LENGTH = 0.12
#: Thickness of a ghost axis (m).
AXIS_THICKNESS = 0.004
_AXES = "xyz"


def _segments(broken: str | None) -> tuple[np.ndarray, np.ndarray]:
    points = np.zeros((3, 2, 3), dtype=np.float32)
    colours = np.zeros((3, 2, 3), dtype=np.uint8)
    for k, axis in enumerate(_AXES):
        points[k, 1, k] = AXIS_LENGTH
        colours[k, :] = GHOST_BROKEN_RGB if axis == broken else GHOST_AXIS_RGB[k]
    return points, colours


@dataclass
class GhostFrames:
    """The ghost frames of one tab's scene (hidden until a table is read)."""

    scene: viser.SceneApi
    frames: list[viser.FrameHandle] = field(default_factory=list)
    axes: list[viser.LineSegmentsHandle] = field(default_factory=list)
    #: The axis drawn as broken in each frame ("x", "y", "z" or None), as last written.
    broken: list[str | None] = field(default_factory=lambda: [None] * 4)
    poses: list[tuple[tuple[float, ...], tuple[float, ...]] | None] = field(
        default_factory=lambda: [None] * 4
    )
    visible: bool = False

    def build(self) -> GhostFrames:
        for i, name in enumerate(GHOST_NAMES):
            frame = self.scene.add_frame(name, show_axes=False, visible=False)
            points, colours = _segments(None)
            axes = self.scene.add_line_segments(
                f"{name}/axes", points, colours, thickness=AXIS_THICKNESS
            )
            self.scene.add_label(
                f"{name}/label",
                f"R{i + 1}′",
                position=(AXIS_LENGTH * 0.55, AXIS_LENGTH * 0.2, 0.0),
                font_screen_scale=0.7,
                anchor="bottom-left",
            )
            self.frames.append(frame)
            self.axes.append(axes)
        return self

    def show(self, frames: Sequence[np.ndarray] | None, broken: Sequence[str | None]) -> None:
        """Place the ghosts at ``frames`` (4 matrices 4×4 in R0), with ``broken`` axes; hide
        them for None."""
        if frames is None:
            if self.visible:
                for frame in self.frames:
                    frame.visible = False
                self.visible = False
            return
        for i, (frame, matrix) in enumerate(zip(self.frames, frames, strict=True)):
            pose = tf.SE3.from_matrix(np.asarray(matrix, dtype=float))
            wxyz = np.asarray(pose.rotation().wxyz, dtype=float)
            position = np.asarray(pose.translation(), dtype=float)
            key = (tuple(wxyz.tolist()), tuple(position.tolist()))
            if self.poses[i] != key:
                frame.wxyz = wxyz
                frame.position = position
                self.poses[i] = key
            if self.broken[i] != broken[i]:
                points, colours = _segments(broken[i])
                self.axes[i].points = points
                self.axes[i].colors = colours
                self.broken[i] = broken[i]
        if not self.visible:
            for frame in self.frames:
                frame.visible = True
            self.visible = True


def broken_axes(problems: Sequence[dict[str, object]]) -> list[str | None]:
    """The axis of each ghost frame R1′…R4′ that breaks a rule, from a check's problems:
    a z axis off its joint's axis or turned the other way (α), an x axis too short or too
    long (a, θ: the frame is beside its joint's axis), R4′ not at E (its z, along d)."""
    out: list[str | None] = [None] * 4
    for p in problems:
        row, rule = p.get("row"), str(p.get("rule"))
        if not isinstance(row, int) or not 1 <= row <= 4:
            continue
        if rule in ("axis_direction", "sense_axis", "z4_gripper", "origin_E"):
            out[row - 1] = "z"
        elif rule in ("axis_position", "origin_beside_E"):
            out[row - 1] = "x"
        elif row > 1:  # a variable: the axis it turns or slides about, z of the row before
            out[row - 2] = out[row - 2] or "z"
    return out
