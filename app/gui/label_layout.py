"""Labels that never overlap: a label's box on the canvas, and where each of a list of
labels is drawn so that no two of them overlap.

viser draws a label as a screen-size text box whose ``anchor`` point sits on the label's
position. At the tab's camera (:data:`CAMERA`) each label's point is projected onto the
canvas and its box estimated (the text's width in Liberation Sans, the font Chromium uses
for the label font stack here, padded as viser pads it). The labels are then placed one by
one (:func:`layout`), in priority order: each takes the first of its candidate places that
overlaps no label placed before and stays inside the canvas (a label whose point is off the
canvas stays off it): its own place first, then its box turned around the point, then
further and further away along eight directions of the screen, each place snapped to a grid
of the label's frame. The rule holds at every pose (a place is always found or, failing
that, the least overlapping one), for the camera the tab starts with and the 1440 × 900
layout; a student who turns the camera sees the same places from another side.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, replace
from functools import cached_property, lru_cache
from typing import Literal

import numpy as np

Anchor = Literal[
    "top-left",
    "top-center",
    "top-right",
    "center-left",
    "center-center",
    "center-right",
    "bottom-left",
    "bottom-center",
    "bottom-right",
]


@dataclass(frozen=True)
class Camera:
    """The tab's starting camera (viser's default vertical field of view) and the canvas
    the layout is computed for (CSS px): 1440 × 900 less the two docked panels."""

    position: tuple[float, float, float] = (0.55, -1.05, 0.45)
    look_at: tuple[float, float, float] = (0.3, 0.0, -0.12)
    up: tuple[float, float, float] = (0.0, 0.0, 1.0)
    fov_y: float = math.radians(75.0)
    width: int = 462
    height: int = 900

    @cached_property
    def _basis(self) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        forward = np.subtract(self.look_at, self.position).astype(float)
        forward /= np.linalg.norm(forward)
        right = np.cross(forward, self.up)
        right /= np.linalg.norm(right)
        return forward, right, np.cross(right, forward)

    def basis(self) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """The camera's forward, right and up unit vectors."""
        return self._basis

    def project(self, point: np.ndarray) -> tuple[float, float, float]:
        """Canvas pixel (x right, y down) and depth of a world point, as three.js projects it."""
        forward, right, up = self.basis()
        d = np.asarray(point, dtype=float) - np.asarray(self.position)
        depth = float(d @ forward)
        t = math.tan(self.fov_y / 2)
        x = self.width / 2 * (1 + float(d @ right) / (depth * t * self.width / self.height))
        y = self.height / 2 * (1 - float(d @ up) / (depth * t))
        return x, y, depth

    def project_many(self, points: np.ndarray) -> np.ndarray:
        """:meth:`project` for n world points (n × 3): n rows of (x, y, depth)."""
        forward, right, up = self.basis()
        d = np.asarray(points, dtype=float) - np.asarray(self.position)
        depth = d @ forward
        t = math.tan(self.fov_y / 2)
        x = self.width / 2 * (1 + (d @ right) / (depth * t * self.width / self.height))
        y = self.height / 2 * (1 - (d @ up) / (depth * t))
        return np.column_stack([x, y, depth])

    def metres_per_px(self, depth: np.ndarray) -> np.ndarray:
        """World length of one canvas pixel at each ``depth`` in front of the camera."""
        return 2 * depth * math.tan(self.fov_y / 2) / self.height


CAMERA = Camera()


@dataclass(frozen=True)
class LabelSpec:
    """One label of the scene: where it hangs and how it is drawn (a screen-size label of
    12 × ``scale`` CSS px, its box's ``anchor`` point on ``position``)."""

    name: str  # scene node name
    frame: int | None  # the frame it hangs in (R0…R4: 0…4), None: the world
    text: str
    position: tuple[float, float, float]  # m, in that frame
    anchor: Anchor
    scale: float  # viser's font_screen_scale


