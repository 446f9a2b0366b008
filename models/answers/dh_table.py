"""Question 1(a): a student's Denavit–Hartenberg table, judged against the Cobra's geometry.

The criterion is the model's own, never a list of accepted tables:

* A table is judged against the Cobra's geometry, which comes from :mod:`models`: the joint
  axes and E as functions of q, from the exercise's DH product
  (:func:`models.derivation.robot.dh_table`,
  :func:`models.derivation.q1_geometric_model.dh_transform`).
* The student's frames R1′…R4′ are computed from their table with the same DH product and
  the safe reader of :mod:`models.answers.dh_cells` (the answer box's notation; never
  ``eval`` or ``sympify`` of user text), and evaluated at random joint values q.
* **Right**: for every q, each z′_{i−1} lies on joint i's axis (either direction; for the
  prismatic joint only the direction counts), R4′'s origin is E, z4′ is vertical, and θ1, θ2,
  d3 and θ4 have the figure's zero and sense. x4′ may differ from the figure's x4 by a
  constant angle. The free choices this leaves are reported (:class:`Choice`): the constant
  θ3, θ4's zero, the direction of z4, where the prismatic joint's axis is drawn (a later row
  compensating), the direction of z1…z3 when the variable's sign compensates, origins slid
  along their joint's axis.
* **Another convention**: the same holds once the student's variables are read as
  s_i·q_i + c_i, with signs s_i = ±1 and offsets c_i multiples of π/2 for θ1 and θ2
  (θ4's offset is the free choice of its zero; d3 keeps its zero).
* **Wrong**: otherwise. The diagnosis (:class:`Problem`) checks, for each row: each joint's
  variable in its own row, in θ for a revolute joint and in d for the prismatic one, with
  the coefficient ±1; then, walking the frames against the figure's convention, the first
  frame whose z axis leaves its joint's axis or turns the joint the other way (its α), or
  the first length that is off (R1′ or R3′ beside its joint's axis, R4′ not at E), or z4′
  not along the gripper's axis.

Lengths are compared in metres to within :data:`TOLERANCE_M`, directions to within
:data:`TOLERANCE`; the parameters are the exercise's (a1 = 325 mm, a2 = 275 mm, d4 = −20 mm),
as the table's numbers are.
"""

from __future__ import annotations

import itertools
import math
from collections.abc import Callable
from dataclasses import dataclass, field
from functools import lru_cache
from typing import Any

import numpy as np
import numpy.typing as npt
import sympy as sp

from models.answers.dh_cells import COLUMNS, JOINT_SYMBOLS, StudentTable, cell_text, read_table
from models.derivation import symbols as s
from models.derivation.q1_geometric_model import dh_transform
from models.derivation.robot import DEFAULT_PARAMS, JOINTS, DHRow, dh_table

__all__ = [
    "JOINT_COLUMN",
    "TOLERANCE",
    "Choice",
    "DHVerdict",
    "Problem",
    "check",
    "figure_frames",
    "judge",
    "printed_cells",
    "student_frames",
    "warm_up",
]

#: The column of each joint's variable: θ for the revolute joints, d for the prismatic one.
JOINT_COLUMN: tuple[str, ...] = ("theta", "theta", "d", "theta")
#: Tolerance on unit vectors (cross products).
TOLERANCE = 1e-7
#: Tolerance on positions, in m.
TOLERANCE_M = 1e-7
#: How many random configurations a table is evaluated at.
SAMPLES = 6
_NAMES = ("θ1", "θ2", "d3", "θ4")
_ARRAY = npt.NDArray[np.float64]


@dataclass(frozen=True)
class Problem:
    """A broken rule: its ``row`` (1…4), ``column`` (``alpha a theta d`` or None), ``rule``
    (a key of ``[rule.*]`` in ``content/dh_table.toml``) and the data of its sentence."""

    row: int
    column: str | None
    rule: str
    data: dict[str, str] = field(default_factory=dict)


@dataclass(frozen=True)
class Choice:
    """A free choice the table made (a key of ``[choice.*]``) and the data of its sentence."""

    code: str
    data: dict[str, str] = field(default_factory=dict)


@dataclass(frozen=True)
class DHVerdict:
    """The judgement of a table.

    ``verdict`` "right" or "wrong"; ``convention`` "figure", "other" or None (wrong);
    ``signs`` and ``offsets`` (rad) of the convention (the student's variable is
    ``s_i·q_i + c_i`` of the figure's); ``differences``, for "other", one dict per joint
    read differently (``joint``, ``relation``); ``choices``; ``problems`` (first broken rule of
    each row, for "wrong"); ``notes`` of the reader (``theta3``: θ3 was read as 0).
    """

    verdict: str
    convention: str | None
    signs: tuple[int, ...]
    offsets: tuple[float, ...]
    differences: tuple[dict[str, str], ...]
    choices: tuple[Choice, ...]
    problems: tuple[Problem, ...]
    notes: frozenset[str]


