"""``GET /api/robot``: the DH table, the parameters and the Cobra i600's limits."""

from __future__ import annotations

from typing import Any

from fastapi import APIRouter

from app.values.robot import robot_description

router = APIRouter(prefix="/api", tags=["robot"])


@router.get("/robot")
def robot() -> dict[str, Any]:
    """The exercise's DH table (θ3 = 0), every parameter with unit and default, and the
    joint and speed limits (SI, with degrees and millimetres for people)."""
    return robot_description()