# ---- a label's box -----------------------------------------------------------------------
EM_PX = 12.0  # CSS px per em at font_screen_scale 1
PADDING = 0.2  # of the line height, around the text block
LINE_EM = (1854 + 434) / 2048  # Liberation Sans: ascent + descent of its hhea table
#: Liberation Sans's advance widths (em), by groups of characters; others count as 0.6 em.
_ADVANCES = {
    "'": 0.191,
    "ijl": 0.222,
    "|": 0.26,
    " !,./:;I[\\]ft·": 0.278,
    "()-`r²{}": 0.333,
    '"': 0.355,
    "₀₁₂₃₄": 0.365,
    "*": 0.389,
    "^": 0.469,
    "Jcksvxyz": 0.5,
    "#$0123456789?L_abdeghnopquθ": 0.556,
    "α": 0.578,
    "+<=>~−": 0.584,
    "FTZ": 0.611,
    "&ABEKPSVXY": 0.667,
    "π": 0.69,
    "CDHNRUw": 0.722,
    "GOQ": 0.778,
    "Mm": 0.833,
    "%": 0.889,
    "W": 0.944,
    "@": 1.015,
}
ADVANCE: dict[str, float] = {c: w for chars, w in _ADVANCES.items() for c in chars}
#: Two boxes are kept at least this far apart (CSS px), and this far inside the canvas.
GAP_PX = 3.0
#: The grid (m, in the label's frame) a label moved away from its point is snapped to:
#: about 5 px here, less than the smallest step away (:data:`STEPS_PX`).
SNAP_M = 0.01
#: How far a label may be moved from its point (CSS px), in steps, and in which directions
#: of the screen (right, then round).
STEPS_PX = (12.0, 24.0, 38.0, 54.0, 72.0)
DIRECTIONS = tuple((math.cos(k * math.pi / 4), -math.sin(k * math.pi / 4)) for k in range(8))
_ANCHORS: tuple[Anchor, ...] = (
    "center-left",
    "bottom-left",
    "bottom-center",
    "bottom-right",
    "center-right",
    "top-right",
    "top-center",
    "top-left",
)


def box_size(spec: LabelSpec) -> tuple[float, float]:
    """Width and height (CSS px) of a label's padded box."""
    return _text_box(spec.text, spec.scale)


@lru_cache(maxsize=1024)
def _text_box(text: str, scale: float) -> tuple[float, float]:
    size = EM_PX * scale
    lines = text.split("\n")
    line = LINE_EM * size
    width = max(sum(ADVANCE.get(c, 0.6) for c in row) for row in lines) * size
    return width + PADDING * line, line * len(lines) + PADDING * line


def box_at(spec: LabelSpec, x: float, y: float, anchor: Anchor) -> np.ndarray:
    """(left, top, right, bottom) of the label's box with its ``anchor`` point at (x, y)."""
    w, h = box_size(spec)
    vertical, horizontal = anchor.split("-")
    left = x - {"left": 0.0, "center": w / 2, "right": w}[horizontal]
    top = y - {"top": 0.0, "center": h / 2, "bottom": h}[vertical]
    return np.array([left, top, left + w, top + h])


@dataclass(frozen=True)
class PlacedLabel:
    """A label as drawn: its spec (text and anchor as shown), its position in its frame,
    the world point it names and the world point it is drawn at."""

    spec: LabelSpec
    position: tuple[float, float, float]
    point: np.ndarray
    drawn: np.ndarray


#: The places tried beyond a label's own point: (offset x, offset y) in px, with the anchor
#: that turns the box away from the point.
_STEP_OFFSETS = np.array([(step * dx, step * dy) for step in STEPS_PX for dx, dy in DIRECTIONS])
_STEP_ANCHORS: tuple[Anchor, ...] = _ANCHORS * len(STEPS_PX)
#: Where each anchor puts the box's left and top, in box widths and heights.
_ANCHOR_SHIFT = {
    a: (
        {"left": 0.0, "center": 0.5, "right": 1.0}[a.split("-")[1]],
        {"top": 0.0, "center": 0.5, "bottom": 1.0}[a.split("-")[0]],
    )
    for a in (*_ANCHORS, "center-center")
}