# -- numbers -----------------------------------------------------------------------------------


def _parameters() -> dict[sp.Symbol, float]:
    return {s.a1: DEFAULT_PARAMS["a1"], s.a2: DEFAULT_PARAMS["a2"], s.d4: DEFAULT_PARAMS["d4"]}


@lru_cache(maxsize=1)
def _dh_numeric() -> Any:
    """The DH product of :mod:`models.derivation.q1_geometric_model`, as a numeric function."""
    alpha, a, theta, d = sp.symbols("alpha a theta d", real=True)
    return sp.lambdify((alpha, a, theta, d), dh_transform(DHRow(alpha, a, theta, d)).tolist())


@lru_cache(maxsize=512)
def _cell_function(expr: sp.Expr) -> Any:
    """A cell as a numeric function of q (cached: a tab redraws its table at every move)."""
    return sp.lambdify(JOINT_SYMBOLS, expr.xreplace(_parameters()), "numpy")


def _frames(rows: tuple[DHRow, ...], q: _ARRAY) -> _ARRAY:
    """The frames R1…R4 of ``rows`` in R0 at each row of ``q`` (shape (n, 4)): (n, 4, 4, 4)."""
    n = q.shape[0]
    args = tuple(q[:, j] for j in range(4))
    current = np.broadcast_to(np.eye(4), (n, 4, 4))
    out = np.empty((n, 4, 4, 4))
    for i, row in enumerate(rows):
        values = []
        for column in COLUMNS:
            v = np.asarray(_cell_function(getattr(row, column))(*args), dtype=float)
            values.append(np.broadcast_to(v, (n,)))
        entries = _dh_numeric()(*values)
        a = np.stack([np.stack([np.broadcast_to(e, (n,)) for e in r], -1) for r in entries], -2)
        current = current @ a
        out[:, i] = current
    return out


def student_frames(table: StudentTable, q: Any) -> _ARRAY:
    """The student's frames R1′…R4′ in R0 at ``q`` ([θ1, θ2, d3, θ4], SI), shape (4, 4, 4).

    ``q`` is the student's own variables: their table is evaluated as written.
    """
    q_ = np.asarray(q, dtype=float).reshape(1, 4)
    return _frames(table.rows, q_)[0]


def figure_frames(q: Any) -> _ARRAY:
    """The figure's frames R1…R4 in R0 at ``q`` (the exercise's table, θ3 = 0), (4, 4, 4)."""
    q_ = np.asarray(q, dtype=float).reshape(1, 4)
    return _frames(dh_table(), q_)[0]


@lru_cache(maxsize=1)
def _samples() -> _ARRAY:
    """Random configurations in the joints' ranges (the same ones every time)."""
    rng = np.random.default_rng(20261216)
    lows = np.array([j.lower for j in JOINTS])
    highs = np.array([j.upper for j in JOINTS])
    return lows + (highs - lows) * rng.random((SAMPLES, 4))


@lru_cache(maxsize=1)
def _figure_at_samples() -> _ARRAY:
    return _frames(dh_table(), _samples())


@lru_cache(maxsize=1)
def _conventions() -> tuple[tuple[tuple[int, ...], tuple[float, ...]], ...]:
    """Every convention tried: signs (±1 each) and offsets (θ1, θ2: multiples of π/2)."""
    out = []
    quarter = (0.0, math.pi / 2, math.pi, -math.pi / 2)
    for signs in itertools.product((1, -1), repeat=4):
        for c1, c2 in itertools.product(quarter, repeat=2):
            out.append((signs, (c1, c2, 0.0, 0.0)))
    # The figure's own first, then by how many variables differ.
    out.sort(key=lambda sc: sum(x < 0 for x in sc[0]) + sum(c != 0 for c in sc[1]))
    return tuple(out)


def warm_up() -> None:
    """Build the numeric DH product and the figure's frames at the samples (about 0.4 s),
    so that the first check does not pay for them."""
    _figure_at_samples()


def _cross_norm(u: _ARRAY, v: _ARRAY) -> _ARRAY:
    return np.asarray(np.linalg.norm(np.cross(u, v), axis=-1))


def _signed_angle(u: _ARRAY, v: _ARRAY, axis: _ARRAY) -> _ARRAY:
    """The angle from u to v about ``axis`` (all unit vectors, u and v ⟂ axis)."""
    return np.asarray(
        np.arctan2(np.einsum("...i,...i", np.cross(u, v), axis), np.einsum("...i,...i", u, v))
    )


