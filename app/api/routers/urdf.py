"""``GET /api/robot/urdf``: the exercise's robot as a URDF (see :mod:`models.urdf`)."""

from __future__ import annotations

import html
import math
import re
from typing import Any

from fastapi import APIRouter, Request
from fastapi.responses import JSONResponse, Response
from pydantic import ValidationError

from app.requests import Params
from models.derivation.robot import PARAMETERS
from models.urdf import urdf

router = APIRouter(prefix="/api", tags=["robot"])

_QUERY = [
    {
        "name": name,
        "in": "query",
        "required": False,
        "description": f"{p.description}, {p.unit} (default {p.default:g}"
        + (", illustrative)" if p.illustrative else ")"),
        "schema": {"type": "number"},
    }
    for name, p in PARAMETERS.items()
]


#: A number as the query may write it: ASCII digits only, an optional sign, point, exponent.
_NUMBER = re.compile(r"[+-]?(?:[0-9]+(?:\.[0-9]*)?|\.[0-9]+)(?:[eE][+-]?[0-9]+)?", re.ASCII)


def _error(name: str, message: str) -> JSONResponse:
    """A 422 naming the query parameter; the text it echoes is escaped as everywhere."""
    loc = html.escape(name[:40], quote=True)
    body = {"loc": ["query", loc], "msg": html.escape(message, quote=False), "type": "value_error"}
    return JSONResponse({"detail": [body]}, status_code=422)


@router.get(
    "/robot/urdf",
    response_class=Response,
    openapi_extra={
        "parameters": _QUERY,
        "responses": {"200": {"content": {"application/xml": {"schema": {"type": "string"}}}}},
    },
)
def robot_urdf(request: Request) -> Any:
    """The URDF (XML) of the exercise's robot: joints θ1, θ2, d3, θ4 with the i600's position
    and speed limits, point masses m1, m2, m3, body 4 massless with I4, the DH frames R1…R3
    and the gripper centre ``E`` as links. Any parameter (SI) may be overridden in the query,
    e.g. ``?m3=3.5&a1=0.3``; URDF holds no gravity, so ``g`` only appears in a comment."""
    values: dict[str, float] = {}
    for name, text in request.query_params.multi_items():
        if name not in PARAMETERS:
            return _error(name, f"unknown parameter {name!r:.40}; known: {', '.join(PARAMETERS)}")
        if not _NUMBER.fullmatch(text):  # not float(): it reads "١" and full-width digits
            return _error(name, f"{name}: expected a number, got {text!r:.40}")
        value = float(text)
        if not math.isfinite(value):
            return _error(name, f"{name}: must be finite, got {text!r:.40}")
        values[name] = value
    try:
        Params.model_validate(values)  # the API's bounds on each parameter
        xml = urdf(values)
    except ValidationError as exc:
        e = exc.errors()[0]
        name = str(e["loc"][0]) if e.get("loc") else "query"
        return _error(name, f"{name}: {e.get('msg', 'invalid')}")
    except ValueError as exc:
        message = str(exc)
        name = message.split(":", 1)[0].removeprefix("params.")
        return _error(name, message)
    return Response(
        xml,
        media_type="application/xml",
        headers={"content-disposition": 'inline; filename="cobra_i600.urdf"'},
    )
