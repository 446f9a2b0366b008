"""``POST /api/panels`` and ``POST /api/panels/batch``."""

from __future__ import annotations

from typing import Any

from fastapi import APIRouter, Request
from fastapi.responses import JSONResponse
from pydantic import TypeAdapter

from app.api import heavy
from app.api.bodies import BoundedJSONRoute
from app.api.schemas import PanelResponse
from app.requests import MAX_BATCH, PanelBatch, PanelRequest
from app.values.panels import numbers

router = APIRouter(prefix="/api", tags=["panels"], route_class=BoundedJSONRoute)


@router.post("/panels", response_model=PanelResponse)
def panels(request: PanelRequest) -> Any:
    """Every numeric panel value at one state (SI): the fields of ``models.evaluate``."""
    return JSONResponse(numbers(request.to_state()))


_BATCH_SCHEMA = TypeAdapter(PanelBatch).json_schema(ref_template="#/components/schemas/{model}")
_BATCH_SCHEMA.pop("$defs", None)  # PanelRequest and Params are in the components already


@router.post(
    "/panels/batch",
    response_model=list[PanelResponse],
    description=f"The same for a list of states, at most {MAX_BATCH:,} long.",
    responses=heavy.RESPONSES,
    openapi_extra={
        "requestBody": {
            "required": True,
            "content": {"application/json": {"schema": _BATCH_SCHEMA}},
        }
    },
)
async def panels_batch(http: Request) -> Any:
    # The body is read, validated and computed in a worker process, within the client's
    # fair share (app.api.heavy): the main process relays the class's websockets.
    body = await http.body()
    return await heavy.run_job(http, "panels_batch", (body,), heavy.BATCH_CPU_S)