def _wrap(angle: _ARRAY | float) -> _ARRAY:
    return np.asarray((np.asarray(angle) + math.pi) % (2 * math.pi) - math.pi)


def _passes(f: _ARRAY, g: _ARRAY) -> _ARRAY:
    """Whether each configuration's student frames ``f`` follow the arm ``g``: (..., n) → (...)."""
    z = [f[..., i, :3, 2] for i in range(4)]
    o = [f[..., i, :3, 3] for i in range(4)]
    gz = [g[..., i, :3, 2] for i in range(4)]
    go = [g[..., i, :3, 3] for i in range(4)]
    ok = _cross_norm(z[0], gz[0]) < TOLERANCE  # z1 along joint 2's axis…
    ok &= _cross_norm(o[0] - go[0], gz[0]) < TOLERANCE_M  # …and on it
    ok &= _cross_norm(z[1], gz[1]) < TOLERANCE  # z2 along the prismatic joint
    ok &= _cross_norm(z[2], gz[2]) < TOLERANCE  # z3 along joint 4's axis…
    ok &= _cross_norm(o[2] - go[2], gz[2]) < TOLERANCE_M  # …and on it
    ok &= np.linalg.norm(o[3] - go[3], axis=-1) < TOLERANCE_M  # R4 at E
    ok &= _cross_norm(z[3], gz[3]) < TOLERANCE  # z4 along the gripper's axis
    delta = _signed_angle(g[..., 3, :3, 0], f[..., 3, :3, 0], gz[3])
    ok &= np.abs(_wrap(delta - delta[..., :1])) < TOLERANCE  # x4 turned by a constant
    return np.asarray(ok.all(axis=-1))


# -- the verdict -----------------------------------------------------------------------------


def _coefficient(table: StudentTable, joint: int) -> sp.Expr:
    return sp.diff(table.cell(joint + 1, JOINT_COLUMN[joint]), JOINT_SYMBOLS[joint])


def _variable_problems(table: StudentTable) -> dict[int, Problem]:
    """The first broken rule "joint i's variable in row i, in θ (revolute) or d (prismatic)"."""
    found: dict[int, Problem] = {}
    where: dict[sp.Symbol, list[tuple[int, str]]] = {x: [] for x in JOINT_SYMBOLS}
    for row in range(1, 5):
        for column in COLUMNS:
            for x in table.cell(row, column).free_symbols & set(JOINT_SYMBOLS):
                where[x].append((row, column))  # type: ignore[index]
    for j, x in enumerate(JOINT_SYMBOLS):
        row, column = j + 1, JOINT_COLUMN[j]
        data = {"joint": _NAMES[j], "kind": JOINTS[j].kind}
        if (row, column) not in where[x]:
            if where[x]:
                r, c = where[x][0]
                found[row] = Problem(row, column, "variable_place", {**data, "found": f"{r}"})
                found[row].data["found_column"] = c
            else:
                found[row] = Problem(row, column, "variable_missing", data)
            continue
        coefficient = _coefficient(table, j)
        if coefficient.free_symbols or abs(coefficient) != 1:
            found[row] = Problem(row, column, "variable_form", data)
            continue
        for r, c in where[x]:
            if (r, c) != (row, column) and r not in found:
                found[r] = Problem(r, c, "variable_extra", {**data, "home": str(row)})
    for row in range(1, 5):
        for column in COLUMNS:
            joints = table.cell(row, column).free_symbols & set(JOINT_SYMBOLS)
            others = [x for x in joints if JOINT_SYMBOLS.index(x) != row - 1]  # type: ignore[arg-type]
            if others and row not in found:
                j = JOINT_SYMBOLS.index(others[0])  # type: ignore[arg-type]
                found[row] = Problem(
                    row, column, "variable_extra", {"joint": _NAMES[j], "home": str(j + 1)}
                )
    return found


def _mm(x: float) -> str:
    return f"{x * 1000:.1f}".replace("-0.0", "0.0")


def _angle_text(angle: float) -> str:
    """An angle as a multiple of π/2 when it is one, else in degrees."""
    k = angle / (math.pi / 2)
    if abs(k - round(k)) < 1e-9:
        return ("0", "π/2", "π", "−π/2")[round(k) % 4]
    return f"{math.degrees(angle):.1f}°"


def _up_down(v: _ARRAY) -> str:
    return "up" if v[2] > 0 else "down"


