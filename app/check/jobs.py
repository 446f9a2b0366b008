"""The heavy jobs of the JSON API, as the worker processes run them: a simulation and a batch
of panels, each read, computed and serialised in the worker (the main process, which relays
the class's websockets, only passes bytes on).

Each returns ``("ok", json_bytes)`` (a batch: ``("ok", Spooled)``, its bytes in a file that
the main process streams, :mod:`app.check.spool`), ``("invalid", errors)`` (a request that
does not validate: the first errors of :func:`app.requests.bounded_errors`),
``("field_error", (field, message))`` (a model's :class:`~models.errors.FieldError`) or
``("value_error", message)`` (a body that cannot be read).
"""

from __future__ import annotations

import json
from typing import Any

from pydantic import TypeAdapter, ValidationError

from app.check.spool import spooled
from app.requests import PanelBatch, SimulateRequest, TooManyKeys, bounded_errors, loads
from app.values.panels import numbers
from app.values.simulation import FieldError, simulate

_BATCH = TypeAdapter(PanelBatch)


def to_json(value: Any) -> bytes:
    """JSON as the API sends it (Starlette's ``JSONResponse``: compact, UTF-8, no NaN)."""
    return json.dumps(value, ensure_ascii=False, allow_nan=False, separators=(",", ":")).encode()


def job_simulate(request: dict[str, Any], stopping: bool = False) -> tuple[str, Any]:
    """``POST /api/simulate``: ``request`` is the body, already validated by the API; with
    ``stopping`` (the server stops its runs) the run answers at once as cancelled."""
    try:
        should_stop = (lambda: True) if stopping else None
        return "ok", to_json(simulate(SimulateRequest.model_validate(request), should_stop))
    except ValidationError as exc:
        return "invalid", bounded_errors(exc.errors(include_input=False), prefix=("body",))
    except FieldError as exc:
        return "field_error", (exc.field, str(exc))
    except ValueError as exc:
        return "value_error", str(exc)


def job_panels_batch(body: bytes) -> tuple[str, Any]:
    """``POST /api/panels/batch``: ``body`` is the raw JSON body (read here, not in the
    main process: 10,000 states take a second of pydantic and numpy)."""
    try:
        data = loads(body)
    except json.JSONDecodeError as exc:  # as FastAPI reports it
        return "invalid", [
            {"loc": ["body", exc.pos], "msg": "JSON decode error", "type": "json_invalid"}
        ]
    except TooManyKeys as exc:
        return "value_error", str(exc)
    except RecursionError:
        return "value_error", "body: not valid JSON (nested too deeply)"
    except (ValueError, UnicodeDecodeError) as exc:
        reason = (str(exc).splitlines() or ["unreadable"])[0].split("; use sys.")[0]
        return "value_error", f"body: not valid JSON ({reason})"
    try:
        requests = _BATCH.validate_python(data)
    except ValidationError as exc:
        return "invalid", bounded_errors(exc.errors(include_input=False), prefix=("body",))
    try:
        return "ok", spooled(to_json([numbers(r.to_state()) for r in requests]))
    except FieldError as exc:
        return "field_error", (exc.field, str(exc))
    except ValueError as exc:
        return "value_error", str(exc)
