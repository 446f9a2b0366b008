"""A student's τ₁…τ₄ of 3(c) as a forward model, run beside the true one ("Run my model").

The student's τ is read by the checker's own safe reader (:mod:`models.answers.notation`,
never ``eval``), with the names 3(c) allows (``H11`` … ``H44`` and ``G1`` … ``G4``, their
derived values). Lagrange's equations say ``τ = H(q) q̈ + b(q, q̇)`` where ``b`` holds the
velocity terms and gravity; the run is **free motion with g = 0**, so that without a
mistake the energy is conserved:

* the student's ``H`` is the coefficient of q̈ in their τ: ``Hᵢⱼ = ∂τᵢ/∂q̈ⱼ``, which must
  not depend on q̈ (τ is affine in q̈), else the answer is refused (``not_affine``);
* the student's ``b`` is the rest, ``bᵢ = τᵢ`` at ``q̈ = 0`` and ``g = 0``;
* their forward model is ``q̈ = H⁻¹(0 − b)``. A joint whose row and column of the student's
  H are both zero (τ₃ = −m₃g, the printed τ₃, gives no d̈₃: θ̈₃ is read as 0) is one the
  model says nothing about: it keeps ``q̈ⱼ = 0`` in the run and :attr:`StudentModel.held`
  names it (the true d̈₃ is 0 too with g = 0: the quill is decoupled); a student's H singular
  otherwise is refused (``singular``).

A student may give their **B and C** instead (:mod:`models.answers.student_coefficients`):
their ``b = B [q̇ⱼ²] + C [q̇ₐq̇_b]`` with the **true H** (3(a)'s), or with their own H.

The run integrates that q̈ with :mod:`models.simulation`'s integrators as the true arm under
the efforts ``τ_s = H q̈_s + b`` (true H and b): the arm then moves exactly as the student's
model says, and the work ``∫ τ_s·q̇ dt`` the integrator keeps is the energy the student's
mistakes put in or take out. The energy shown for both runs is ``T + V`` **with the true
H** (energy is physics, not the model): ``T = ½ q̇ᵀ H q̇``, and ``V`` = 0 with g = 0. The
stops are off (an impact on a stop would lose energy that no model error explains).
"""

from __future__ import annotations

import math
import time
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np
import numpy.typing as npt
import sympy as sp

from models.answers import notation
from models.answers.answer_check.catalogue import catalogue
from models.answers.answer_check.exact import exact_zero
from models.answers.notation_errors import NotationError
from models.derivation import symbols as s
from models.errors import FieldError
from models.numeric.dynamics import mass_and_bias
from models.numeric.evaluate import evaluate_batch
from models.numeric.validate import param_values, resolve_params, vector4
from models.simulation.budget import Budget
from models.simulation.integrators import Options, Run, integrate

FloatArray = npt.NDArray[np.float64]

#: The run's parameters: the default robot with gravity off (free motion conserves T).
PARAMS: dict[str, float] = {"g": 0.0}
#: Seconds of motion run.
DURATION_S = 2.0
#: Samples of each run (on a regular grid over :data:`DURATION_S`).
SAMPLES = 201
#: The start velocity when the current one is zero (rad/s, rad/s, m/s, rad/s): the two arm
#: joints turning (θ̇1 = 1 rad/s ≈ 57°/s, θ̇2 = 2 rad/s ≈ 115°/s, well within the i600's
#: 386°/s and 720°/s), so that the velocity terms of τ₁ and τ₂ (B₁₂, C₁₁₂, B₂₁) act.
DEFAULT_QD: tuple[float, float, float, float] = (1.0, 2.0, 0.0, 0.0)
#: Tolerances of the integration (DOP853, relative and absolute): the true model's energy
#: is then kept to about 1e-9 of its value.
RTOL = 1e-9
ATOL = 1e-9
#: A student's H (over the joints it drives) whose condition number exceeds this at the
#: start pose is singular.
MAX_CONDITION = 1e12
#: A model conserves the energy when T + V drifts by at most this fraction of its start
#: value over the run (the true model's drift is about 1e-9 of it, the integrator's error).
CONSERVED = 1e-6
#: Most CPU seconds the two runs may take together, by default.
CPU_SECONDS = 0.8

