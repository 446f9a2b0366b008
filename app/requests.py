"""The requests SCARA Lab takes, shared by the JSON API, the GUI and the CLI (SI units).

A state for the panels (:class:`PanelRequest`), the parameter overrides (:data:`Params`) and a
simulation (:class:`SimulateRequest`): each field is checked here once, strictly, and the API,
the GUI's simulation inputs and ``scara-lab panels``/``simulate`` all validate with these.
"""

from __future__ import annotations

import html
import json
import re
from collections.abc import Iterable, Mapping
from typing import Annotated, Any, Literal, TypeAlias

from pydantic import BaseModel, BeforeValidator, ConfigDict, Field, ValidationInfo, create_model
from pydantic_core import PydanticCustomError

from app.values.state import StudentState
from models.derivation.robot import PARAMETERS, Parameter
from models.simulation.inputs import (
    CONTROL,
    CONTROLLERS,
    DEFAULT_DURATION,
    DEFAULT_Q0,
    PROFILES,
    RESOLVED_RATE,
    SCENARIOS,
    STATICS,
    TORQUE,
)
from models.simulation.integrators import DEFAULT_ATOL, DEFAULT_RTOL, DEFAULT_STEP, METHODS

#: Longest list ``POST /api/panels/batch`` accepts.
MAX_BATCH = 10_000
#: Most validation errors an error response lists (the rest are counted).
MAX_ERRORS = 10
#: Most keys a JSON object of a request may have (the largest request object has 20).
MAX_KEYS = 64


class TooManyKeys(ValueError):
    """A JSON object with more than :data:`MAX_KEYS` keys: refused while the body is read,
    before any validation builds one error per unknown key."""


def _object(pairs: list[tuple[str, Any]]) -> dict[str, Any]:
    if len(pairs) > MAX_KEYS:
        raise TooManyKeys(f"body: an object with {len(pairs):,} keys; at most {MAX_KEYS} are read")
    return dict(pairs)


def loads(body: bytes | str) -> Any:
    """A request's JSON body, refusing objects of more than :data:`MAX_KEYS` keys
    (:class:`TooManyKeys`); ``json.JSONDecodeError`` and RecursionError as ``json.loads``."""
    return json.loads(body, object_pairs_hook=_object)


# Strict numbers: JSON numbers only (no "1.0" or "NaN" strings, no booleans), finite and
# bounded so that every result stays finite.
Coordinate = Annotated[float, Field(strict=True, allow_inf_nan=False, ge=-1e3, le=1e3)]
Speed = Annotated[float, Field(strict=True, allow_inf_nan=False, ge=-1e4, le=1e4)]
Acceleration = Annotated[float, Field(strict=True, allow_inf_nan=False, ge=-1e6, le=1e6)]


def _bounded(spec: Parameter, query: bool = False) -> Any:
    """The number type of one parameter, with the bounds written on its Parameter: a JSON
    number (strict), or with ``query`` a URL query's plain ASCII number."""
    low = {"gt": spec.minimum} if spec.exclusive_minimum else {"ge": spec.minimum}
    field = Field(strict=not query, allow_inf_nan=False, le=spec.maximum, **low)  # type: ignore[call-overload]
    if query:
        return Annotated[float, BeforeValidator(_query_number), field]
    return Annotated[float, field]


#: A number as a query may write it: ASCII digits only, an optional sign, point, exponent.
_QUERY_NUMBER = re.compile(r"[+-]?(?:[0-9]+(?:\.[0-9]*)?|\.[0-9]+)(?:[eE][+-]?[0-9]+)?", re.ASCII)


def _query_number(text: Any, info: ValidationInfo) -> Any:
    """A query's text as a float when it is a plain ASCII number (not ``float()``, which
    reads "١", full-width digits, "1_000" and "infinity")."""
    if isinstance(text, str) and _QUERY_NUMBER.fullmatch(text):
        return float(text)
    raise PydanticCustomError(
        "float_parsing",
        "{field}: expected a number, got {text}",
        {"field": info.field_name, "text": html.escape(repr(text)[:40], quote=False)},
    )


def _description(spec: Parameter) -> str:
    kind = "illustrative default" if spec.illustrative else "default"
    return f"{spec.description}, {spec.unit} ({kind} {spec.default:g})"


class _ParamsBase(BaseModel):
    model_config = ConfigDict(extra="forbid")

    def overrides(self) -> dict[str, float]:
        return {k: v for k, v in self.model_dump().items() if v is not None}


