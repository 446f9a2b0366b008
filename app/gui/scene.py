"""The 3D scene of one browser tab: the Cobra i600 drawn on its DH frames R0…R4.

Frames nest by name (``/R0/R1/R2/R3/R4``), each placed by its elementary
transform ``A_i``, so every link, label and frame below it follows. Drawing
only: poses and vectors come from the panel values.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np
import viser
from scipy.spatial.transform import Rotation

from app.gui.label_layout import LabelSpec, PlacedLabel
from app.gui.scene_labels import (
    A1_LABEL,
    A2_LABEL,
    D3_LABEL,
    FRAME_LABELS,
    FRAME_NAMES,
    SINGULAR_LABEL,
    frame_poses,
    leader_segments,
    scene_labels,
)
from app.html.style import ELLIPSE_RGB, LEADER_RGB, OMEGA_RGB, VELOCITY_RGB
from app.i18n import t
from models.derivation.robot import DEFAULT_PARAMS
from models.motion.manipulability import ellipse_points

FLOOR_Z = -0.35  # m, below R0 (the plane of the links)
FLOOR_X = (-0.55, 1.05)  # m, the floor's extent around the base
FLOOR_Y = (-0.8, 0.8)
FLOOR_CELL = 0.1  # m between two floor lines
LINK_GREY = (205, 210, 218)
ACCENT = (38, 110, 190)
WARN = (214, 40, 40)
VELOCITY_SCALE = 0.25  # s: an arrow of length 0.25 m stands for 1 m/s
OMEGA_SCALE = 0.02  # m per rad/s
ELLIPSE_SCALE = 0.35  # m per (m/rad)


@dataclass
class ArmScene:
    """Handles of the scene nodes that move; built by :func:`build_scene`."""

    frames: list[viser.FrameHandle]
    frame_labels: list[list[viser.LabelHandle]]
    link2: viser.BoxHandle
    #: Every label by its node name (the frames', the links', d3's and the singular cue).
    labels: dict[str, viser.LabelHandle]
    #: The leader lines of each frame R0…R4's labels, in that frame.
    leaders: list[viser.LineSegmentsHandle]
    velocity: viser.ArrowsHandle
    omega: viser.ArrowsHandle
    ellipse: viser.LineSegmentsHandle
    #: The geometry last written (None: nothing yet), so that only what changed is sent.
    shown: SceneGeometry | None = None

    def world_nodes(self) -> tuple[Any, ...]:
        """The moving nodes that are not under R0 (removing R0 removes the others)."""
        return (self.velocity, self.omega, self.ellipse)


def _cyl_z(
    scene: viser.SceneApi,
    name: str,
    radius: float,
    height: float,
    centre: tuple[float, float, float],
    color: tuple[int, int, int],
) -> None:
    """A cylinder along the local z axis."""
    scene.add_cylinder(
        name,
        radius=radius,
        height=height,
        color=color,
        position=centre,
        cast_shadow=False,
        receive_shadow=False,
    )


def hidden_arrow(
    scene: viser.SceneApi, name: str, colour: tuple[int, int, int], radius: float = 0.004
) -> viser.ArrowsHandle:
    """A hidden arrow at the origin (shaft ``radius``, its head in proportion), moved by
    its owner (:func:`apply_scene`, the statics' force)."""
    return scene.add_arrows(
        name,
        points=np.zeros((1, 2, 3), np.float32),
        colors=colour,
        shaft_radius=radius,
        head_radius=2.5 * radius,
        head_length=5 * radius,
        visible=False,
    )


def _light(scene: viser.SceneApi) -> None:
    """Light that is cheap to draw in software WebGL (SwiftShader, no GPU): viser's default
    environment map costs seconds on the first frame (its pre-filtering) and its default
    lights' three shadow cascades double every frame's cost, although nothing here casts a
    shadow. So: the two default lights without shadows, and a hemisphere light instead of
    the environment's fill."""
    scene.configure_environment_map(None)
    scene.configure_default_lights(enabled=True, cast_shadow=False)
    scene.add_light_hemisphere(
        "/fill", sky_color=(255, 255, 255), ground_color=(150, 150, 160), intensity=1.5
    )


def _floor(scene: viser.SceneApi) -> None:
    """The floor as one node of thin lines, 100 mm apart: viser's grid is a shader over the
    whole plane (most of the canvas) that also samples the shadow maps, for every pixel."""
    xs = np.linspace(FLOOR_X[0], FLOOR_X[1], round((FLOOR_X[1] - FLOOR_X[0]) / FLOOR_CELL) + 1)
    ys = np.linspace(FLOOR_Y[0], FLOOR_Y[1], round((FLOOR_Y[1] - FLOOR_Y[0]) / FLOOR_CELL) + 1)
    segments = [((x, ys[0], FLOOR_Z), (x, ys[-1], FLOOR_Z)) for x in xs]
    segments += [((xs[0], y, FLOOR_Z), (xs[-1], y, FLOOR_Z)) for y in ys]
    scene.add_line_segments(
        "/floor",
        points=np.array(segments, np.float32),
        colors=(196, 198, 204),
        thickness=1.0,
        thickness_units="screen",
    )


def _box(
    scene: viser.SceneApi,
    name: str,
    colour: tuple[int, int, int],
    dimensions: tuple[float, float, float],
    position: tuple[float, float, float],
) -> viser.BoxHandle:
    """A box that casts and receives no shadow (none is drawn: see :func:`_light`)."""
    return scene.add_box(
        name,
        color=colour,
        dimensions=dimensions,
        position=position,
        cast_shadow=False,
        receive_shadow=False,
    )


def _add_label(scene: viser.SceneApi, spec: LabelSpec, visible: bool = True) -> viser.LabelHandle:
    return scene.add_label(
        spec.name,
        spec.text,
        position=spec.position,
        font_screen_scale=spec.scale,
        anchor=spec.anchor,
        visible=visible,
    )


def _leaders(scene: viser.SceneApi, frame: str) -> viser.LineSegmentsHandle:
    """The (hidden) leader lines of a frame's labels, drawn in that frame."""
    return scene.add_line_segments(
        f"{frame}/label_leaders",
        points=np.zeros((1, 2, 3), np.float32),
        colors=LEADER_RGB,
        thickness=1.0,
        thickness_units="screen",
        visible=False,
    )


def build_scene(scene: viser.SceneApi) -> ArmScene:
    """Draw the arm at q = 0 and return the handles that move."""
    a1, a2, d4 = DEFAULT_PARAMS["a1"], DEFAULT_PARAMS["a2"], DEFAULT_PARAMS["d4"]
    scene.set_up_direction("+z")
    _light(scene)
    _floor(scene)
    # Base column under O0, and the joint-1 housing.
    _cyl_z(
        scene,
        "/base/column",
        0.085,
        -FLOOR_Z - 0.035,
        (0, 0, (FLOOR_Z - 0.035) / 2),
        (120, 126, 136),
    )
    frames: list[viser.FrameHandle] = []
    labels: list[list[viser.LabelHandle]] = []
    for i, name in enumerate(FRAME_NAMES):
        frame = scene.add_frame(name, axes_length=0.09, axes_radius=0.0035, origin_radius=0.007)
        frames.append(frame)
        labels.append([_add_label(scene, spec) for spec in FRAME_LABELS[i]])
    # Link 1 lies along x1 from O0 (at -a1) to O1, just above the plane of the links.
    _box(scene, "/R0/R1/link1", LINK_GREY, (a1, 0.08, 0.05), (-a1 / 2, 0, 0.03))
    _cyl_z(scene, "/R0/R1/joint1", 0.06, 0.06, (-a1, 0, 0.03), (150, 156, 166))
    _cyl_z(scene, "/R0/R1/joint2", 0.05, 0.07, (0, 0, 0.0), (150, 156, 166))
    a1_label = _add_label(scene, A1_LABEL)
    # Link 2 along x2 from O1 to O2; R2's z points down (α2 = π), so +z2 is below.
    link2 = _box(scene, "/R0/R1/R2/link2", LINK_GREY, (a2, 0.07, 0.045), (-a2 / 2, 0, 0.03))
    a2_label = _add_label(scene, A2_LABEL)
    _cyl_z(scene, "/R0/R1/R2/quill_guide", 0.03, 0.08, (0, 0, 0.02), (150, 156, 166))
    # The quill moves with R3 (z3 up): from O3 up past the top of its 210 mm stroke.
    _cyl_z(scene, "/R0/R1/R2/R3/quill", 0.011, 0.29, (0, 0, 0.145), (90, 96, 108))
    d3_label = _add_label(scene, D3_LABEL)
    # The gripper on R4 (z4 down): a palm from O3 to O4, two fingers below E.
    _box(scene, "/R0/R1/R2/R3/R4/palm", ACCENT, (0.05, 0.025, -d4), (0, 0, d4 / 2))
    for side in (-1, 1):
        _box(
            scene,
            f"/R0/R1/R2/R3/R4/finger{side}",
            ACCENT,
            (0.006, 0.018, 0.03),
            (side * 0.018, 0, 0.015),
        )
    velocity = hidden_arrow(scene, "/velocity", VELOCITY_RGB)
    omega = hidden_arrow(scene, "/omega", OMEGA_RGB)
    ellipse = scene.add_line_segments(
        "/ellipse", points=np.zeros((64, 2, 3), np.float32), colors=ELLIPSE_RGB, thickness=0.003
    )
    singular_label = _add_label(scene, SINGULAR_LABEL, visible=False)
    leaders = [_leaders(scene, name) for name in FRAME_NAMES]
    by_name = {h.name: h for h in (a1_label, a2_label, d3_label, singular_label)}
    by_name |= {
        spec.name: h
        for specs, hs in zip(FRAME_LABELS, labels, strict=True)
        for spec, h in zip(specs, hs, strict=True)
    }
    return ArmScene(frames, labels, link2, by_name, leaders, velocity, omega, ellipse)


def _blend(a: tuple[int, int, int], b: tuple[int, int, int], t: float) -> tuple[int, int, int]:
    t = min(1.0, max(0.0, t))
    return (
        round(a[0] + (b[0] - a[0]) * t),
        round(a[1] + (b[1] - a[1]) * t),
        round(a[2] + (b[2] - a[2]) * t),
    )


@dataclass(frozen=True)
class SceneGeometry:
    """Everything that moves in the scene for one state (drawing data, computed once)."""

    frames: tuple[tuple[np.ndarray, np.ndarray], ...]  # (wxyz, position) of R1…R4
    velocity: np.ndarray | None  # (1, 2, 3) or None when E is at rest
    omega: np.ndarray | None
    ellipse: np.ndarray  # (64, 2, 3) segments
    link2_colour: tuple[int, int, int]
    ellipse_colour: np.ndarray
    singular_text: str | None
    labels: tuple[PlacedLabel, ...]  # every label shown, placed so that none overlap
    #: For each frame R0…R4, (n, 2, 3) in that frame: a line from each of its moved labels
    #: back to its point.
    leaders: tuple[np.ndarray, ...]


def scene_geometry(
    numbers: dict[str, Any],
    status: dict[str, Any],
    theta3: str,
    q: tuple[float, ...],
    near_index: float,
    lang: str = "fr",
) -> SceneGeometry:
    """The poses of R1…R4 (from the elementary A_i), V_E and ω at E, the ellipse, the cue."""
    elementary = [
        np.asarray(a, dtype=float)
        for a in (numbers["A"] if theta3 == "0" else numbers["A_theta3_half_pi"])
    ]
    # wxyz with w ≥ 0 (scipy orders them xyzw), for the four frames at once.
    quaternions = Rotation.from_matrix([a[:3, :3] for a in elementary]).as_quat(canonical=True)
    frames = [
        (wxyz, a[:3, 3]) for wxyz, a in zip(quaternions[:, [3, 0, 1, 2]], elementary, strict=True)
    ]
    e = np.asarray(numbers["A04"], dtype=float)[:3, 3]
    v = np.asarray(numbers["v_E"], dtype=float)
    w = np.asarray(numbers["omega_4"], dtype=float)
    moving = float(v @ v) > 1e-12
    turning = abs(w[2]) > 1e-6
    ring = ellipse_points(e, numbers["J_R0"], scale=ELLIPSE_SCALE)
    index = float(status["singularity_index"])
    danger = 1.0 - index / near_index if index < near_index else 0.0
    singular_text = None
    if status["singularity_level"] != "ok":
        singular = status["singular"]
        singular_text = t("singular_label", lang) if singular else f"|sin θ2| = {index:.3f}"
    labels = scene_labels(frame_poses(elementary), q[2], theta3, singular_text)
    return SceneGeometry(
        frames=tuple(frames),
        velocity=np.array([[e, e + VELOCITY_SCALE * v]], np.float32) if moving else None,
        omega=np.array([[e, e + OMEGA_SCALE * w]], np.float32) if turning else None,
        ellipse=np.stack([ring, np.roll(ring, -1, axis=0)], axis=1).astype(np.float32),
        link2_colour=_blend(LINK_GREY, WARN, danger),
        ellipse_colour=np.array(_blend(ELLIPSE_RGB, WARN, danger), np.uint8),
        singular_text=singular_text,
        labels=labels,
        leaders=leader_segments(labels),
    )


def _same(a: np.ndarray | None, b: np.ndarray | None) -> bool:
    if a is None or b is None:
        return a is b
    return a.shape == b.shape and bool(np.array_equal(a, b))


_LABEL_FIELDS = ("text", "position", "anchor")


def _drawn(g: SceneGeometry | None) -> dict[str, tuple[str, tuple[float, float, float], str]]:
    """Each label's (text, position, anchor) as drawn, by node name."""
    if g is None:
        return {}
    return {p.spec.name: (p.spec.text, p.position, p.spec.anchor) for p in g.labels}


def apply_scene(arm: ArmScene, g: SceneGeometry) -> None:
    """Write one state's geometry into a scene: only the nodes whose drawing changed, so a
    move of θ1 sends one frame's pose and the arrows, not the whole arm (and a label that
    did not change does not move)."""
    old = arm.shown
    for k, (frame, (wxyz, position)) in enumerate(zip(arm.frames[1:], g.frames, strict=True)):
        if old is None or not (_same(old.frames[k][0], wxyz) and _same(old.frames[k][1], position)):
            frame.wxyz = wxyz
            frame.position = position
    if old is None or not _same(old.velocity, g.velocity):
        arm.velocity.visible = g.velocity is not None
        if g.velocity is not None:
            arm.velocity.points = g.velocity
    if old is None or not _same(old.omega, g.omega):
        arm.omega.visible = g.omega is not None
        if g.omega is not None:
            arm.omega.points = g.omega
    if old is None or not _same(old.ellipse, g.ellipse):
        arm.ellipse.points = g.ellipse
    if old is None or old.link2_colour != g.link2_colour:
        arm.link2.color = g.link2_colour
    if old is None or not _same(old.ellipse_colour, g.ellipse_colour):
        arm.ellipse.colors = g.ellipse_colour
    before, now = _drawn(old), _drawn(g)
    for name, drawn in now.items():
        was = before.get(name)
        if was != drawn:  # each property is a message to every tab: only those that changed
            handle: Any = arm.labels[name]
            for field, value, last in zip(_LABEL_FIELDS, drawn, was or (None,) * 3, strict=True):
                if value != last:
                    setattr(handle, field, value)
    singular = SINGULAR_LABEL.name
    if old is None or (singular in before) != (singular in now):
        arm.labels[singular].visible = singular in now
    for k, (handle, segments) in enumerate(zip(arm.leaders, g.leaders, strict=True)):
        if old is None or not _same(old.leaders[k], segments):
            if old is None or (len(old.leaders[k]) > 0) != (len(segments) > 0):
                handle.visible = len(segments) > 0
            if len(segments):
                handle.points = segments
    arm.shown = g


def placed_labels(g: SceneGeometry) -> list[tuple[LabelSpec, np.ndarray]]:
    """The labels drawn for one state (texts that move included, the hidden singularity
    label left out), each as drawn (its anchor) with the point it is drawn at in R0, i.e.
    the scene's world."""
    return [(p.spec, p.drawn) for p in g.labels]


def show_frames(arm: ArmScene, visible: list[bool]) -> None:
    """Show or hide each frame's axes and labels."""
    for frame, labels, on in zip(arm.frames, arm.frame_labels, visible, strict=True):
        frame.show_axes = on
        for label in labels:
            label.visible = on
