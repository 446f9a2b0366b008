"""The FastAPI application: assembles the routers and the error handlers.

Docs at ``/docs`` are served with local Swagger assets (fastapi-offline), so
they work with no internet.
"""

from __future__ import annotations

from collections.abc import AsyncIterator
from contextlib import asynccontextmanager

from fastapi import FastAPI, Request
from fastapi.exception_handlers import http_exception_handler
from fastapi.exceptions import RequestValidationError
from fastapi.responses import JSONResponse, Response
from fastapi_offline import FastAPIOffline
from starlette.exceptions import HTTPException as StarletteHTTPException

from app import check as answer_check
from app.api.headers import SecurityHeaders
from app.api.limits import BodySizeLimit
from app.api.routers import (
    check,
    exercise,
    grade,
    health,
    key,
    panels,
    robot,
    run_model,
    simulate,
    urdf,
)
from app.api.schemas import error_body
from app.requests import TooManyKeys, bounded_errors
from app.server import readiness
from models.errors import FieldError


def _value_error(_: Request, exc: Exception) -> JSONResponse:
    """A 422 at the field a :class:`~models.errors.FieldError` names, else at the body."""
    field = exc.field if isinstance(exc, FieldError) else "body"
    return JSONResponse(error_body(field, str(exc)), status_code=422)


def _validation_error(_: Request, exc: Exception) -> JSONResponse:
    """The first errors (``loc``, ``msg``, ``type``; never the input), the rest counted."""
    assert isinstance(exc, RequestValidationError)
    return JSONResponse({"detail": bounded_errors(exc.errors())}, status_code=422)


#: The detail of the 400 FastAPI raises when reading the body fails other than by a
#: ``JSONDecodeError``: nesting too deep (``RecursionError``), an integer of more than
#: 4,300 digits (``ValueError``)…
_BODY_PARSE_ERROR = "There was an error parsing the body"


async def _http_error(request: Request, exc: Exception) -> Response:
    """A body that is not readable JSON is a 422 naming the body, like any other bad JSON."""
    assert isinstance(exc, StarletteHTTPException)
    if exc.status_code == 400 and exc.detail == _BODY_PARSE_ERROR:
        cause = exc.__cause__
        if isinstance(cause, TooManyKeys):
            return JSONResponse(error_body("body", str(cause)), status_code=422)
        if isinstance(cause, RecursionError):
            reason = "nested too deeply"
        else:
            reason = (str(cause).splitlines() or ["unreadable"])[0].split("; use sys.")[0]
        return JSONResponse(error_body("body", f"body: not valid JSON ({reason})"), status_code=422)
    return await http_exception_handler(request, exc)


def _unexpected(_: Request, exc: Exception) -> JSONResponse:
    return JSONResponse(
        {
            "detail": [
                {"loc": [], "msg": f"internal error: {type(exc).__name__}", "type": "internal"}
            ]
        },
        status_code=500,
    )


@asynccontextmanager
async def _lifespan(_: FastAPI) -> AsyncIterator[None]:
    """Warm up in the background (the server listens at once, ``/api/health`` says
    "starting" until warm); stop the check workers at the end."""
    readiness.current().start()
    yield
    answer_check.pool().shutdown()
    readiness.current().reset()


def create_app() -> FastAPI:
    """A new API application (the viser relay is added by :mod:`app.server.serve`)."""
    api = FastAPIOffline(
        lifespan=_lifespan,
        title="SCARA Lab API",
        version="0.1.0",
        description="Every value the SCARA Lab panels show, in SI units. "
        "Masses and inertia defaults are illustrative.",
    )
    routers = (panels, robot, exercise, health, check, run_model, simulate)
    for r in (m.router for m in routers):
        api.include_router(r)
    for r in (urdf.router, grade.router, key.router):  # the instructor's toolkit
        api.include_router(r)
    api.add_exception_handler(ValueError, _value_error)
    api.add_exception_handler(RequestValidationError, _validation_error)
    api.add_exception_handler(StarletteHTTPException, _http_error)
    api.add_exception_handler(Exception, _unexpected)
    api.add_middleware(BodySizeLimit)
    api.add_middleware(SecurityHeaders)
    return api