@lru_cache(maxsize=16)
def _places(anchor: Anchor) -> tuple[tuple[Anchor, ...], np.ndarray, np.ndarray]:
    """The anchors, the offsets (px) and the anchors' box shifts of the places tried for a
    label of this ``anchor``, nearest first: its own place, its box turned around the
    point, then further and further along eight directions."""
    around = (anchor, *(a for a in _ANCHORS if a != anchor))
    anchors = around + _STEP_ANCHORS
    offsets = np.vstack([np.zeros((len(around), 2)), _STEP_OFFSETS])
    return anchors, offsets, np.array([_ANCHOR_SHIFT[a] for a in anchors])


def _overlaps(boxes: np.ndarray, placed: np.ndarray) -> np.ndarray:
    """Total overlap area of each of ``boxes`` (grown by the gap) with ``placed``."""
    if placed.size == 0:
        return np.zeros(len(boxes))
    w = np.minimum(boxes[:, None, 2] + GAP_PX, placed[None, :, 2]) - np.maximum(
        boxes[:, None, 0] - GAP_PX, placed[None, :, 0]
    )
    h = np.minimum(boxes[:, None, 3] + GAP_PX, placed[None, :, 3]) - np.maximum(
        boxes[:, None, 1] - GAP_PX, placed[None, :, 1]
    )
    return (np.clip(w, 0, None) * np.clip(h, 0, None)).sum(axis=1)


def _free(box: np.ndarray, placed: list[tuple[float, float, float, float]]) -> bool:
    """Whether ``box`` (grown by the gap) overlaps none of ``placed``."""
    left, top, right, bottom = (float(v) for v in box)
    return all(
        left - GAP_PX >= r or right + GAP_PX <= lft or top - GAP_PX >= b or bottom + GAP_PX <= t
        for lft, t, r, b in placed
    )


def _outside(boxes: np.ndarray, camera: Camera) -> np.ndarray:
    """How far (px) each box reaches outside the canvas less the gap."""
    return (
        np.clip(GAP_PX - boxes[:, 0], 0, None)
        + np.clip(GAP_PX - boxes[:, 1], 0, None)
        + np.clip(boxes[:, 2] - camera.width + GAP_PX, 0, None)
        + np.clip(boxes[:, 3] - camera.height + GAP_PX, 0, None)
    )


@dataclass(frozen=True)
class _Places:
    """Every place tried for each of n labels moved away from its point (:func:`_places`),
    in rows: the anchor, the label's position in its frame (snapped to :data:`SNAP_M`) and
    the (left, top, right, bottom) box drawn where that position projects. The places of
    label i are the rows ``starts[i]:starts[i + 1]``."""

    anchors: tuple[Anchor, ...]
    locals: np.ndarray
    boxes: np.ndarray
    outside: np.ndarray
    starts: np.ndarray


