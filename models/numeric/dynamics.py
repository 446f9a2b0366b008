"""Forward dynamics: the joint accelerations that given efforts produce, from the derivation.

``forward_dynamics(q, qd, tau)`` solves ``H q̈ = τ − B [q̇²] − C [q̇ᵢq̇ⱼ] − G`` with the
code :mod:`models.numeric.codegen` generates from :mod:`models.numeric.dynamics_layout`
(an LDLᵀ solve of the derived H, positive pivots), so no formula is written here. Units are SI.
Inputs are checked as :func:`models.evaluate` checks them (same ``ValueError`` texts).

Joint stops (:func:`constrained_accelerations`, :func:`inelastic_impact`) hold the
joints of a *locked* set at rest: the stop supplies whatever generalised force
keeps them there, and an impact on a stop is perfectly plastic.

Examples
--------
>>> import numpy as np
>>> qdd = forward_dynamics([0.3, 1.0, 0.1, 0.0], [0, 0, 0, 0], [0, 0, 0, 0])
>>> round(float(qdd[2]), 6)  # the quill falls freely: d̈3 = +g (d3 grows downwards)
9.81
"""

from __future__ import annotations

from collections.abc import Collection, Mapping, Sequence
from typing import Any

import numpy as np
import numpy.typing as npt

from models.errors import FieldError
from models.numeric import _generated_dynamics as gen
from models.numeric.validate import matrix_n4, param_values, vector4

FloatArray = npt.NDArray[np.float64]


def _q(value: Any) -> tuple[float, float, float, float]:
    if value is None:
        raise FieldError("q", "q: required, 4 numbers [θ1, θ2, d3, θ4]")
    return vector4(value, "q")


def forward_dynamics(
    q: Sequence[float] | npt.ArrayLike,
    qd: Sequence[float] | npt.ArrayLike | None,
    tau: Sequence[float] | npt.ArrayLike | None,
    params: Mapping[str, float] | None = None,
) -> FloatArray:
    """Return the joint accelerations under the efforts ``tau`` at the state (q, q̇).

    Parameters
    ----------
    q : array_like, shape (4,)
        θ1, θ2 (rad), d3 (m), θ4 (rad).
    qd : array_like, shape (4,), or None
        The joint velocities (SI); zero when None.
    tau : array_like, shape (4,), or None
        The efforts: N·m on the revolute joints, N on d3; zero when None.
    params : mapping or None
        Overrides of :data:`models.derivation.robot.DEFAULT_PARAMS` (SI).

    Returns
    -------
    ndarray, shape (4,)
        q̈ = H⁻¹(τ − b) (SI).

    Raises
    ------
    FieldError
        Naming the argument, for a wrong shape, a non-number, NaN or inf, or a parameter
        out of its bounds.
    """
    qv = _q(q)
    args = (*qv, *vector4(qd, "qd"), *vector4(tau, "tau"), *param_values(params))
    return np.array(gen.forward(*args))


def forward_dynamics_batch(
    Q: npt.ArrayLike,
    Qd: npt.ArrayLike | None,
    Tau: npt.ArrayLike | None,
    params: Mapping[str, float] | None = None,
) -> FloatArray:
    """Return the joint accelerations over N states, with no Python loop.

    Parameters
    ----------
    Q, Qd, Tau : array_like, shape (N, 4)
        The states and efforts, as :func:`forward_dynamics` (``Qd`` and ``Tau`` zero when None).
    params : mapping or None
        Overrides of :data:`models.derivation.robot.DEFAULT_PARAMS` (SI).

    Returns
    -------
    ndarray, shape (N, 4)
        q̈ of each state.
    """
    q_arr = matrix_n4(Q, "Q", None)
    n = q_arr.shape[0]
    qd_arr = matrix_n4(Qd, "Qd", n)
    tau_arr = matrix_n4(Tau, "Tau", n)
    p = param_values(params)
    out = np.empty((4, n))
    gen.forward_batch(*q_arr.T, *qd_arr.T, *tau_arr.T, *p, out)
    return np.ascontiguousarray(out.T)


