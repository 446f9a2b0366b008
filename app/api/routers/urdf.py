"""``GET /api/robot/urdf``: the exercise's robot as a URDF (see :mod:`models.urdf`)."""

from __future__ import annotations

from typing import Annotated

from fastapi import APIRouter, Query
from fastapi.responses import Response

from app.requests import ParamsQuery
from models.urdf import urdf

router = APIRouter(prefix="/api", tags=["robot"])


@router.get(
    "/robot/urdf",
    response_class=Response,
    responses={200: {"content": {"application/xml": {"schema": {"type": "string"}}}}},
)
def robot_urdf(query: Annotated[ParamsQuery, Query()]) -> Response:
    """Return the URDF (XML) of the exercise's robot.

    Joints θ1, θ2, d3, θ4 with the i600's position and speed limits, point masses m1, m2,
    m3, body 4 massless with I4, the DH frames R1…R3 and the gripper centre ``E`` as links.
    Any parameter (SI) may be overridden in the query, e.g. ``?m3=3.5&a1=0.3``; URDF holds
    no gravity, so ``g`` only appears in a comment.
    """
    return Response(
        urdf(query.overrides()),
        media_type="application/xml",
        headers={"content-disposition": 'inline; filename="cobra_i600.urdf"'},
    )
