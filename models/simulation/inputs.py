"""What a simulation can be asked, written once: the scenario names, the controllers, the
torque profiles and every default. The request schema (:mod:`app.requests`) and the GUI's
simulation tab read them from here."""

from __future__ import annotations

from dataclasses import dataclass

from models.errors import FieldError as FieldError  # re-exported for the simulation's modules

#: The scenarios, in the order the GUI offers them.
SCENARIOS: tuple[str, ...] = ("free", "torque", "control", "statics", "resolved_rate")
#: The controllers of the control scenario (:mod:`models.simulation.controllers`).
CONTROLLERS: tuple[str, ...] = ("computed_torque", "pd", "pd_gravity")
#: The shapes of the torque scenario's effort.
PROFILES: tuple[str, ...] = ("pulse", "step")

#: Simulated time (s) when a request gives none (control: one cycle).
DEFAULT_DURATION = 2.0
#: The start pose when a request gives none: θ1, θ2 (rad), d3 (m), θ4 (rad).
DEFAULT_Q0: tuple[float, float, float, float] = (0.3, 1.0, 0.1, 0.0)


@dataclass(frozen=True)
class TorqueDefaults:
    """The torque scenario: ``amplitude`` (N·m, N on d3) on ``joint`` (1…4) from ``start``
    (s), for ``width`` s if a pulse."""

    joint: int = 1
    profile: str = "pulse"
    amplitude: float = 20.0
    start: float = 0.1
    width: float = 0.2


@dataclass(frozen=True)
class ControlDefaults:
    """The control scenario: the controller, its bandwidth (Hz) and damping ratio, and the
    payload (kg) the controller does not know."""

    controller: str = "computed_torque"
    bandwidth: float = 10.0
    damping: float = 1.0
    payload: float = 0.0


@dataclass(frozen=True)
class StaticsDefaults:
    """The statics scenario: the wrench E exerts, in R0 (N, N·m)."""

    force: tuple[float, float, float] = (0.0, 0.0, 0.0)
    moment: tuple[float, float, float] = (0.0, 0.0, 0.0)


@dataclass(frozen=True)
class ResolvedRateDefaults:
    """The resolved-rate scenario: E's velocity command vx, vy, vz (m/s), ωz (rad/s)."""

    velocity: tuple[float, float, float, float] = (0.1, 0.0, 0.0, 0.0)


TORQUE = TorqueDefaults()
CONTROL = ControlDefaults()
STATICS = StaticsDefaults()
RESOLVED_RATE = ResolvedRateDefaults()
