"""``POST /api/simulate``: run the dynamic model (free, torque, control, statics, resolved rate).

Each run is bounded by its CPU budget (:mod:`models.simulation.budget`) and runs in a worker
thread; while it runs, the request is watched, and a client that leaves stops the run
(the integrator checks the flag every few dozen evaluations).
"""

from __future__ import annotations

import threading
from typing import Any

import anyio
from fastapi import APIRouter, Request
from fastapi.responses import JSONResponse

from app.api.schemas import error_body
from app.requests import MAX_DURATION, MAX_SAMPLES, SimulateRequest
from app.values.simulation import FieldError
from app.values.simulation import simulate as run
from models.simulation.budget import DEFAULT_CPU_SECONDS

router = APIRouter(prefix="/api", tags=["simulation"])

#: How often (s) the request is polled for a client that left.
DISCONNECT_POLL = 0.1
#: Set by :func:`stop_all_runs`: every run in progress, and every later one, stops at once.
_STOPPING = threading.Event()


def stop_all_runs() -> None:
    """Stop every simulation in progress (``completed: false``, reason ``"cancelled"``):
    for a server that shuts down and should not wait for the runs' budgets."""
    _STOPPING.set()


@router.post(
    "/simulate",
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
    cancelled = threading.Event()

    async def watch() -> None:
        while True:
            if await request.is_disconnected():
                cancelled.set()
                return
            await anyio.sleep(DISCONNECT_POLL)

    result: dict[str, Any] = {}
    async with anyio.create_task_group() as tasks:
        tasks.start_soon(watch)
        try:
            result = await anyio.to_thread.run_sync(
                lambda: run(body, lambda: cancelled.is_set() or _STOPPING.is_set())
            )
        except FieldError as exc:
            return JSONResponse(error_body(exc.field, str(exc)), status_code=422)
        finally:
            tasks.cancel_scope.cancel()
    return JSONResponse(result)
