"""Numbers for one configuration or many: :func:`evaluate` and :func:`evaluate_batch`.

Both read the evaluator generated from the derivation (:mod:`models.numeric.codegen`),
so no formula is written here. Units are SI: rad, m, kg, s.

Examples
--------
>>> r = evaluate([0.0, 0.0, 0.0, 0.0])
>>> r["A04"][:3, 3].round(3).tolist()
[0.6, 0.0, -0.02]
>>> bool(r["singular"])
True
"""

from __future__ import annotations

import math
from collections.abc import Iterator, Mapping, Sequence
from typing import Any

import numpy as np
import numpy.typing as npt

from models.derivation.robot import JOINTS, LOWER, MAX_SPEED, UPPER
from models.numeric import _generated_evaluator as gen
from models.numeric.validate import matrix_n4, missing, param_values, vector4

#: |sin θ2| (the reduced Jacobian's |det| / (a1 a2)) at or below which a pose is singular.
SINGULAR_TOLERANCE = 1e-9

#: The unit of each numeric field (SI), as the layout of the derivation states it.
UNITS_OF_FIELDS: dict[str, str] = dict(getattr(gen, "UNITS", {}))  # {} only while regenerating

#: The four parts of τ, as the course names them.
TAU_TERMS: tuple[str, ...] = ("inertial", "centrifugal", "coriolis", "gravity")

_LAYOUT: dict[str, tuple[int, tuple[int, ...]]] = {n: (o, sh) for n, o, sh in gen.LAYOUT}
_CHUNK = 8192  # configurations per call of the generated batch code
_NAMES: tuple[str, ...] = (
    *(n for n in _LAYOUT if not n.startswith("tau_")),
    "tau_terms",
    "singular",
    "outside_limits",
    "over_speed_limits",
)


def joints_outside_limits(q: Sequence[float]) -> list[str]:
    """Return the names of the joints of ``q`` whose value lies outside the Cobra i600's range."""
    return [j.name for j, x in zip(JOINTS, q, strict=True) if not j.lower <= x <= j.upper]


def joints_over_speed(qd: Sequence[float]) -> list[str]:
    """Return the names of the joints of ``qd`` whose speed exceeds the Cobra i600's maximum."""
    return [j.name for j, x in zip(JOINTS, qd, strict=True) if abs(x) > j.max_speed]


def joint_names(mask: Sequence[bool] | npt.NDArray[np.bool_]) -> list[str]:
    """Return the joints flagged in one row of a (N, 4) mask of :func:`evaluate_batch`."""
    return [j.name for j, flagged in zip(JOINTS, mask, strict=True) if flagged]


class Evaluation(Mapping[str, Any]):
    """Every quantity of one configuration, by name (SI units).

    The numbers are all computed when the object is made; each field becomes
    a numpy array the first time it is read. Keys: ``A04`` (4, 4), ``A`` (4, 4, 4)
    the elementary ``^{i-1}A_i``,
    ``J_R0``/``J_R2`` (6, 4), ``det_J_R0``, ``det_J_R2``, ``singularity_index``
    (|sin θ2|), ``singular``, ``v_E`` (3,), ``omega_4`` (3,), ``T``, ``T_bodies``
    (4,), ``V``, ``H`` (4, 4), ``B`` (4, 4), ``C`` (4, 6), ``G`` (4,), ``tau`` (4,),
    ``tau_terms`` (a dict of ``inertial``, ``centrifugal``, ``coriolis``,
    ``gravity``, each (4,)), ``power`` (4,) the joint powers τ_i q̇_i,
    ``outside_limits`` and ``over_speed_limits`` (joint names).
    """

    __slots__ = ("_cache", "_full", "_q", "_qd", "_variable")

    def __init__(
        self, variable: tuple[float, ...], q: tuple[float, ...], qd: tuple[float, ...]
    ) -> None:
        self._variable = variable
        self._full: list[float] | None = None
        self._q = q
        self._qd = qd
        self._cache: dict[str, Any] = {}

    def _flat(self) -> list[float]:
        """All outputs in the generated layout: the constants with the computed values."""
        if self._full is None:
            full = list(gen.CONSTANTS)
            for position, value in zip(gen.VARIABLE, self._variable, strict=True):
                full[position] = value
            self._full = full
        return self._full

    def __getitem__(self, name: str) -> Any:
        try:
            return self._cache[name]
        except KeyError:
            pass
        value: Any
        if name in _LAYOUT:
            offset, shape = _LAYOUT[name]
            size = math.prod(shape)
            if shape:
                value = np.array(self._flat()[offset : offset + size], dtype=float)
                value = value.reshape(shape)
            else:
                value = float(self._flat()[offset])
        elif name == "tau_terms":
            value = {t: self[f"tau_{t}"] for t in TAU_TERMS[:3]}
            value["gravity"] = self["G"]
        elif name == "singular":
            value = self["singularity_index"] <= SINGULAR_TOLERANCE
        elif name == "outside_limits":
            value = joints_outside_limits(self._q)
        elif name == "over_speed_limits":
            value = joints_over_speed(self._qd)
        else:
            raise KeyError(name)
        self._cache[name] = value
        return value

    def __iter__(self) -> Iterator[str]:
        return iter(_NAMES)

    def __len__(self) -> int:
        return len(_NAMES)

    def __repr__(self) -> str:
        return f"Evaluation(q={list(self._q)})"


