"""Display units, in one place: SI inside, degrees and millimetres where a person reads or
types (θ1, θ2, θ4 in °, d3 in mm), and the labels that say so.

>>> to_display(0, math.pi / 2), to_display(2, 0.1)
(90.0, 100.0)
>>> JOINT_LABELS
('θ1 (°)', 'θ2 (°)', 'd3 (mm)', 'θ4 (°)')
"""

from __future__ import annotations

import math

import numpy as np
import numpy.typing as npt

from models.derivation.robot import JOINTS

#: Display factor of each joint (SI → °, °, mm, °), for arrays of shape (..., 4).
DISPLAY_FACTORS: npt.NDArray[np.float64] = np.array(
    [1000.0 if j.kind == "prismatic" else 180.0 / math.pi for j in JOINTS]
)
#: The unit a person reads for each joint's value, speed and acceleration.
JOINT_UNITS: tuple[str, ...] = tuple("mm" if j.kind == "prismatic" else "°" for j in JOINTS)
SPEED_UNITS: tuple[str, ...] = tuple(f"{u}/s" for u in JOINT_UNITS)
ACC_UNITS: tuple[str, ...] = tuple(f"{u}/s²" for u in JOINT_UNITS)
#: Units of τ's entries, joint by joint (d3 is prismatic: a force).
TAU_UNITS: tuple[str, ...] = tuple("N" if j.kind == "prismatic" else "N·m" for j in JOINTS)

_NAMES = ("θ1", "θ2", "d3", "θ4")
_DOT = ("θ̇1", "θ̇2", "ḋ3", "θ̇4")
_DDOT = ("θ̈1", "θ̈2", "d̈3", "θ̈4")
#: The joints as the course writes them, by their name in :data:`models.derivation.robot.JOINTS`.
JOINT_NAMES: dict[str, str] = {j.name: n for j, n in zip(JOINTS, _NAMES, strict=True)}
#: Labels with units, as the sliders, plots and legends show them.
JOINT_LABELS: tuple[str, ...] = tuple(
    f"{n} ({u})" for n, u in zip(_NAMES, JOINT_UNITS, strict=True)
)
SPEED_LABELS: tuple[str, ...] = tuple(f"{n} ({u})" for n, u in zip(_DOT, SPEED_UNITS, strict=True))
ACC_LABELS: tuple[str, ...] = tuple(f"{n} ({u})" for n, u in zip(_DDOT, ACC_UNITS, strict=True))
#: The four terms of τ (in :data:`models.numeric.evaluate.TAU_TERMS` order), as plots'
#: legends write them.
TAU_TERM_SYMBOLS: dict[str, str] = {
    "inertial": "H q̈",
    "centrifugal": "B [q̇²]",
    "coriolis": "C [q̇q̇]",
    "gravity": "G",
}
#: τ's entries with their units.
TAU_LABELS: tuple[str, ...] = tuple(f"τ{i + 1} ({u})" for i, u in enumerate(TAU_UNITS))


def to_display(joint_index: int, value_si: float) -> float:
    """SI (rad, m) to what a person reads (degrees, millimetres)."""
    return value_si * 1000 if JOINTS[joint_index].kind == "prismatic" else math.degrees(value_si)


def to_si(joint_index: int, value: float) -> float:
    """What a person typed (degrees, millimetres) to SI (rad, m)."""
    return value / 1000 if JOINTS[joint_index].kind == "prismatic" else math.radians(value)


def joint_text(joint_index: int, value_si: float, digits: int = 1) -> str:
    """One joint value as a person reads it, with its unit: ``"30.0°"``, ``"100.0 mm"``.

    A value that rounds to zero reads as zero, not as a negative zero."""
    shown = round(to_display(joint_index, value_si), digits) + 0.0
    unit = JOINT_UNITS[joint_index]
    return f"{shown:.{digits}f}{'' if unit == '°' else ' '}{unit}"
