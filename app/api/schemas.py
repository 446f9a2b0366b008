"""Request and response models of the JSON API (SI units throughout)."""

from __future__ import annotations

from typing import Annotated, Any, Literal, TypeAlias

from pydantic import BaseModel, ConfigDict, Field, create_model

from app.state import StudentState
from models.robot import PARAMETERS, Parameter

#: Longest list ``POST /api/panels/batch`` accepts.
MAX_BATCH = 10_000

# Strict numbers: JSON numbers only (no "1.0" or "NaN" strings, no booleans), finite and
# bounded so that every result stays finite.
Coordinate = Annotated[float, Field(strict=True, allow_inf_nan=False, ge=-1e3, le=1e3)]
Speed = Annotated[float, Field(strict=True, allow_inf_nan=False, ge=-1e4, le=1e4)]
Acceleration = Annotated[float, Field(strict=True, allow_inf_nan=False, ge=-1e6, le=1e6)]


def _bounded(spec: Parameter) -> Any:
    """The JSON number type of one parameter, with the bounds written on its Parameter."""
    low = {"gt": spec.minimum} if spec.exclusive_minimum else {"ge": spec.minimum}
    field = Field(strict=True, allow_inf_nan=False, le=spec.maximum, **low)  # type: ignore[call-overload]
    return Annotated[float, field]


def _description(spec: Parameter) -> str:
    kind = "illustrative default" if spec.illustrative else "default"
    return f"{spec.description}, {spec.unit} ({kind} {spec.default:g})"


class _ParamsBase(BaseModel):
    model_config = ConfigDict(extra="forbid")

    def overrides(self) -> dict[str, float]:
        return {k: v for k, v in self.model_dump().items() if v is not None}


#: Overrides of the model's parameters (SI); any omitted keeps its default. Built from
#: :data:`models.robot.PARAMETERS`, so the bounds are those the evaluator applies.
Params: TypeAlias = create_model(  # type: ignore[call-overload, valid-type]
    "Params",
    __base__=_ParamsBase,
    __doc__="Overrides of the model's parameters (SI); any omitted keeps its default.",
    **{
        name: (_bounded(spec) | None, Field(None, description=_description(spec)))
        for name, spec in PARAMETERS.items()
    },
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


class TauTerms(BaseModel):
    inertial: list[float]
    centrifugal: list[float]
    coriolis: list[float]
    gravity: list[float]


class PanelResponse(BaseModel):
    """The fields of ``models.evaluate``, unchanged (SI), plus ``units`` and ``C_pairs``."""

    A04: list[list[float]]
    A: list[list[list[float]]]
    A_theta3_half_pi: list[list[list[float]]]
    J_R0: list[list[float]]
    J_R2: list[list[float]]
    det_J_R0: float
    det_J_R2: float
    singularity_index: float
    singular: bool
    v_E: list[float]
    omega_4: list[float]
    T: float
    T_bodies: list[float]
    V: float
    H: list[list[float]]
    B: list[list[float]]
    C: list[list[float]]
    G: list[float]
    tau: list[float]
    tau_terms: TauTerms
    power: list[float]
    outside_limits: list[str]
    over_speed_limits: list[str]
    units: dict[str, str]
    C_pairs: list[list[int]]


class Health(BaseModel):
    status: Literal["ok", "starting"]
    version: str


def error_body(field: str, message: str) -> dict[str, Any]:
    """The shape of every error the API returns: FastAPI's ``detail`` list."""
    loc = ["body", *field.split(".")] if field and field != "body" else ["body"]
    return {"detail": [{"loc": loc, "msg": message, "type": "value_error"}]}