@lru_cache(maxsize=16)
def _stacked_places(
    anchors: tuple[Anchor, ...],
) -> tuple[tuple[Anchor, ...], np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """The places of :func:`_places` for labels of these ``anchors``, stacked: each row's
    anchor, offset and box shift, the label it is a place of, and where each label's rows
    start (the same for every pose of the scene)."""
    places = [_places(anchor) for anchor in anchors]
    counts = np.array([len(tried) for tried, _, _ in places])
    return (
        tuple(a for tried, _, _ in places for a in tried),
        np.vstack([offsets for _, offsets, _ in places]),
        np.vstack([shift for _, _, shift in places]),
        np.repeat(np.arange(len(anchors)), counts),
        np.concatenate([[0], np.cumsum(counts)]),
    )


def _all_places(
    specs: list[LabelSpec],
    pixels: np.ndarray,
    rotations: np.ndarray,
    origins: np.ndarray,
    own: np.ndarray,
    sizes: np.ndarray,
    camera: Camera,
) -> _Places:
    """The places of :class:`_Places` for every label at once (a few array operations for
    the whole scene, rather than a few for each label moved). A place is snapped to a grid
    of the label's frame, and its box drawn where the snapped point projects: the arm's
    small moves then leave the label where it was (one message less to every tab), and no
    box overlaps."""
    anchors, offsets, shifts, label, starts = _stacked_places(tuple(s.anchor for s in specs))
    xy = pixels[label, :2]
    corner = xy + offsets - shifts * sizes[label]
    _, right, up = camera.basis()
    # Each place's step on the screen, in metres at the label's depth, then in its frame.
    steps = camera.metres_per_px(pixels[label, 2])[:, None] * (
        offsets[:, :1] * right[None, :] - offsets[:, 1:] * up[None, :]
    )
    rotation = rotations[label]
    snapped = np.round(np.einsum("kj,kji->ki", steps, rotation) / SNAP_M) * SNAP_M
    positions = own[label] + snapped
    drawn = np.einsum("kij,kj->ki", rotation, positions) + origins[label]
    projected = camera.project_many(drawn)[:, :2]
    corner = corner + projected - (xy + offsets)
    boxes = np.hstack([corner, corner + sizes[label]])
    return _Places(anchors, positions, boxes, _outside(boxes, camera), starts)


def _moved(
    places: _Places, i: int, placed: list[tuple[float, float, float, float]], on_canvas: bool
) -> tuple[Anchor, list[float], np.ndarray]:
    """The anchor, the box and the position in its frame of label i moved away from its
    point: the first of its places (:func:`_all_places`) that is free, or the least
    overlapping one."""
    rows = slice(int(places.starts[i]), int(places.starts[i + 1]))
    boxes = places.boxes[rows]
    cost = _overlaps(boxes, np.array(placed).reshape(-1, 4))
    if on_canvas:
        cost = cost + 1e3 * places.outside[rows]
    free = np.flatnonzero(cost == 0.0)
    k = int(free[0]) if free.size else int(np.argmin(cost))
    return places.anchors[rows.start + k], boxes[k].tolist(), places.locals[rows.start + k]


def layout(
    labels: list[tuple[LabelSpec, np.ndarray]], camera: Camera = CAMERA
) -> list[PlacedLabel]:
    """Each label placed (see the module's docstring); ``labels`` in priority order, each
    with the pose in R0 (a 4 × 4 matrix) of the frame it hangs in."""
    specs = [spec for spec, _ in labels]
    poses = np.array([pose for _, pose in labels], dtype=float)
    rotations, origins = poses[:, :3, :3], poses[:, :3, 3]
    positions = np.array([spec.position for spec in specs], dtype=float)
    points = np.einsum("nij,nj->ni", rotations, positions) + origins
    # To the millimetre (0.6 px here): a small move of the arm rewrites no label that stays
    # in its own place.
    own_locals = np.round(positions, 3)
    own_drawn = np.einsum("nij,nj->ni", rotations, own_locals) + origins
    pixels = camera.project_many(points)
    size = np.array([box_size(spec) for spec in specs])
    shift = np.array([_ANCHOR_SHIFT[spec.anchor] for spec in specs])
    corner = pixels[:, :2] - shift * size
    own_boxes = np.hstack([corner, corner + size]).tolist()
    places: _Places | None = None
    placed: list[tuple[float, float, float, float]] = []
    out = []
    for i, (spec, (x, y, _depth), own) in enumerate(
        zip(specs, pixels.tolist(), own_boxes, strict=True)
    ):
        # A point off the canvas keeps its label off it too (not pinned to the edge, where
        # it would name nothing), but out of the others' way.
        on_canvas = 0 <= x <= camera.width and 0 <= y <= camera.height
        inside = (
            min(own[0], own[1]) >= GAP_PX
            and own[2] <= camera.width - GAP_PX
            and own[3] <= camera.height - GAP_PX
        )
        if _free(own, placed) and (inside or not on_canvas):
            anchor, box, local, drawn = spec.anchor, own, own_locals[i], own_drawn[i]
        else:  # a label in the way of one placed before, or cut by the canvas's edge
            if places is None:  # once for the scene, the first time a label is moved
                places = _all_places(specs, pixels, rotations, origins, own_locals, size, camera)
            anchor, box, local = _moved(places, i, placed, on_canvas)
            drawn = rotations[i] @ local + origins[i]
        placed.append((box[0], box[1], box[2], box[3]))
        out.append(
            PlacedLabel(
                spec if anchor == spec.anchor else replace(spec, anchor=anchor),
                (float(local[0]), float(local[1]), float(local[2])),
                points[i],
                drawn,
            )
        )
    return out