def mass_and_bias(
    q: Sequence[float] | npt.ArrayLike,
    qd: Sequence[float] | npt.ArrayLike | None = None,
    params: Mapping[str, float] | None = None,
) -> tuple[FloatArray, FloatArray]:
    """Return the terms of ``τ = H q̈ + b`` at one state.

    Parameters
    ----------
    q, qd : array_like, shape (4,)
        The state (SI); ``qd`` zero when None.
    params : mapping or None
        Overrides of :data:`models.derivation.robot.DEFAULT_PARAMS` (SI).

    Returns
    -------
    tuple of (ndarray, shape (4, 4), ndarray, shape (4,))
        H, and ``b = B [q̇²] + C [q̇ᵢq̇ⱼ] + G``.
    """
    flat = gen.mass_and_bias(*_q(q), *vector4(qd, "qd"), *param_values(params))
    return np.array(flat[:16]).reshape(4, 4), np.array(flat[16:])


def mass_and_bias_batch(
    Q: npt.ArrayLike, Qd: npt.ArrayLike | None = None, params: Mapping[str, float] | None = None
) -> tuple[FloatArray, FloatArray]:
    """Return H (N, 4, 4) and b (N, 4) over N states ``Q``, ``Qd`` (N, 4), with no Python loop."""
    q_arr = matrix_n4(Q, "Q", None)
    n = q_arr.shape[0]
    qd_arr = matrix_n4(Qd, "Qd", n)
    out = np.empty((20, n))
    gen.mass_and_bias_batch(*q_arr.T, *qd_arr.T, *param_values(params), out)
    return np.moveaxis(out[:16].reshape(4, 4, n), -1, 0), np.ascontiguousarray(out[16:].T)


def constrained_accelerations(
    h: FloatArray, b: FloatArray, tau: FloatArray, locked: Collection[int]
) -> tuple[FloatArray, FloatArray]:
    """Return the accelerations with the joints of ``locked`` held at rest by their stops.

    The free joints f obey ``H_ff q̈_f = (τ − b)_f``; the locked ones have q̈ = 0.

    Parameters
    ----------
    h : ndarray, shape (4, 4)
        H at the state.
    b : ndarray, shape (4,)
        b at the state.
    tau : ndarray, shape (4,)
        The efforts.
    locked : collection of int
        The joints (0-based) resting on a stop.

    Returns
    -------
    tuple of (ndarray, shape (4,), ndarray, shape (4,))
        q̈, and ``λ = H q̈ + b − τ``, the generalised force of the stops (zero on free joints).
    """
    rhs = tau - b
    qdd = np.zeros(4)
    free = [j for j in range(4) if j not in locked]
    if free:
        qdd[free] = np.linalg.solve(h[np.ix_(free, free)], rhs[free])
    reaction = h @ qdd - rhs
    reaction[free] = 0.0
    return qdd, reaction


def inelastic_impact(h: FloatArray, qd: FloatArray, locked: Collection[int]) -> FloatArray:
    """Return q̇ just after a perfectly plastic impact that stops the joints of ``locked``.

    The stops give an impulse ``p`` along the locked joints only, ``H Δq̇ = E p``, with
    ``q̇⁺_L = 0``: ``Δq̇ = H⁻¹E (Eᵀ H⁻¹ E)⁻¹ (−q̇⁻_L)``. The other joints keep the
    momentum the coupling (H₁₂, H₁₄…) leaves them; the kinetic energy lost is
    ``½ q̇⁻ᵀ H q̇⁻ − ½ q̇⁺ᵀ H q̇⁺ ≥ 0``.

    Parameters
    ----------
    h : ndarray, shape (4, 4)
        H at the impact.
    qd : ndarray, shape (4,)
        q̇ just before.
    locked : collection of int
        The joints (0-based) that hit a stop.

    Returns
    -------
    ndarray, shape (4,)
        q̇⁺.
    """
    cols = sorted(locked)
    if not cols:
        return qd.copy()
    m = np.linalg.inv(h)
    m_ll = m[np.ix_(cols, cols)]
    impulse = np.linalg.solve(m_ll, -qd[cols])
    out = qd + m[:, cols] @ impulse
    out[cols] = 0.0
    return out
