"""The exercise's figure, drawn from the model: the arm and its frames R0…R4 as an SVG.

The exam refers to a figure ("présenté ci-dessous", "la figure précédente") that the app
draws from the DH model itself: the origins O0…O4 and the axes x, y, z of each frame come
from the elementary transforms of :func:`models.evaluate` at one pose, seen in the 3-D
view's direction (an orthographic projection). Nothing is drawn by hand but the base.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from functools import lru_cache

import numpy as np

from app.html.typeset import text as esc
from app.i18n import t
from models import evaluate

#: The pose drawn (θ1, θ2 in rad, d3 in m, θ4 in rad): elbow bent, quill half down.
POSE = (math.radians(25.0), math.radians(55.0), 0.12, 0.0)
#: Where the schematic is seen from: in front of the arm and above it.
_EYE = np.array([0.35, -1.1, 0.55])
_TARGET = np.array([0.3, 0.0, -0.12])
AXIS_M = 0.08  # length of each frame's axes, m
_AXIS_RGB = ("#d62728", "#2ca02c", "#1f5fd6")  # x, y, z as in the scene
WIDTH, HEIGHT = 560, 380


def _projection() -> tuple[np.ndarray, np.ndarray]:
    """The screen's right and up vectors for the view direction."""
    forward = _TARGET - _EYE
    forward = forward / np.linalg.norm(forward)
    right = np.cross(forward, (0.0, 0.0, 1.0))
    right = right / np.linalg.norm(right)
    up = np.cross(right, forward)
    return right, up


def frames(q: tuple[float, float, float, float] = POSE) -> list[np.ndarray]:
    """Compose the frames of the figure from the model's elementary transforms.

    Parameters
    ----------
    q : tuple of 4 floats
        θ1, θ2 (rad), d3 (m), θ4 (rad).

    Returns
    -------
    list of ndarray, shape (4, 4)
        ⁰T_i for i = 0…4.
    """
    A = np.asarray(evaluate(list(q))["A"], dtype=float)
    out = [np.eye(4)]
    for a in A:
        out.append(out[-1] @ a)
    return out


_ARROW_DEFS = (
    '<defs><marker id="scara-arrow" viewBox="0 0 10 10" refX="9" refY="5" '
    'markerWidth="5" markerHeight="5" orient="auto-start-reverse">'
    '<path d="M0,0 L10,5 L0,10 z" fill="context-stroke"/></marker></defs>'
)
#: The base drawn under O0 (m): a post from z = -0.2 to the origin.
_BASE = (np.array([0.0, 0.0, -0.2]), np.array([0.0, 0.0, 0.0]))
#: Space kept around the drawing (px).
_MARGIN = 46.0


@dataclass(frozen=True)
class _Screen:
    """The orthographic projection that fits ``points`` (m) in the figure (px)."""

    right: np.ndarray
    up: np.ndarray
    lo: np.ndarray
    hi: np.ndarray
    scale: float

    @classmethod
    def fitting(cls, points: list[np.ndarray]) -> _Screen:
        right, up = _projection()
        xy = np.array([[p @ right, p @ up] for p in points])
        lo, hi = xy.min(axis=0), xy.max(axis=0)
        span = hi - lo
        scale = min((WIDTH - 2 * _MARGIN) / span[0], (HEIGHT - 2 * _MARGIN) / span[1])
        return cls(right, up, lo, hi, float(scale))

    def __call__(self, p: np.ndarray) -> tuple[float, float]:
        x = (p @ self.right - self.lo[0]) * self.scale + _MARGIN
        y = (self.hi[1] - p @ self.up) * self.scale + _MARGIN
        return round(float(x), 1), round(float(y), 1)


@dataclass
class _Spots:
    """Where labels and origins are on the figure, to keep each new label off them."""

    placed: list[tuple[float, float]]

    def free(
        self, x: float, y: float, radius: float, prefer: tuple[float, float]
    ) -> tuple[float, float]:
        """The point at ``radius`` around (x, y) farthest from every spot taken so far,
        ``prefer`` (a direction) winning ties; it is taken."""
        best, best_score = (x, y), -1.0
        for k in range(16):
            a = 2 * math.pi * k / 16
            cx, cy = x + radius * math.cos(a), y + radius * math.sin(a)
            room = min(math.hypot(cx - px, cy - py) for px, py in self.placed)
            score = room + 4.0 * (math.cos(a) * prefer[0] + math.sin(a) * prefer[1])
            if score > best_score:
                best, best_score = (round(cx, 1), round(cy, 1)), score
        self.placed.append(best)
        return best


