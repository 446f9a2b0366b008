"""The robot as ``GET /api/robot`` describes it: the DH table, the parameters and the
Cobra i600's limits (SI, with degrees and millimetres for people)."""

from __future__ import annotations

from typing import Any

from app.html import typeset
from app.values.units import to_display
from models.derivation.robot import JOINTS, PARAMETERS, dh_table


def robot_description() -> dict[str, Any]:
    """The exercise's DH table (θ3 = 0), every parameter with unit and default, and the
    joint and speed limits (SI, with degrees and millimetres for people)."""
    rows = []
    for i, row in enumerate(dh_table(), start=1):
        rows.append(
            {
                "i": i,
                **{k: typeset.latex(getattr(row, k)) for k in ("alpha", "a", "theta", "d")},
            }
        )
    joints = []
    for i, j in enumerate(JOINTS):
        joints.append(
            {
                "name": j.name,
                "kind": j.kind,
                "unit": j.unit,
                "lower": j.lower,
                "upper": j.upper,
                "max_speed": j.max_speed,
                "human_unit": "deg" if j.kind == "revolute" else "mm",
                "lower_human": round(to_display(i, j.lower), 6),
                "upper_human": round(to_display(i, j.upper), 6),
                "max_speed_human": round(to_display(i, j.max_speed), 6),
            }
        )
    params = [
        {
            "name": p.name,
            "default": p.default,
            "unit": p.unit,
            "illustrative": p.illustrative,
            "description": p.description,
            "must_be_positive": p.must_be_positive,
            "minimum": p.minimum,
            "maximum": p.maximum,
            "exclusive_minimum": p.exclusive_minimum,
        }
        for p in PARAMETERS.values()
    ]
    return {
        "name": "Adept (Omron) Cobra i600",
        "convention": "standard DH: A_i = Rot_z(θ_i)·Trans_z(d_i)·Trans_x(a_i)·Rot_x(α_i)",
        "dh_table": rows,
        "joints": joints,
        "parameters": params,
    }
