"""``GET /api/health``: 200 ``{"status": "ok"}`` once warm, 503 ``{"status": "starting"}``
before."""

from __future__ import annotations

from importlib.metadata import PackageNotFoundError, version
from typing import Annotated

from fastapi import APIRouter, Depends, Response

from app.api.schemas import Health
from app.server.readiness import WarmUp, current

router = APIRouter(prefix="/api", tags=["health"])


def _version() -> str:
    try:
        return version("scara-lab")
    except PackageNotFoundError:
        return "unknown"


@router.get(
    "/health",
    response_model=Health,
    responses={503: {"model": Health, "description": 'still warming up: status "starting"'}},
)
def health(response: Response, warm_up: Annotated[WarmUp, Depends(current)]) -> Health:
    """ "ok" (200) once the derivation and the answer checker are warm, "starting" (503)
    until then: the first request after "ok" is answered at full speed."""
    if not warm_up.ready:
        response.status_code = 503
        return Health(status="starting", version=_version())
    return Health(status="ok", version=_version())