def _geometric_problems(
    table: StudentTable, frames_with: Callable[[tuple[int, ...]], _ARRAY], g: _ARRAY
) -> list[Problem]:
    """Walk the frames against the figure's convention.

    A variable that counts the other way than the figure's is reported (row α when its
    axis is flipped, else its own cell), and the walk goes on with that variable read with
    its sign (``frames_with(signs)``), until the first frame whose z axis leaves its joint's
    axis or the first length that is off.
    """
    found: list[Problem] = []
    coefficient = []
    for j in range(4):
        c = _coefficient(table, j)
        coefficient.append(int(c) if not c.free_symbols and abs(c) == 1 else 1)
    signs = [1, 1, 1, 1]
    flips = [False]  # whether z0, z1… point the other way than the figure's
    if coefficient[0] == -1:
        found.append(Problem(1, "theta", "sense_variable", {"joint": "θ1"}))
        signs[0] = -1
    gz = [g[:, i, :3, 2] for i in range(4)]
    go = [g[:, i, :3, 3] for i in range(4)]
    for i in range(4):
        row = i + 1
        f = frames_with(tuple(signs))
        z = f[:, i, :3, 2]
        o = f[:, i, :3, 3]
        off_axis = _cross_norm(z, gz[i]).max()
        if off_axis > TOLERANCE:
            angle = math.degrees(math.asin(min(1.0, float(off_axis))))
            rule = "z4_gripper" if i == 3 else "axis_direction"
            return [*found, Problem(row, "alpha", rule, {"angle": f"{angle:.1f}°"})]
        flipped = float(np.dot(z[0], gz[i][0])) < 0
        if i < 3 and coefficient[i + 1] * (-1 if flipped else 1) < 0:
            data = {"joint": _NAMES[i + 1]}
            if flipped and not flips[-1]:  # this row's α turned z the other way
                data |= {"student": _up_down(z[0]), "figure": _up_down(gz[i][0])}
                found.append(Problem(row, "alpha", "sense_axis", data))
            elif not flipped:
                found.append(Problem(row + 1, JOINT_COLUMN[i + 1], "sense_variable", data))
            signs[i + 1] = -1
        flips.append(flipped)
        if i in (0, 2):
            distance = float(_cross_norm(o - go[i], gz[i]).max())
            if distance > TOLERANCE_M:
                column = "a"
                if i == 0:
                    radius = np.linalg.norm(o[:, :2], axis=-1)
                    if np.abs(radius - DEFAULT_PARAMS["a1"]).max() < TOLERANCE_M:
                        column = "theta"
                data = {"joint": str(row + 1), "distance": _mm(distance)}
                return [*found, Problem(row, column, "axis_position", data)]
        if i == 3:
            gap = o - go[3]
            across = float(np.linalg.norm(gap[:, :2], axis=-1).max())
            if across > TOLERANCE_M:
                return [*found, Problem(4, "a", "origin_beside_E", {"distance": _mm(across)})]
            if np.abs(gap[:, 2]).max() > TOLERANCE_M:
                height = float(gap[0, 2])
                data = {"distance": _mm(abs(height)), "where": "above" if height > 0 else "below"}
                return [*found, Problem(4, "d", "origin_E", data)]
            delta = _signed_angle(g[:, 3, :3, 0], f[:, 3, :3, 0], gz[3])
            if np.abs(_wrap(delta - delta[:1])).max() > TOLERANCE:
                return [*found, Problem(4, "theta", "sense_variable", {"joint": "θ4"})]
    return found


