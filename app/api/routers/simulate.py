"""``POST /api/simulate``: run the dynamic model (free, torque, control, statics, resolved rate)."""

from __future__ import annotations

from typing import Any

from fastapi import APIRouter
from fastapi.responses import JSONResponse

from app.requests import MAX_DURATION, MAX_SAMPLES, SimulateRequest
from app.values.simulation import simulate as run

router = APIRouter(prefix="/api", tags=["simulation"])


@router.post(
    "/simulate",
    description=(
        "Simulate the arm from (q0, qd0) for `duration` s (at most "
        f"{MAX_DURATION:g} s, at most {MAX_SAMPLES} samples): returns t, q, qd, qdd, tau, "
        "tau_terms, T, V, the integration report and the scenario's own fields, in SI."
    ),
)
def simulate(request: SimulateRequest) -> Any:
    return JSONResponse(run(request))