def _params_model(name: str, doc: str, query: bool) -> Any:
    """A model of every parameter of :data:`models.derivation.robot.PARAMETERS`, each
    optional, so that the bounds are those the evaluator applies."""
    fields = {
        p: (_bounded(spec, query) | None, Field(None, description=_description(spec)))
        for p, spec in PARAMETERS.items()
    }
    return create_model(name, __base__=_ParamsBase, __doc__=doc, **fields)  # type: ignore[call-overload]


#: Overrides of the model's parameters (SI); any omitted keeps its default.
Params: TypeAlias = _params_model(  # type: ignore[valid-type]
    "Params", "Overrides of the model's parameters (SI); any omitted keeps its default.", False
)
#: :data:`Params` as a URL's query writes them (``?m3=3.5&a1=0.3``): the same names and bounds.
ParamsQuery: TypeAlias = _params_model(  # type: ignore[valid-type]
    "ParamsQuery", "The parameters' overrides (SI) in a query, as :data:`Params`.", True
)


class PanelRequest(BaseModel):
    """One state: ``q = [θ1, θ2, d3, θ4]`` in rad, rad, m, rad; rates in the same units per s."""

    model_config = ConfigDict(extra="forbid")

    q: Annotated[list[Coordinate], Field(min_length=4, max_length=4)]
    qd: Annotated[list[Speed], Field(min_length=4, max_length=4)] | None = None
    qdd: Annotated[list[Acceleration], Field(min_length=4, max_length=4)] | None = None
    params: Params | None = None

    def to_state(self) -> StudentState:
        zero = (0.0, 0.0, 0.0, 0.0)
        return StudentState(
            q=tuple(self.q),  # type: ignore[arg-type]
            qd=tuple(self.qd) if self.qd else zero,  # type: ignore[arg-type]
            qdd=tuple(self.qdd) if self.qdd else zero,  # type: ignore[arg-type]
            params=self.params.overrides() if self.params else {},
        )


PanelBatch = Annotated[list[PanelRequest], Field(min_length=1, max_length=MAX_BATCH)]


def _echoed(part: Any) -> Any:
    """A part of an error's ``loc`` as the client may have written it (a key): escaped."""
    return html.escape(part[:100], quote=True) if isinstance(part, str) else part


def _common_start(a: list[Any], b: list[Any]) -> list[Any]:
    """The longest start that the places ``a`` and ``b`` share (``[]`` for none)."""
    n = 0
    while n < min(len(a), len(b)) and a[n] == b[n]:
        n += 1
    return a[:n]


def bounded_errors(
    errors: Iterable[Mapping[str, Any]], prefix: tuple[str, ...] = (), limit: int = MAX_ERRORS
) -> list[dict[str, Any]]:
    """The first ``limit`` validation errors as the API's ``detail`` items (``loc``, ``msg``,
    ``type``; never the input), and one more item counting the rest: a body with 400,000
    wrong keys gets a short answer, not one line per key.

    The count's ``loc`` is where the errors it counts are: the start of a place that they
    all share (``["body"]`` for 400,000 wrong keys of the body, ``["body", "params"]`` when
    all are in ``params``), or, when they share none, the first one's part of the request
    (``"body"`` or ``"query"``). So every item names a field, as the API's 422s promise."""
    out: list[dict[str, Any]] = []
    more = 0
    first: list[Any] = []  # the first counted error's loc
    shared: list[Any] = []  # the start that every counted error's loc shares
    for e in errors:
        loc = [*prefix, *(_echoed(x) for x in e.get("loc", ()))]
        if len(out) >= limit:
            more += 1
            if more == 1:
                first = shared = loc
            else:
                shared = _common_start(shared, loc)
            continue
        out.append(
            {
                "loc": loc,
                "msg": str(e.get("msg", "invalid"))[:300],
                "type": str(e.get("type", "value_error"))[:60],
            }
        )
    if more:
        where = shared or first[:1]
        what = "error" if more == 1 else "errors"
        out.append({"loc": where, "msg": f"and {more:,} more {what}", "type": "too_many_errors"})
    return out


#: Longest simulated time (s) and most output samples one request may ask for.
MAX_DURATION = 20.0
MAX_SAMPLES = 5001
#: Most integration steps of the fixed-step method (duration / step).
MAX_STEPS = 100_000

