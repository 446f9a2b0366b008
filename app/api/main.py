"""The FastAPI application: assembles the routers and the error handlers.

Docs at ``/docs`` are served with local Swagger assets (fastapi-offline), so
they work with no internet.
"""

from __future__ import annotations

from typing import Any

from fastapi import FastAPI, Request
from fastapi.exceptions import RequestValidationError
from fastapi.responses import JSONResponse
from fastapi_offline import FastAPIOffline

from app.api.routers import exercise, health, panels, robot
from app.api.schemas import error_body


def _value_error(_: Request, exc: Exception) -> JSONResponse:
    """A ValueError from the model names its field first ("params.m1: must be positive")."""
    message = str(exc)
    field = message.split(":", 1)[0] if ":" in message else "body"
    return JSONResponse(error_body(field, message), status_code=422)


def _validation_error(_: Request, exc: Exception) -> JSONResponse:
    assert isinstance(exc, RequestValidationError)
    errors: list[dict[str, Any]] = []
    for e in exc.errors():
        errors.append(
            {
                "loc": list(e.get("loc", ())),
                "msg": str(e.get("msg", "invalid")),
                "type": str(e.get("type", "value_error")),
            }
        )
    return JSONResponse({"detail": errors}, status_code=422)


def _unexpected(_: Request, exc: Exception) -> JSONResponse:
    return JSONResponse(
        {
            "detail": [
                {"loc": [], "msg": f"internal error: {type(exc).__name__}", "type": "internal"}
            ]
        },
        status_code=500,
    )


def create_app() -> FastAPI:
    """A new API application (the viser relay is added by :mod:`app.server`)."""
    api = FastAPIOffline(
        title="SCARA Lab API",
        version="0.1.0",
        description="Every value the SCARA Lab panels show, in SI units. "
        "Masses and inertia defaults are illustrative.",
    )
    for r in (panels.router, robot.router, exercise.router, health.router):
        api.include_router(r)
    api.add_exception_handler(ValueError, _value_error)
    api.add_exception_handler(RequestValidationError, _validation_error)
    api.add_exception_handler(Exception, _unexpected)
    return api
