"""The request of ``POST /api/simulate`` and ``scara-lab simulate`` (SI units throughout)."""

from __future__ import annotations

from typing import Annotated, Literal

from pydantic import BaseModel, ConfigDict, Field

from app.api.schemas import Coordinate, Params, Speed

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


class TorqueInput(BaseModel):
    """A step or a pulse of effort on one joint (N·m; N on d3)."""

    model_config = ConfigDict(extra="forbid")

    joint: Annotated[int, Field(strict=True, ge=1, le=4)] = 1
    profile: Literal["step", "pulse"] = "pulse"
    amplitude: Effort = 20.0
    start: Annotated[float, Field(strict=True, allow_inf_nan=False, ge=0, le=MAX_DURATION)] = 0.1
    width: Annotated[float, Field(strict=True, allow_inf_nan=False, gt=0, le=MAX_DURATION)] = 0.2


class ControlInput(BaseModel):
    """The cycle tracked by PD or computed torque; gains in bandwidth (Hz) and damping."""

    model_config = ConfigDict(extra="forbid")

    controller: Literal["pd", "computed_torque"] = "computed_torque"
    bandwidth: Annotated[float, Field(strict=True, allow_inf_nan=False, gt=0, le=50)] = 10.0
    damping: Annotated[float, Field(strict=True, allow_inf_nan=False, gt=0, le=10)] = 1.0
    payload: Annotated[float, Field(strict=True, allow_inf_nan=False, ge=0, le=20)] = 0.0


class StaticsInput(BaseModel):
    """The wrench E exerts, in R0: force (N) and moment (N·m)."""

    model_config = ConfigDict(extra="forbid")

    force: Vector3 = Field(default_factory=lambda: [0.0, 0.0, 0.0])
    moment: Vector3 = Field(default_factory=lambda: [0.0, 0.0, 0.0])


class ResolvedRateInput(BaseModel):
    """E's velocity command in R0: vx, vy, vz (m/s), ωz (rad/s)."""

    model_config = ConfigDict(extra="forbid")

    velocity: Annotated[
        list[Annotated[float, Field(strict=True, allow_inf_nan=False, ge=-10, le=10)]],
        Field(min_length=4, max_length=4),
    ] = Field(default_factory=lambda: [0.1, 0.0, 0.0, 0.0])


class SimulateRequest(BaseModel):
    """One simulation: the scenario, the start state, the duration and the scenario's fields."""

    model_config = ConfigDict(extra="forbid")

    scenario: Literal["free", "torque", "control", "statics", "resolved_rate"]
    q0: Vector4 = Field(default_factory=lambda: [0.3, 1.0, 0.1, 0.0])
    qd0: Rates4 | None = None
    duration: (
        Annotated[float, Field(strict=True, allow_inf_nan=False, gt=0, le=MAX_DURATION)] | None
    ) = Field(None, description=f"s, at most {MAX_DURATION:g} (default 2; control: a cycle)")
    samples: Annotated[int, Field(strict=True, ge=2, le=MAX_SAMPLES)] | None = Field(
        None, description=f"output samples on a regular grid, at most {MAX_SAMPLES}"
    )
    method: Literal["DOP853", "RK45", "rk4"] | None = None
    rtol: Annotated[float, Field(strict=True, ge=1e-13, le=1e-3)] = 1e-10
    atol: Annotated[float, Field(strict=True, ge=1e-14, le=1e-3)] = 1e-10
    step: Annotated[float, Field(strict=True, ge=1e-4, le=0.01)] | None = Field(
        None, description="s, the fixed step (rk4, control, resolved rate; default 0.001)"
    )
    stops: bool = True
    params: Params | None = None
    torque: TorqueInput | None = None
    control: ControlInput | None = None
    statics: StaticsInput | None = None
    resolved_rate: ResolvedRateInput | None = None
