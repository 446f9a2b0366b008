"""The scene's labels: what each says, where it hangs (the frames', the links', d3's, the
singularity cue), in which order they take their places, and their leader lines, for every
state; :mod:`app.gui.label_layout` places them so that no two overlap. A label moved away
from its point gets a leader line back to it.
"""

from __future__ import annotations

from dataclasses import replace

import numpy as np

from app.gui.label_layout import Anchor, LabelSpec, PlacedLabel, layout
from models.derivation.robot import DEFAULT_PARAMS

FRAME_NAMES = ("/R0", "/R0/R1", "/R0/R1/R2", "/R0/R1/R2/R3", "/R0/R1/R2/R3/R4")


def _frame_labels(
    i: int, origin: tuple[str, tuple[float, float, float], Anchor], x: float, z: float
) -> tuple[LabelSpec, ...]:
    """A frame's origin label, and its x and z labels beyond the tips of the axes."""
    name = FRAME_NAMES[i]
    return (
        LabelSpec(f"{name}/origin_label", i, origin[0], origin[1], origin[2], 0.8),
        LabelSpec(f"{name}/x_label", i, f"x{i}", (x, 0.0, 0.0), "center-left", 0.7),
        LabelSpec(f"{name}/z_label", i, f"z{i}", (0.0, 0.0, z), "bottom-center", 0.7),
    )


_A1_MM = DEFAULT_PARAMS["a1"] * 1000
_A2_MM = DEFAULT_PARAMS["a2"] * 1000
_D4_MM = DEFAULT_PARAMS["d4"] * 1000

#: Each frame's labels (origin, x, z), at their own places: where :func:`layout` tries them
#: first. R2's z points down (α2 = π), R3's up, R4's down.
FRAME_LABELS: tuple[tuple[LabelSpec, ...], ...] = (
    _frame_labels(0, ("R0 · O0", (0.012, -0.014, 0.0), "center-left"), 0.1, 0.1),
    _frame_labels(1, ("R1 · O1", (0.012, 0.014, 0.0), "center-left"), 0.1, 0.1),
    _frame_labels(2, ("R2 · O2", (0.0, 0.0, -0.07), "center-left"), 0.12, 0.1),
    _frame_labels(3, ("R3 · O3  (α3 = π, θ3 = 0)", (0.0, 0.0, -0.14), "top-center"), 0.1, 0.1),
    _frame_labels(
        4,
        (f"R4 · O4 = E  (d4 = {_D4_MM:.0f} mm, α4 = π)", (0.0, 0.0, 0.2), "center-right"),
        0.1,
        0.1,
    ),
)
A1_LABEL = LabelSpec(
    "/R0/R1/a1_label",
    1,
    f"a1 = {_A1_MM:.0f} mm",
    (-DEFAULT_PARAMS["a1"] / 2, 0.0, 0.07),
    "bottom-center",
    0.75,
)
#: R2's z points down (α2 = π): -z2 is above the link.
A2_LABEL = LabelSpec(
    "/R0/R1/R2/a2_label",
    2,
    f"a2 = {_A2_MM:.0f} mm  ·  α2 = π",
    (-DEFAULT_PARAMS["a2"] / 2, 0.0, -0.08),
    "bottom-center",
    0.75,
)
#: Beside the quill, halfway between O2 and O3 (the height follows d3).
D3_LABEL = LabelSpec(
    "/R0/R1/R2/R3/d3_label", 3, "d3 = 0 mm", (-0.02, 0.0, 0.0), "center-right", 0.75
)
SINGULAR_LIFT = np.array([0.0, 0.0, 0.16])  # m above E
#: Above E (shown near a singularity), hung in R4 so that it moves with E by nesting
#: (R4's z points down: the lift is along -z4 at every pose).
SINGULAR_LABEL = LabelSpec(
    "/R0/R1/R2/R3/R4/singular_label",
    4,
    "",
    (0.0, 0.0, -float(SINGULAR_LIFT[2])),
    "bottom-center",
    1.0,
)

#: The order in which labels take their places: the frames' names first, then the links'
#: parameters, then the axes' names (short, easiest to move), the singularity cue last.
PRIORITY: tuple[LabelSpec, ...] = (
    *(labels[0] for labels in FRAME_LABELS),
    A1_LABEL,
    A2_LABEL,
    D3_LABEL,
    *(spec for labels in FRAME_LABELS for spec in labels[1:]),
)


def frame_poses(elementary: list[np.ndarray]) -> list[np.ndarray]:
    """The poses in R0 (4 × 4) of R0…R4, from the elementary ⁱ⁻¹Aᵢ."""
    poses = [np.eye(4)]
    for a in elementary:
        poses.append(poses[-1] @ a)
    return poses


def scene_labels(
    poses: list[np.ndarray],
    d3: float,
    theta3: str,
    singular: str | None,
) -> tuple[PlacedLabel, ...]:
    """Every label shown for one state (``poses``: R0…R4's in R0, :func:`frame_poses`; d3
    in m; ``singular``: the cue's text, or None), placed by :func:`layout`."""
    texts = {
        FRAME_LABELS[3][0].name: f"R3 · O3  (α3 = π, θ3 = {'π/2' if theta3 != '0' else '0'})",
        D3_LABEL.name: f"d3 = {d3 * 1000:.0f} mm",
    }
    # Halfway between O2 and O3, on the quill (R3's z is up, so O2 is at +d3).
    positions = {D3_LABEL.name: (D3_LABEL.position[0], D3_LABEL.position[1], d3 / 2)}
    specs = [
        replace(
            spec,
            text=texts.get(spec.name, spec.text),
            position=positions.get(spec.name, spec.position),
        )
        if spec.name in texts
        else spec
        for spec in PRIORITY
    ]
    labels = [(spec, poses[spec.frame if spec.frame is not None else 0]) for spec in specs]
    if singular is not None:
        labels.append((replace(SINGULAR_LABEL, text=singular), poses[4]))
    return tuple(layout(labels))


def leader_segments(placed: tuple[PlacedLabel, ...]) -> tuple[np.ndarray, ...]:
    """For each frame R0…R4, (n, 2, 3) segments in that frame from each of its moved
    labels' point to where it is drawn: a leader moves with its frame, and is written again
    only when its label moves in the frame."""
    moved: list[list[tuple[tuple[float, ...], tuple[float, ...]]]] = [[] for _ in FRAME_NAMES]
    for p in placed:
        if float(np.linalg.norm(p.drawn - p.point)) > 1e-6:
            moved[p.spec.frame or 0].append((p.spec.position, p.position))
    return tuple(np.array(m, dtype=np.float32).reshape(-1, 2, 3) for m in moved)