Number = Annotated[float, Field(strict=True, allow_inf_nan=False)]
Effort = Annotated[float, Field(strict=True, allow_inf_nan=False, ge=-1e4, le=1e4)]
Vector4 = Annotated[list[Coordinate], Field(min_length=4, max_length=4)]
Rates4 = Annotated[list[Speed], Field(min_length=4, max_length=4)]
Vector3 = Annotated[list[Effort], Field(min_length=3, max_length=3)]

# The names and defaults are the model's (models.simulation.inputs), written there once.
ScenarioName = Literal[SCENARIOS]  # type: ignore[valid-type]
ControllerName = Literal[CONTROLLERS]  # type: ignore[valid-type]
ProfileName = Literal[PROFILES]  # type: ignore[valid-type]
MethodName = Literal[METHODS]  # type: ignore[valid-type]


class TorqueInput(BaseModel):
    """A step or a pulse of effort on one joint (N·m; N on d3)."""

    model_config = ConfigDict(extra="forbid")

    joint: Annotated[int, Field(strict=True, ge=1, le=4)] = TORQUE.joint
    profile: ProfileName = TORQUE.profile
    amplitude: Effort = TORQUE.amplitude
    start: Annotated[float, Field(strict=True, allow_inf_nan=False, ge=0, le=MAX_DURATION)] = (
        TORQUE.start
    )
    width: Annotated[float, Field(strict=True, allow_inf_nan=False, gt=0, le=MAX_DURATION)] = (
        TORQUE.width
    )


class ControlInput(BaseModel):
    """The cycle tracked by PD (with or without gravity compensation) or computed torque;
    gains in bandwidth (Hz) and damping."""

    model_config = ConfigDict(extra="forbid")

    controller: ControllerName = Field(
        CONTROL.controller,
        description="computed_torque; pd (no gravity compensation: d3 sags by about g/Kp); "
        "pd_gravity (PD plus the model's gravity)",
    )
    bandwidth: Annotated[float, Field(strict=True, allow_inf_nan=False, gt=0, le=50)] = (
        CONTROL.bandwidth
    )
    damping: Annotated[float, Field(strict=True, allow_inf_nan=False, gt=0, le=10)] = (
        CONTROL.damping
    )
    payload: Annotated[float, Field(strict=True, allow_inf_nan=False, ge=0, le=20)] = (
        CONTROL.payload
    )


class StaticsInput(BaseModel):
    """The wrench E exerts, in R0: force (N) and moment (N·m)."""

    model_config = ConfigDict(extra="forbid")

    force: Vector3 = Field(default_factory=lambda: list(STATICS.force))
    moment: Vector3 = Field(default_factory=lambda: list(STATICS.moment))


class ResolvedRateInput(BaseModel):
    """E's velocity command in R0: vx, vy, vz (m/s), ωz (rad/s)."""

    model_config = ConfigDict(extra="forbid")

    velocity: Annotated[
        list[Annotated[float, Field(strict=True, allow_inf_nan=False, ge=-10, le=10)]],
        Field(min_length=4, max_length=4),
    ] = Field(default_factory=lambda: list(RESOLVED_RATE.velocity))


class SimulateRequest(BaseModel):
    """One simulation: the scenario, the start state, the duration and the scenario's fields."""

    model_config = ConfigDict(extra="forbid")

    scenario: ScenarioName
    q0: Vector4 = Field(default_factory=lambda: list(DEFAULT_Q0))
    qd0: Rates4 | None = None
    duration: (
        Annotated[float, Field(strict=True, allow_inf_nan=False, gt=0, le=MAX_DURATION)] | None
    ) = Field(
        None,
        description=f"s, at most {MAX_DURATION:g} (default {DEFAULT_DURATION:g}; control: a cycle)",
    )
    samples: Annotated[int, Field(strict=True, ge=2, le=MAX_SAMPLES)] | None = Field(
        None, description=f"output samples on a regular grid, at most {MAX_SAMPLES}"
    )
    method: MethodName | None = None
    rtol: Annotated[float, Field(strict=True, ge=1e-13, le=1e-3)] = DEFAULT_RTOL
    atol: Annotated[float, Field(strict=True, ge=1e-14, le=1e-3)] = DEFAULT_ATOL
    step: Annotated[float, Field(strict=True, ge=1e-4, le=0.01)] | None = Field(
        None,
        description=f"s, the fixed step (rk4, control, resolved rate; default {DEFAULT_STEP:g})",
    )
    stops: bool = True
    params: Params | None = None
    torque: TorqueInput | None = None
    control: ControlInput | None = None
    statics: StaticsInput | None = None
    resolved_rate: ResolvedRateInput | None = None
