"""``POST /api/panels`` and ``POST /api/panels/batch``."""

from __future__ import annotations

from typing import Any

from fastapi import APIRouter
from fastapi.responses import JSONResponse

from app.api.schemas import PanelResponse
from app.requests import MAX_BATCH, PanelBatch, PanelRequest
from app.values.panels import numbers

router = APIRouter(prefix="/api", tags=["panels"])


@router.post("/panels", response_model=PanelResponse)
def panels(request: PanelRequest) -> Any:
    """Every numeric panel value at one state (SI): the fields of ``models.evaluate``."""
    return JSONResponse(numbers(request.to_state()))


@router.post(
    "/panels/batch",
    response_model=list[PanelResponse],
    description=f"The same for a list of states, at most {MAX_BATCH:,} long.",
)
def panels_batch(requests: PanelBatch) -> Any:
    return JSONResponse([numbers(r.to_state()) for r in requests])