def evaluate(
    q: Sequence[float] | npt.ArrayLike,
    qd: Sequence[float] | npt.ArrayLike | None = None,
    qdd: Sequence[float] | npt.ArrayLike | None = None,
    params: Mapping[str, float] | None = None,
) -> Evaluation:
    """Every quantity of the exercise at one state.

    Parameters
    ----------
    q : [θ1, θ2, d3, θ4] in rad, rad, m, rad.
    qd, qdd : joint velocities and accelerations (SI); zero when omitted.
    params : any of a1, a2, d4, m1, m2, m3, lG1, lG2, I4, g overriding
        :data:`models.derivation.robot.DEFAULT_PARAMS`.

    Raises
    ------
    ValueError
        naming the argument, for a wrong shape, a non-number, NaN or inf, an
        unknown parameter, or a non-positive length or mass. Joint values outside
        the i600's limits are computed and listed in ``outside_limits``.
    """
    qv = vector4(q, "q") if q is not None else missing("q")
    qdv = vector4(qd, "qd")
    qddv = vector4(qdd, "qdd")
    flat = gen.scalar(*qv, *qdv, *qddv, *param_values(params))
    return Evaluation(flat, qv, qdv)


def evaluate_batch(
    Q: npt.ArrayLike,
    Qd: npt.ArrayLike | None = None,
    Qdd: npt.ArrayLike | None = None,
    params: Mapping[str, float] | None = None,
) -> dict[str, Any]:
    """Return the fields of :func:`evaluate` over N configurations, with no Python loop.

    Parameters
    ----------
    Q : array_like, shape (N, 4)
        The joint values (SI).
    Qd, Qdd : array_like, shape (N, 4), or None
        The joint velocities and accelerations; zero when None.
    params : mapping or None
        Overrides of :data:`models.derivation.robot.DEFAULT_PARAMS` (SI).
        Shared by all N.

    Returns
    -------
    dict
        Arrays of leading axis N: ``A04`` (N, 4, 4), ``tau`` (N, 4)…; ``singular`` a bool
        array (N,); ``outside_limits`` and ``over_speed_limits`` bool arrays (N, 4), column
        j for the joint ``models.derivation.symbols.JOINT_NAMES[j]`` (:func:`joint_names`
        turns a row into the names :func:`evaluate` gives).
    """
    q_arr = matrix_n4(Q, "Q", None)
    n = q_arr.shape[0]
    qd_arr = matrix_n4(Qd, "Qd", n)
    qdd_arr = matrix_n4(Qdd, "Qdd", n)
    p = param_values(params)
    # One block per field, shape (size, N), so that each row the generated code
    # writes is contiguous and each block is an allocation of its own.
    blocks = {name: np.zeros((math.prod(shape), n)) for name, (_, shape) in _LAYOUT.items()}
    rows = [row for block in blocks.values() for row in block]
    inputs = np.ascontiguousarray(np.concatenate([q_arr, qd_arr, qdd_arr], axis=1).T)
    # In chunks, so that the generated code's temporaries stay in the processor's cache.
    for start in range(0, n, _CHUNK):
        stop = min(n, start + _CHUNK)
        gen.batch(*inputs[:, start:stop], *p, [row[start:stop] for row in rows])
    result: dict[str, Any] = {}
    for name, (_, shape) in _LAYOUT.items():
        block = blocks[name]
        result[name] = np.moveaxis(block.reshape(*shape, n), -1, 0) if shape else block[0]
    result["tau_terms"] = {t: result.pop(f"tau_{t}") for t in TAU_TERMS[:3]}
    result["tau_terms"]["gravity"] = result["G"]
    result["singular"] = result["singularity_index"] <= SINGULAR_TOLERANCE
    lower, upper = LOWER, UPPER
    speed = MAX_SPEED
    result["outside_limits"] = (q_arr < lower) | (q_arr > upper)
    result["over_speed_limits"] = np.abs(qd_arr) > speed
    return result