_QDD_ZERO = {x: sp.S.Zero for x in s.qdd}
#: The catalogue's τ₁…τ₄.
TAUS = ("tau1", "tau2", "tau3", "tau4")


class ModelError(Exception):
    """A τ (or a B, C or H) that cannot make a model: ``kind`` (``unreadable``, ``vector``,
    ``not_affine``, ``singular``; for matrices also ``wrong_shape`` and ``acceleration``),
    ``row`` (0-based: τ₁ is 0; None for the whole H) and, for ``unreadable``, the reader's
    :class:`NotationError`.

    An error of a matrix names it (``matrix``: "B", "C" or "H"), the ``entry`` (0-based row and
    column, None for the whole) and, for ``wrong_shape``, ``shape`` (the expected rows and
    columns) and ``got`` (the rows given and each row's length).
    """

    def __init__(
        self,
        kind: str,
        row: int | None,
        notation_error: NotationError | None = None,
        *,
        matrix: str | None = None,
        entry: tuple[int, int] | None = None,
        shape: tuple[int, int] | None = None,
        got: tuple[int, tuple[int, ...]] | None = None,
    ):
        where = matrix if matrix is not None else f"tau{'' if row is None else row + 1}"
        super().__init__(f"{kind} ({where}{'' if entry is None else list(entry)})")
        self.kind = kind
        self.row = row
        self.notation_error = notation_error
        self.matrix = matrix
        self.entry = entry
        self.shape = shape
        self.got = got


@dataclass(frozen=True)
class StudentModel:
    """``τ = H q̈ + b`` read from a student's τ (g = 0): ``H`` (4×4), ``b`` (4×1), the joints
    the model does not drive (``held``, 0-based) and the reader's notes (``theta3_derivative``:
    θ̈₃ was read as 0)."""

    H: sp.Matrix
    b: sp.Matrix
    held: tuple[int, ...]
    notes: frozenset[str]


def _split(tau: Sequence[sp.Expr], notes: frozenset[str] = frozenset()) -> StudentModel:
    """H (the coefficients of q̈) and b (the rest, at q̈ = 0) of ``tau`` with g = 0."""
    rows = [sp.expand(t.xreplace({s.g: sp.S.Zero})) for t in tau]
    h = sp.Matrix(4, 4, lambda i, j: sp.diff(rows[i], s.qdd[j]))
    for i in range(4):
        if any(h[i, j].has(*s.qdd) for j in range(4)):
            raise ModelError("not_affine", i)
    b = sp.Matrix([r.xreplace(_QDD_ZERO) for r in rows])
    return StudentModel(h, b, held_joints(h), notes)


def held_joints(h: sp.Matrix) -> tuple[int, ...]:
    """The joints whose row and column of ``h`` are both zero (the model does not drive them)."""
    zero = [[exact_zero(h[i, j], simplify=False) is True for j in range(4)] for i in range(4)]
    return tuple(j for j in range(4) if all(zero[j][k] and zero[k][j] for k in range(4)))


def read_model(texts: Sequence[str]) -> StudentModel:
    """The model of a student's τ₁…τ₄ (four texts in the course's notation).

    Raises :class:`ModelError`: ``unreadable`` (with the reader's error) or ``vector`` for a
    text that is not one formula, ``not_affine`` for a τᵢ whose q̈ coefficient depends on q̈.
    """
    if len(texts) != 4:
        raise FieldError("tau", f"tau: expected 4 texts τ1 … τ4, got {len(texts)}")
    # The names τ may use, with their derived values, from the catalogue (a check worker
    # is given it: it does not derive).
    names = catalogue()[TAUS[0]].names
    tau: list[sp.Expr] = []
    notes: set[str] = set()
    for i, text in enumerate(texts):
        try:
            reading = notation.read(text, names)
        except NotationError as exc:
            raise ModelError("unreadable", i, exc) from None
        if not isinstance(reading.value, sp.Expr) or isinstance(reading.value, sp.MatrixBase):
            raise ModelError("vector", i)
        tau.append(reading.value)
        notes |= reading.notes
    return _split(tau, frozenset(notes))


