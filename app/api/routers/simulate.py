"""``POST /api/simulate``: run the dynamic model (free, torque, control, statics, resolved rate).

Each run is bounded by its CPU budget (:mod:`models.simulation.budget`) and runs in a worker
process of the fair scheduler (:mod:`app.api.heavy`), within the client's share; a client
that leaves stops its run (its worker is stopped), and after :func:`stop_all_runs` every run
answers at once as cancelled.
"""

from __future__ import annotations

import threading
from typing import Any

from fastapi import APIRouter, Request

from app.api import heavy
from app.api.bodies import BoundedJSONRoute
from app.requests import MAX_DURATION, MAX_SAMPLES, SimulateRequest
from models.simulation.budget import DEFAULT_CPU_SECONDS

router = APIRouter(prefix="/api", tags=["simulation"], route_class=BoundedJSONRoute)

#: Set by :func:`stop_all_runs`: every later run stops at once.
_STOPPING = threading.Event()


def stop_all_runs() -> None:
    """Stop every later simulation (``completed: false``, reason ``"cancelled"``); the runs
    in progress are stopped with the worker pool when the server stops."""
    _STOPPING.set()


@router.post(
    "/simulate",
    responses=heavy.RESPONSES,
    description=(
        "Simulate the arm from (q0, qd0) for `duration` s (at most "
        f"{MAX_DURATION:g} s, at most {MAX_SAMPLES} samples): returns t, q, qd, qdd, tau, "
        "tau_terms, tau_stop, T, V, the integration report and the scenario's own fields, "
        f"in SI. Each run may use {DEFAULT_CPU_SECONDS:g} s of CPU: past it, or when the "
        "state diverges, the answer is a 200 with `integration.completed: false`, "
        "`integration.t_reached` and `integration.stopped` (reason and what to change)."
    ),
)
async def simulate(body: SimulateRequest, request: Request) -> Any:
    job = (body.model_dump(exclude_unset=True), _STOPPING.is_set())
    return await heavy.run_job(request, "simulate", job, heavy.SIMULATE_CPU_S)
