"""The exercise's robot as a pinocchio model, built from the DH table and the mass model alone.

Shared by ``tests/cross/test_cross_pinocchio.py`` and ``benchmarks/bench_models.py``. It reads
``models.derivation.robot.dh_table()`` (standard DH,
``A_i = Rot_z(θ_i)·Trans_z(d_i)·Trans_x(a_i)·Rot_x(α_i)``) and nothing of the derivation, so
pinocchio's numbers are an independent check.
Each ``A_i`` is split as ``head_i · motion_i(q_i) · tail_i``:

* a revolute row (θ_i holds a joint symbol, maybe plus a constant offset):
  ``head = Rot_z(offset)``, ``motion = Rot_z(q_i)``,
  ``tail = Trans_z(d_i)·Trans_x(a_i)·Rot_x(α_i)``;
* a prismatic row (d_i holds the joint symbol):
  ``head = Rot_z(θ_i)·Trans_z(offset)``, ``motion = Trans_z(q_i)``,
  ``tail = Trans_x(a_i)·Rot_x(α_i)``.

Joint i is a pinocchio RZ or PZ joint placed at ``tail_{i-1} · head_i`` in its parent joint's
frame (``tail_0`` = identity), so joint i's frame is ``⁰A_{i-1}·head_i·motion_i`` and the frame
``E`` (parent joint 4, placement ``tail_4``) is ``⁰A₄``. Frames ``R1`` … ``R4`` (placement
``tail_i`` on joint i) are the DH frames ``⁰A_i``.

Mass model (exercise, question 3): C1 a point mass m1 at (lG1, 0, 0) in joint 1's frame (origin
O0, x along x1); C2 a point mass m2 at (lG2, 0, 0) in joint 2's frame (origin O1, x along x2);
C3 a point mass m3 at O3, the origin of joint 3's frame; C4 massless, moment of inertia I4 about
(O4, z4), where z4 = ±z of joint 4's frame. Gravity is (0, 0, -g) in R0.

>>> model, frame_id = build_model()
>>> model.nq, model.frames[frame_id].name
(4, 'E')
"""

from __future__ import annotations

from collections.abc import Mapping

import numpy as np
import pinocchio as pin
import sympy as sp

from models.derivation import symbols as s
from models.derivation.robot import DEFAULT_PARAMS, dh_table


def _rot_z(angle: float) -> pin.SE3:
    return pin.SE3(pin.utils.rotate("z", angle), np.zeros(3))


def _rot_x(angle: float) -> pin.SE3:
    return pin.SE3(pin.utils.rotate("x", angle), np.zeros(3))


def _trans(x: float = 0.0, z: float = 0.0) -> pin.SE3:
    return pin.SE3(np.eye(3), np.array([x, 0.0, z]))


def _number(expr: sp.Expr, values: Mapping[sp.Symbol, float]) -> float:
    value = sp.sympify(expr).subs(values)
    if value.free_symbols:
        raise ValueError(f"DH entry {expr} is not constant here: {value}")
    return float(value)


def _split_rows(
    theta3: sp.Expr, values: Mapping[sp.Symbol, float]
) -> list[tuple[str, pin.SE3, pin.SE3]]:
    """For each DH row, (joint kind, head, tail) with the joint variable taken out."""
    rows = []
    for i, row in enumerate(dh_table(theta3)):
        variable = s.q[i]
        if variable in sp.sympify(row.theta).free_symbols:
            offset = _number(row.theta - variable, values)
            head = _rot_z(offset)
            tail = _trans(z=_number(row.d, values)) * _trans(x=_number(row.a, values))
            rows.append(("revolute", head, tail * _rot_x(_number(row.alpha, values))))
        elif variable in sp.sympify(row.d).free_symbols:
            offset = _number(row.d - variable, values)
            head = _rot_z(_number(row.theta, values)) * _trans(z=offset)
            tail = _trans(x=_number(row.a, values)) * _rot_x(_number(row.alpha, values))
            rows.append(("prismatic", head, tail))
        else:
            raise ValueError(f"DH row {i + 1} does not hold the joint variable {variable}")
    return rows


def resolved_params(params: Mapping[str, float] | None = None) -> dict[str, float]:
    """DEFAULT_PARAMS overridden by ``params`` (same rule as ``models.evaluate``)."""
    out = dict(DEFAULT_PARAMS)
    out.update(params or {})
    return out


def build_model(
    params: Mapping[str, float] | None = None, theta3: sp.Expr = sp.S.Zero
) -> tuple[pin.Model, int]:
    """The pinocchio model and the id of its operational frame ``E`` (= O4, axes of R4)."""
    p = resolved_params(params)
    values = {s.PARAMETERS[name]: value for name, value in p.items()}
    rows = _split_rows(sp.sympify(theta3), values)

    inertias = (
        pin.Inertia(p["m1"], np.array([p["lG1"], 0.0, 0.0]), np.zeros((3, 3))),
        pin.Inertia(p["m2"], np.array([p["lG2"], 0.0, 0.0]), np.zeros((3, 3))),
        pin.Inertia(p["m3"], np.zeros(3), np.zeros((3, 3))),
        pin.Inertia(0.0, np.array([0.0, 0.0, p["d4"]]), np.diag([0.0, 0.0, p["I4"]])),
    )

    model = pin.Model()
    model.name = "cobra_i600_exercise"
    parent = 0
    previous_tail = pin.SE3.Identity()
    for i, ((kind, head, tail), inertia) in enumerate(zip(rows, inertias, strict=True)):
        joint = pin.JointModelRZ() if kind == "revolute" else pin.JointModelPZ()
        parent = model.addJoint(parent, joint, previous_tail * head, s.JOINT_NAMES[i])
        model.appendBodyToJoint(parent, inertia, pin.SE3.Identity())
        # The DH frame R_i, fixed to body i: ⁰A_i.
        model.addFrame(pin.Frame(f"R{i + 1}", parent, tail, pin.FrameType.BODY))
        previous_tail = tail
    frame_id = model.addFrame(pin.Frame("E", parent, previous_tail, pin.FrameType.OP_FRAME))
    model.gravity = pin.Motion(np.array([0.0, 0.0, -p["g"]]), np.zeros(3))
    return model, frame_id