def true_model() -> StudentModel:
    """The derivation's own τ split the same way (what a right answer gives)."""
    return _split([catalogue()[qid].expr for qid in TAUS])


def _numbers() -> dict[sp.Symbol, sp.Float]:
    values = resolve_params(PARAMS)
    return {sym: sp.Float(values[name]) for name, sym in s.PARAMETERS.items()}


def accelerations(model: StudentModel) -> Callable[[Sequence[float], Sequence[float]], FloatArray]:
    """``q̈(q, q̇)`` of the model with the run's parameters (free motion: ``H q̈ = −b``, the
    held joints at q̈ = 0). The expressions come from the safe reader, never from text; a
    value that cannot be computed (a root of a negative number) raises ValueError."""
    numbers = _numbers()
    exprs = [e.xreplace(numbers) for e in (*model.H, *model.b)]
    f = sp.lambdify((*s.q, *s.qd), exprs, "math", cse=True)
    driven = [j for j in range(4) if j not in model.held]

    def qdd(q: Sequence[float], qd: Sequence[float]) -> FloatArray:
        values = f(*q, *qd)
        h = np.array(values[:16], dtype=float).reshape(4, 4)
        b = np.array(values[16:], dtype=float)
        out = np.zeros(4)
        if driven:
            out[driven] = np.linalg.solve(h[np.ix_(driven, driven)], -b[driven])
        return out

    return qdd


def check_regular(model: StudentModel, q: Sequence[float], qd: Sequence[float]) -> None:
    """ModelError ``singular`` when the student's H (over the joints it drives) is singular at
    (q, q̇): the model cannot give q̈ there."""
    numbers = _numbers()
    at = {**dict(zip(s.q, q, strict=True)), **dict(zip(s.qd, qd, strict=True)), **numbers}
    driven = [j for j in range(4) if j not in model.held]
    if not driven:
        raise ModelError("singular", None)
    h = np.array(model.H.xreplace(at).evalf().tolist(), dtype=complex)
    sub = h[np.ix_(driven, driven)]
    if np.abs(sub.imag).max() > 0 or not np.isfinite(sub.real).all():
        raise ModelError("singular", None)
    if np.linalg.cond(sub.real) > MAX_CONDITION:
        raise ModelError("singular", None)


@dataclass(frozen=True)
class Comparison:
    """The student's run beside the true one, on one time grid (cut where a run stopped).

    ``energy_student``/``energy_true``: ``T + V`` (J) with the true H at each sample (V = 0:
    g = 0); ``drift_*``: the largest ``|E(t) − E(0)|`` (J); ``work``: the work of the efforts
    that make the true arm follow the student's model (J: the energy their model puts in);
    ``qd0``: the start velocity (``default_qd``: the current one was zero, so
    :data:`DEFAULT_QD` was used); ``stopped_*``: why a run ended early (None: it completed).
    """

    t: FloatArray
    energy_student: FloatArray
    energy_true: FloatArray
    work: FloatArray
    drift_student: float
    drift_true: float
    q0: tuple[float, ...]
    qd0: tuple[float, ...]
    default_qd: bool
    held: tuple[int, ...]
    notes: frozenset[str]
    stopped_student: dict[str, str] | None
    stopped_true: dict[str, str] | None

    @property
    def relative_drift(self) -> float | None:
        """The student's drift over the start energy (None when either is not finite, or the
        arm starts at rest)."""
        start = float(self.energy_true[0]) if len(self.energy_true) else math.nan
        ratio = self.drift_student / start if start > 0 else math.nan
        return ratio if math.isfinite(ratio) else None

    @property
    def conserves(self) -> bool:
        """Whether the student's model keeps T + V to :data:`CONSERVED` of its start value, over
        a run that completed."""
        r = self.relative_drift
        return r is not None and r <= CONSERVED and self.stopped_student is None

    def as_dict(self) -> dict[str, Any]:
        """Plain data (lists and floats) for JSON and pipes."""
        return {
            "t": self.t.tolist(),
            "energy": {"student": self.energy_student.tolist(), "true": self.energy_true.tolist()},
            "work": self.work.tolist(),
            "drift": {
                "student": self.drift_student,
                "true": self.drift_true,
                "relative": self.relative_drift,
            },
            "conserves": self.conserves,
            "q0": list(self.q0),
            "qd0": list(self.qd0),
            "default_qd": self.default_qd,
            "held": list(self.held),
            "notes": sorted(self.notes),
            "stopped": {"student": self.stopped_student, "true": self.stopped_true},
        }


