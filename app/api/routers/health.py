"""``GET /api/health``: 200 ``{"status": "ok"}`` once warm, 503 ``{"status": "starting"}``
before, and 503 ``{"status": "down", "reason": …}`` while students cannot connect (the GUI
process is being restarted). It never waits for the heavy work (answered in the event loop,
not in a thread of the pool that the heavy requests may hold)."""

from __future__ import annotations

import functools
from importlib.metadata import PackageNotFoundError, version
from typing import Annotated

from fastapi import APIRouter, Depends, Response

from app.api.schemas import Health
from app.server.readiness import WarmUp, current

router = APIRouter(prefix="/api", tags=["health"])


@functools.cache
def _version() -> str:
    try:
        return version("scara-lab")
    except PackageNotFoundError:
        return "unknown"


@router.get(
    "/health",
    response_model=Health,
    response_model_exclude_none=True,
    responses={
        503: {
            "model": Health,
            "description": 'still warming up: status "starting"; students cannot connect '
            'now: "down", with the reason',
        }
    },
)
async def health(response: Response, warm_up: Annotated[WarmUp, Depends(current)]) -> Health:
    """ "ok" (200) once the derivation and the answer checker are warm, "starting" (503)
    until then: the first request after "ok" is answered at full speed. "down" (503) with
    a ``reason`` when students cannot connect although it warmed up (the GUI process is
    being restarted)."""
    if not warm_up.ready:
        response.status_code = 503
        return Health(status="starting", version=_version())
    reason = warm_up.problem()
    if reason is not None:
        response.status_code = 503
        return Health(status="down", version=_version(), reason=reason)
    return Health(status="ok", version=_version())
