"""Request and response models of the JSON API (SI units throughout)."""

from __future__ import annotations

from typing import Annotated, Any, Literal

from pydantic import BaseModel, ConfigDict, Field

from app.state import StudentState

#: Longest list ``POST /api/panels/batch`` accepts.
MAX_BATCH = 10_000

# Strict numbers: JSON numbers only (no "1.0" or "NaN" strings, no booleans), finite and
# bounded so that every result stays finite.
Coordinate = Annotated[float, Field(strict=True, allow_inf_nan=False, ge=-1e3, le=1e3)]
Speed = Annotated[float, Field(strict=True, allow_inf_nan=False, ge=-1e4, le=1e4)]
Acceleration = Annotated[float, Field(strict=True, allow_inf_nan=False, ge=-1e6, le=1e6)]
# Lengths at least a micrometre, as models.evaluate requires: the singularity index
# |det J| / (a1 a2) divides by a product that underflows to 0 for a1 = a2 = 1e-200.
Length = Annotated[float, Field(strict=True, allow_inf_nan=False, ge=1e-6, le=10)]
LinkLength = Length
Mass = Annotated[float, Field(strict=True, allow_inf_nan=False, gt=0, le=1e4)]
Inertia = Annotated[float, Field(strict=True, allow_inf_nan=False, gt=0, le=1e3)]


class Params(BaseModel):
    """Overrides of the model's parameters (SI); any omitted keeps its default."""

    model_config = ConfigDict(extra="forbid")

    a1: LinkLength | None = Field(None, description="link 1 length, m (default 0.325)")
    a2: LinkLength | None = Field(None, description="link 2 length, m (default 0.275)")
    d4: Annotated[float, Field(strict=True, allow_inf_nan=False, ge=-10, le=10)] | None = Field(
        None, description="gripper offset along z3, m (default -0.020)"
    )
    m1: Mass | None = Field(None, description="mass of C1, kg (illustrative default)")
    m2: Mass | None = Field(None, description="mass of C2, kg (illustrative default)")
    m3: Mass | None = Field(None, description="mass of C3, kg (illustrative default)")
    lG1: Length | None = Field(None, description="distance of G1 from z0, m (illustrative)")
    lG2: Length | None = Field(None, description="distance of G2 from z1, m (illustrative)")
    I4: Inertia | None = Field(None, description="inertia of C4 about z4, kg·m² (illustrative)")
    g: Annotated[float, Field(strict=True, allow_inf_nan=False, ge=0, le=100)] | None = Field(
        None, description="gravity, m/s² along -z0 (default 9.81)"
    )

    def overrides(self) -> dict[str, float]:
        return {k: v for k, v in self.model_dump().items() if v is not None}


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
