"""``POST /api/simulate``: run the dynamic model (free, torque, control, statics, resolved rate)."""

from __future__ import annotations

from typing import Any

from fastapi import APIRouter, Request

from app.api import heavy
from app.api.bodies import BoundedJSONRoute
from app.requests import MAX_DURATION, MAX_SAMPLES, SimulateRequest

router = APIRouter(prefix="/api", tags=["simulation"], route_class=BoundedJSONRoute)


@router.post(
    "/simulate",
    responses=heavy.RESPONSES,
    description=(
        "Simulate the arm from (q0, qd0) for `duration` s (at most "
        f"{MAX_DURATION:g} s, at most {MAX_SAMPLES} samples): returns t, q, qd, qdd, tau, "
        "tau_terms, T, V, the integration report and the scenario's own fields, in SI."
    ),
)
async def simulate(request: SimulateRequest, http: Request) -> Any:
    # In a worker process, within the client's fair share (app.api.heavy).
    job = (request.model_dump(exclude_unset=True),)
    return await heavy.run_job(http, "simulate", job, heavy.SIMULATE_CPU_S)