def _arm_svg(screen: _Screen, origins: list[np.ndarray]) -> list[str]:
    """The base, then the links: O0→O1 (a1), O1→O2 (a2), O2→O3 (d3 along z2), O3→O4 (d4)."""
    (bx0, by0), (bx1, by1) = screen(_BASE[0]), screen(_BASE[1])
    parts = [
        f'<line x1="{bx0}" y1="{by0}" x2="{bx1}" y2="{by1}" stroke="#777" stroke-width="18" '
        'stroke-linecap="round"/>'
    ]
    for a, b, w in zip(origins[:-1], origins[1:], (12, 10, 6, 4), strict=True):
        (x1, y1), (x2, y2) = screen(a), screen(b)
        parts.append(
            f'<line x1="{x1}" y1="{y1}" x2="{x2}" y2="{y2}" stroke="#b8bcc4" '
            f'stroke-width="{w}" stroke-linecap="round"/>'
        )
    return parts


def _axes_svg(screen: _Screen, T: list[np.ndarray], spots: _Spots) -> list[str]:
    """Each frame's x, y, z arrows (their middles taken), then their names where free."""
    parts = []
    for f in T:
        ox, oy = screen(f[:3, 3])
        for k in range(3):
            tx, ty = screen(f[:3, 3] + AXIS_M * f[:3, k])
            parts.append(
                f'<line x1="{ox}" y1="{oy}" x2="{tx}" y2="{ty}" stroke="{_AXIS_RGB[k]}" '
                'stroke-width="2" marker-end="url(#scara-arrow)"/>'
            )
            spots.placed.append(((ox + tx) / 2, (oy + ty) / 2))
    for i, f in enumerate(T):
        ox, oy = screen(f[:3, 3])
        for k, name in enumerate("xyz"):
            tx, ty = screen(f[:3, 3] + AXIS_M * f[:3, k])
            norm = math.hypot(tx - ox, ty - oy) or 1.0
            lx, ly = spots.free(tx, ty, 9.0, ((tx - ox) / norm, (ty - oy) / norm))
            parts.append(
                f'<text x="{lx}" y="{ly}" font-size="12" fill="{_AXIS_RGB[k]}" '
                f'text-anchor="middle" dominant-baseline="middle" font-style="italic">'
                f'{name}<tspan font-size="9" baseline-shift="sub">{i}</tspan></text>'
            )
    return parts


def _frame_names_svg(screen: _Screen, T: list[np.ndarray], spots: _Spots) -> list[str]:
    """Each frame's name, with a leader line, where no other label is (R3 and R4 are 20 mm
    apart)."""
    parts = []
    for i, f in enumerate(T):
        ox, oy = screen(f[:3, 3])
        lx, ly = spots.free(ox, oy, 38.0, (0.0, 1.0))
        parts.append(
            f'<circle cx="{ox}" cy="{oy}" r="2.5" fill="#222"/>'
            f'<line x1="{ox}" y1="{oy}" x2="{lx}" y2="{ly}" stroke="#999" stroke-width="0.8"/>'
            f'<text x="{lx}" y="{ly}" font-size="12" fill="#222" text-anchor="middle" '
            f'dominant-baseline="middle" paint-order="stroke" stroke="#fff" stroke-width="3">'
            f"R{i} · O{i}{' = E' if i == 4 else ''}</text>"
        )
    return parts


def _caption(lang: str) -> str:
    """The caption: the pose drawn, in degrees and millimetres."""
    t1, t2, d3, t4 = POSE
    degrees = (
        f"θ1 = {math.degrees(t1):.0f}°, θ2 = {math.degrees(t2):.0f}°, "
        f"d3 = {d3 * 1000:.0f} mm, θ4 = {math.degrees(t4):.0f}°"
    )
    return esc(t("figure_caption", lang, pose=degrees))


@lru_cache(maxsize=2)
def arm_figure_svg(lang: str) -> str:
    """Draw the figure of the exercise.

    Parameters
    ----------
    lang : str
        The language of its caption and its text alternative.

    Returns
    -------
    str
        An ``<svg>`` in a ``<figure>`` with its caption: the arm at :data:`POSE` and its
        frames R0…R4, each axis in the scene's colour.
    """
    T = frames()
    origins = [f[:3, 3] for f in T]
    tips = [f[:3, 3] + AXIS_M * f[:3, k] for f in T for k in range(3)]
    screen = _Screen.fitting([*origins, *_BASE, *tips])
    spots = _Spots([screen(p) for p in origins])  # keep labels off the origins
    parts = [
        _ARROW_DEFS,
        *_arm_svg(screen, origins),
        *_axes_svg(screen, T, spots),
        *_frame_names_svg(screen, T, spots),
    ]
    svg = (
        f'<svg xmlns="http://www.w3.org/2000/svg" viewBox="0 0 {WIDTH} {HEIGHT}" '
        f'width="100%" style="max-width:{WIDTH}px" role="img" '
        f'aria-label="{esc(t("figure_alt", lang))}">' + "".join(parts) + "</svg>"
    )
    return (
        '<figure data-testid="arm-figure" style="margin:6px 0;text-align:center">'
        f'{svg}<figcaption style="font-size:0.85em;color:#555">{_caption(lang)}</figcaption>'
        "</figure>"
    )