def _choices(table: StudentTable, f: _ARRAY, g: _ARRAY, signs: tuple[int, ...]) -> list[Choice]:
    """The free choices of a table that follows the arm (frames ``f`` against ``g``)."""
    out: list[Choice] = []
    theta3 = table.cell(3, "theta")
    if not theta3.free_symbols and float(_wrap(float(theta3))) != 0.0:
        out.append(Choice("theta3", {"value": cell_text(theta3, "theta")}))
    for i in range(3):
        flipped = float(np.dot(f[0, i, :3, 2], g[0, i, :3, 2])) < 0
        if flipped and signs[i + 1] == 1:
            out.append(
                Choice(
                    "z_direction",
                    {
                        "frame": str(i + 1),
                        "joint": _NAMES[i + 1],
                        "student": _up_down(f[0, i, :3, 2]),
                    },
                )
            )
    if float(np.dot(f[0, 3, :3, 2], g[0, 3, :3, 2])) < 0:
        out.append(Choice("z4_direction", {"student": _up_down(f[0, 3, :3, 2])}))
    gap2 = f[:, 1, :3, 3] - g[:, 1, :3, 3]
    across = float(np.linalg.norm(gap2[:, :2], axis=-1).max())
    if across > TOLERANCE_M:
        out.append(Choice("prismatic_axis", {"distance": _mm(across)}))
    for i in (0, 1, 2):
        height = float(f[0, i, 2, 3] - g[0, i, 2, 3])
        if abs(height) > TOLERANCE_M:
            where = "above" if height > 0 else "below"
            data = {"frame": str(i + 1), "distance": _mm(abs(height)), "where": where}
            out.append(Choice("origin_along_axis", data))
    for i in (0, 1, 2):
        if i == 2 and any(c.code == "theta3" for c in out):
            continue
        delta = _signed_angle(g[:, i, :3, 0], f[:, i, :3, 0], g[:, i, :3, 2])
        steady = np.abs(_wrap(delta - delta[:1])).max() < TOLERANCE
        if steady and abs(float(_wrap(delta[0]))) > TOLERANCE:
            out.append(
                Choice("x_axis", {"frame": str(i + 1), "angle": _angle_text(float(delta[0]))})
            )
    delta4 = _signed_angle(g[:, 3, :3, 0], f[:, 3, :3, 0], g[:, 3, :3, 2])
    if abs(float(_wrap(delta4[0]))) > TOLERANCE:
        out.append(Choice("theta4_zero", {"angle": _angle_text(float(delta4[0]))}))
    return out


def _relation(joint: int, sign: int, offset: float) -> str:
    name = _NAMES[joint]
    text = ("−" if sign < 0 else "") + name
    if offset:
        c = _angle_text(offset)
        text += f" − {c.lstrip('−')}" if c.startswith("−") else f" + {c}"
    return text


def judge(table: StudentTable) -> DHVerdict:
    """The verdict on a table read by :func:`models.answers.dh_cells.read_table`.

    >>> from models.answers.dh_cells import read_table
    >>> judge(read_table(printed_cells())).verdict
    'right'
    """
    q = _samples()
    g = _figure_at_samples()
    conventions = _conventions()
    signs = np.array([c[0] for c in conventions], dtype=float)  # (k, 4)
    offsets = np.array([c[1] for c in conventions])
    student_q = (signs[:, None, :] * q[None, :, :] + offsets[:, None, :]).reshape(-1, 4)
    f_all = _frames(table.rows, student_q).reshape(len(conventions), SAMPLES, 4, 4, 4)
    with np.errstate(all="ignore"):
        passing = _passes(f_all, g[None])
    variable = _variable_problems(table)
    if passing.any() and not variable:
        k = int(np.argmax(passing))
        sign, offset = conventions[k]
        f = f_all[k]
        differences = tuple(
            {"joint": _NAMES[j], "relation": _relation(j, sign[j], offset[j])}
            for j in range(4)
            if sign[j] < 0 or offset[j]
        )
        return DHVerdict(
            verdict="right",
            convention="figure" if k == 0 else "other",
            signs=tuple(sign),
            offsets=tuple(offset),
            differences=differences,
            choices=tuple(_choices(table, f, g, sign)),
            problems=(),
            notes=table.notes,
        )
    problems = dict(variable)

    def frames_with(sign: tuple[int, ...]) -> _ARRAY:
        return f_all[conventions.index((sign, (0.0, 0.0, 0.0, 0.0)))]

    with np.errstate(all="ignore"):
        geometric = _geometric_problems(table, frames_with, g)
    if not geometric and not problems:
        geometric = [Problem(4, None, "frames_off")]
    # Frames after a misplaced variable inherit its error: only earlier rows are reported.
    first = min(problems, default=5)
    for problem in geometric:
        if problem.row < first and problem.row not in problems:
            problems[problem.row] = problem
    return DHVerdict(
        verdict="wrong",
        convention=None,
        signs=(1, 1, 1, 1),
        offsets=(0.0, 0.0, 0.0, 0.0),
        differences=(),
        choices=(),
        problems=tuple(problems[r] for r in sorted(problems)),
        notes=table.notes,
    )


def check(answer: Any) -> DHVerdict:
    """Read (:func:`~models.answers.dh_cells.read_table`) and judge a table of 4×4 strings.

    Raises :class:`~models.answers.dh_cells.DHCellError` for a table that cannot be read.
    """
    return judge(read_table(answer))


def printed_cells(theta3: sp.Expr | int = 0) -> list[list[str]]:
    """The exercise's table (:func:`models.derivation.robot.dh_table`) as cells to type.

    >>> printed_cells()[3]
    ['π', '0', 'θ4', 'd4']
    """
    return [[cell_text(getattr(row, c), c) for c in COLUMNS] for row in dh_table(theta3)]