def _energy(run: Run) -> FloatArray:
    if len(run.t) == 0:
        return np.zeros(0)
    with np.errstate(all="ignore"):
        batch = evaluate_batch(run.q, run.qd, None, PARAMS)
    return np.asarray(batch["T"] + batch["V"], dtype=float)


def _drift(energy: FloatArray) -> float:
    finite = energy[np.isfinite(energy)]
    return float(np.abs(finite - finite[0]).max()) if len(finite) else math.nan


def run_beside_true(
    model: StudentModel,
    q0: Sequence[float],
    qd0: Sequence[float] | None = None,
    cpu_seconds: float = CPU_SECONDS,
) -> Comparison:
    """Integrate the student's model and the true one in free motion (g = 0) from (q0, q̇0)
    for :data:`DURATION_S`, within ``cpu_seconds`` of CPU for both (a run out of it stops
    early, and says so).

    ``qd0`` all zero (or None) is replaced by :data:`DEFAULT_QD`, so that there is motion.
    Raises :class:`ModelError` ``singular`` when the student's H is singular at the start,
    ValueError naming ``q0``/``qd0`` for a start that is not 4 finite numbers.
    """
    clock = time.thread_time
    started = clock()
    q = vector4(q0, "q0")
    qd = vector4(qd0, "qd0")
    default_qd = not any(qd)
    if default_qd:
        qd = DEFAULT_QD
    check_regular(model, q, qd)
    p = param_values(PARAMS)
    student_qdd = accelerations(model)

    def pushed(_t: float, qs: Sequence[float], qds: Sequence[float]) -> list[float]:
        # The efforts that make the true arm move as the student's model says.
        h, b = mass_and_bias(qs, qds, PARAMS)
        return (h @ student_qdd(qs, qds) + b).tolist()  # type: ignore[no-any-return]

    def free(_t: float, _q: Sequence[float], _qd: Sequence[float]) -> tuple[float, ...]:
        return (0.0, 0.0, 0.0, 0.0)

    def options(share: float) -> Options:
        left = max(0.01, cpu_seconds * share - (clock() - started))
        return Options(
            samples=SAMPLES,
            params=PARAMS,
            rtol=RTOL,
            atol=ATOL,
            stops=False,
            budget=Budget(cpu_seconds=left),
        )

    # The true run is cheap and known (about 0.05 s): at most a third of the budget; the
    # student's, whose model may be stiff, what is left.
    true = integrate(free, q, qd, DURATION_S, p, options(1 / 3))
    student = integrate(pushed, q, qd, DURATION_S, p, options(1.0))
    n = min(len(true.t), len(student.t))
    e_student, e_true = _energy(student)[:n], _energy(true)[:n]
    return Comparison(
        t=student.t[:n] if len(student.t) >= n else true.t[:n],
        energy_student=e_student,
        energy_true=e_true,
        work=student.work[:n],
        drift_student=_drift(e_student),
        drift_true=_drift(e_true),
        q0=tuple(q),
        qd0=tuple(qd),
        default_qd=default_qd,
        held=model.held,
        notes=model.notes,
        stopped_student=student.report.stopped,
        stopped_true=true.report.stopped,
    )


def warm_up() -> None:
    """Import what a first run needs (scipy's integrator, the printer behind
    :func:`sympy.lambdify`), so that a worker's first run spends its CPU on the run."""
    from scipy.integrate import DOP853  # noqa: F401

    sp.lambdify((s.theta2,), [sp.cos(s.theta2)], "math", cse=True)(0.0)
