"""The control laws of the control scenario, and what their closed loop does.

The error ``e = q_d − q`` obeys ``ë + K_v ė + K_p e = 0`` when the model is exact, with
``K_p = ω²``, ``K_v = 2ζω``, ``ω = 2π·bandwidth`` (:func:`gains`). The laws
(Ĥ, b̂, Ĝ: the controller's model, which may lack a payload):

* ``"computed_torque"`` (:func:`computed_torque_law`): ``τ = Ĥ(q)(q̈_d + K_v ė + K_p e) + b̂(q, q̇)``;
* ``"pd"`` (:func:`pd_law`): independent joints, ``τ_j = D_j (K_p e_j + K_v ė_j)`` with
  ``D_j = Ĥ_jj`` at the cycle's **start pose**, so that ``bandwidth`` and ``damping`` mean
  the same on every joint. Nothing holds the quill against gravity but the error itself:
  at rest it settles where ``D_3 K_p e_3 = G_3``, ``e_3 = G_3 / (D_3 K_p)`` (about
  ``−g / K_p``, −2.5 mm at 10 Hz), :func:`static_offset`;
* ``"pd_gravity"``: the same PD plus the model's gravity ``Ĝ(q)``, which removes that
  offset (up to the unknown payload's weight).

:func:`closed_loop_rates` linearises the loop at a pose: with ``M = H⁻¹ D`` (PD) or
``M = H⁻¹ Ĥ`` (computed torque) and μ an eigenvalue of M, the modes are the roots of
``λ² + K_v μ λ + K_p μ = 0``. RK4 at step h is stable when every ``h λ`` lies in its
region (:func:`models.simulation.rk4.stable_step`): known before the run.
"""

from __future__ import annotations

import cmath
import math
from collections.abc import Callable, Sequence

import numpy as np
import numpy.typing as npt

from models.numeric import _generated_dynamics as gen
from models.simulation.inputs import CONTROLLERS, FieldError

FloatArray = npt.NDArray[np.float64]

#: ``reference(t) -> (q_d, q̇_d, q̈_d)``, each 4 floats.
Reference = Callable[[float], tuple[list[float], list[float], list[float]]]
TorqueLaw = Callable[[float, Sequence[float], Sequence[float]], tuple[float, ...]]

#: What each controller is, in words (the API returns it with the run).
DESCRIPTIONS: dict[str, str] = {
    "computed_torque": "computed torque: τ = Ĥ(q)(q̈_d + K_v ė + K_p e) + b̂(q, q̇)",
    "pd": (
        "independent-joint PD without gravity compensation: τ_j = Ĥ_jj(q_start)(K_p e_j + "
        "K_v ė_j); at rest each joint settles where its PD effort balances gravity, "
        "e = G / (Ĥ_jj K_p) (static_offset)"
    ),
    "pd_gravity": (
        "independent-joint PD with gravity compensation: τ_j = Ĥ_jj(q_start)(K_p e_j + "
        "K_v ė_j) + Ĝ_j(q); only the payload the model lacks is left to the PD"
    ),
}


def gains(bandwidth_hz: float, damping: float) -> tuple[float, float]:
    """(K_p, K_v) of the error dynamics ë + K_v ė + K_p e = 0 with natural frequency
    ω = 2π·bandwidth and damping ratio ζ: K_p = ω², K_v = 2ζω."""
    if not (math.isfinite(bandwidth_hz) and bandwidth_hz > 0):
        raise FieldError(
            "control.bandwidth",
            f"control.bandwidth: a positive frequency (Hz), got {bandwidth_hz!r}",
        )
    if not (math.isfinite(damping) and damping > 0):
        raise FieldError("control.damping", f"control.damping: a positive ratio, got {damping!r}")
    omega = 2 * math.pi * bandwidth_hz
    return omega * omega, 2 * damping * omega


def check_controller(controller: str) -> None:
    if controller not in CONTROLLERS:
        raise FieldError(
            "control.controller",
            f"control.controller: expected one of {', '.join(CONTROLLERS)}, got {controller!r}",
        )


def pd_law(
    reference: Reference,
    kp: float,
    kv: float,
    inertia: Sequence[float],
    gravity_params: tuple[float, ...] | None = None,
) -> TorqueLaw:
    """``τ_j = D_j (K_p e_j + K_v ė_j)`` (+ ``Ĝ_j(q)`` with ``gravity_params``, the
    model's parameter values), ``D = inertia``."""
    d = list(inertia)

    def law(t: float, q: Sequence[float], qd: Sequence[float]) -> tuple[float, ...]:
        q_d, v_d, _ = reference(t)
        tau = [d[j] * (kp * (q_d[j] - q[j]) + kv * (v_d[j] - qd[j])) for j in range(4)]
        if gravity_params is not None:
            g = gen.mass_and_bias(*q, 0.0, 0.0, 0.0, 0.0, *gravity_params)[16:]
            tau = [a + b for a, b in zip(tau, g, strict=True)]
        return tuple(tau)

    return law


def computed_torque_law(
    reference: Reference, kp: float, kv: float, model: tuple[float, ...]
) -> TorqueLaw:
    """``τ = Ĥ(q) u + b̂(q, q̇)``, ``u = q̈_d + K_v ė + K_p e``, Ĥ and b̂ from the parameter
    values ``model``."""

    def law(t: float, q: Sequence[float], qd: Sequence[float]) -> tuple[float, ...]:
        q_d, v_d, a_d = reference(t)
        u0 = a_d[0] + kv * (v_d[0] - qd[0]) + kp * (q_d[0] - q[0])
        u1 = a_d[1] + kv * (v_d[1] - qd[1]) + kp * (q_d[1] - q[1])
        u2 = a_d[2] + kv * (v_d[2] - qd[2]) + kp * (q_d[2] - q[2])
        u3 = a_d[3] + kv * (v_d[3] - qd[3]) + kp * (q_d[3] - q[3])
        f = gen.mass_and_bias(*q, *qd, *model)  # Ĥ row by row, then b̂: τ = Ĥ u + b̂
        return (
            f[0] * u0 + f[1] * u1 + f[2] * u2 + f[3] * u3 + f[16],
            f[4] * u0 + f[5] * u1 + f[6] * u2 + f[7] * u3 + f[17],
            f[8] * u0 + f[9] * u1 + f[10] * u2 + f[11] * u3 + f[18],
            f[12] * u0 + f[13] * u1 + f[14] * u2 + f[15] * u3 + f[19],
        )

    return law


def mass_matrix(q: Sequence[float], params: tuple[float, ...]) -> FloatArray:
    """H(q) (4×4) for the parameter values ``params``."""
    return np.array(gen.mass_and_bias(*q, 0.0, 0.0, 0.0, 0.0, *params)[:16]).reshape(4, 4)


def gravity(q: Sequence[float], params: tuple[float, ...]) -> FloatArray:
    """G(q) (4,) for the parameter values ``params``."""
    return np.array(gen.mass_and_bias(*q, 0.0, 0.0, 0.0, 0.0, *params)[16:])


def _loop_matrix(
    controller: str, q: Sequence[float], model: tuple[float, ...], true: tuple[float, ...]
) -> FloatArray:
    h_true = mass_matrix(q, true)
    h_model = mass_matrix(q, model)
    gain = h_model if controller == "computed_torque" else np.diag(np.diag(h_model))
    return np.asarray(np.linalg.solve(h_true, gain), dtype=float)


def closed_loop_rates(
    controller: str,
    q: Sequence[float],
    kp: float,
    kv: float,
    model: tuple[float, ...],
    true: tuple[float, ...],
) -> list[complex]:
    """The eight modes λ of the error, linearised at the pose ``q`` at rest."""
    rates: list[complex] = []
    for mu in np.linalg.eigvals(_loop_matrix(controller, q, model, true)):
        mu = complex(mu)
        root = cmath.sqrt((kv * mu) ** 2 - 4 * kp * mu)
        rates += [(-kv * mu + root) / 2, (-kv * mu - root) / 2]
    return rates


def static_offset(
    controller: str,
    q: Sequence[float],
    kp: float,
    model: tuple[float, ...],
    true: tuple[float, ...],
) -> FloatArray:
    """The error ``e = q_d − q`` (SI) at which the loop holds the arm at rest at ``q``
    against gravity: PD ``G / (D K_p)``; PD with gravity compensation and computed torque
    only the gravity the model lacks, ``(G − Ĝ) / (D K_p)`` and ``Ĥ⁻¹ (G − Ĝ) / K_p``."""
    g_true = gravity(q, true)
    h_model = mass_matrix(q, model)
    if controller == "pd":
        return g_true / (np.diag(h_model) * kp)
    missing = g_true - gravity(q, model)
    if controller == "pd_gravity":
        return missing / (np.diag(h_model) * kp)
    return np.asarray(np.linalg.solve(h_model, missing) / kp, dtype=float)
