"""The exercise's robot as a URDF: the DH table, the i600's limits and the mass model.

For ROS, MoveIt, pinocchio or a simulator: :func:`urdf` builds the XML with
:mod:`xml.etree.ElementTree` from :func:`models.derivation.robot.dh_table`,
:data:`models.derivation.robot.JOINTS` and the parameters (defaults of
:data:`models.derivation.robot.PARAMETERS`, overridable).

**URDF joints are not DH frames.** A URDF joint moves its child link by a rotation about,
or a translation along, an axis *through the origin of the child's own frame*, placed by
a constant ``<origin>`` in the parent's frame. A standard DH transform
``A_i = Rot_z(θ_i)·Trans_z(d_i)·Trans_x(a_i)·Rot_x(α_i)`` moves about the axis ``z_{i-1}``
of the *previous* frame and then carries the constant offsets. So each ``A_i`` is split
as ``head_i · motion_i(q_i) · tail_i`` (as ``tests/support/pinocchio_model.py`` does for pinocchio):

* revolute row (θ_i holds the joint variable, maybe plus a constant): ``head_i =
  Rot_z(offset)``, ``motion_i = Rot_z(q_i)``, ``tail_i = Trans_z(d_i)·Trans_x(a_i)·Rot_x(α_i)``;
* prismatic row (d_i holds it): ``head_i = Rot_z(θ_i)·Trans_z(offset)``, ``motion_i =
  Trans_z(q_i)``, ``tail_i = Trans_x(a_i)·Rot_x(α_i)``.

URDF joint ``i`` (named ``theta1``, ``theta2``, ``d3``, ``theta4``) has axis ``0 0 1`` and
``<origin>`` ``tail_{i-1}·head_i`` (``tail_0`` = identity). The frame of link ``C_i``
(body i) is therefore **not** the DH frame R_i but ``R_{i-1}·head_i·motion_i``: the
previous DH frame carried by joint i, its z on joint i's axis. The DH frames themselves
are massless links fixed to the bodies: ``R1``, ``R2``, ``R3`` (``<origin>`` ``tail_i`` on
``C_i``) and ``E`` (O4, the gripper centre, with the axes of R4). The base link ``C0`` is R0.

Mass model (exercise, question 3): C1, C2 and C3 point masses m1 at G1 (lG1 from the axis
(O0, z0) along x1), m2 at G2 (lG2 from (O1, z1) along x2) and m3 at G3 = O3; C4 massless,
with the moment of inertia I4 about (O4, z4). Masses and I4 are illustrative defaults.

Examples
--------
>>> import xml.etree.ElementTree as ET
>>> robot = ET.fromstring(urdf())
>>> [j.get("name") for j in robot.iter("joint") if j.get("type") != "fixed"]
['theta1', 'theta2', 'd3', 'theta4']
>>> robot.find("joint[@name='d3']/limit").get("upper")
'0.21'
"""

from __future__ import annotations

import math
import xml.etree.ElementTree as ET
from collections.abc import Mapping
from typing import Any

import numpy as np
import numpy.typing as npt

from models.derivation.robot import JOINTS, PARAMETERS, dh_table
from models.derivation.symbols import JOINT_NAMES
from models.numeric.validate import resolve_params

#: The robot's name in the URDF.
ROBOT_NAME = "cobra_i600_exercise"

#: No public source gives the i600's joint force and torque limits: URDF requires an
#: ``effort`` attribute, so this placeholder (N·m for revolute joints, N for d3) is written,
#: large enough to bound nothing. It is not a rating.
EFFORT_PLACEHOLDER = 1000.0

#: Entries of a transform smaller than this are written as 0 (cos π/2 = 6e-17…).
_ZERO = 1e-12

Matrix4 = npt.NDArray[np.float64]


def _rot_z(angle: float) -> Matrix4:
    c, s = math.cos(angle), math.sin(angle)
    m = np.eye(4)
    m[:2, :2] = [[c, -s], [s, c]]
    return m


def _rot_x(angle: float) -> Matrix4:
    c, s = math.cos(angle), math.sin(angle)
    m = np.eye(4)
    m[1:3, 1:3] = [[c, -s], [s, c]]
    return m


def _trans(x: float = 0.0, z: float = 0.0) -> Matrix4:
    m = np.eye(4)
    m[0, 3], m[2, 3] = x, z
    return m


def rpy(rotation: npt.ArrayLike) -> tuple[float, float, float]:
    """URDF's roll, pitch, yaw of a rotation matrix: ``R = Rot_z(yaw)·Rot_y(pitch)·Rot_x(roll)``.

    >>> [round(x, 6) + 0.0 for x in rpy(_rot_x(math.pi)[:3, :3])]
    [3.141593, 0.0, 0.0]
    """
    r = np.asarray(rotation, dtype=float)
    cos_pitch = math.hypot(r[0, 0], r[1, 0])
    pitch = math.atan2(-r[2, 0], cos_pitch)
    if cos_pitch > 1e-9:
        return math.atan2(r[2, 1], r[2, 2]), pitch, math.atan2(r[1, 0], r[0, 0])
    # Gimbal lock (pitch = ±π/2): only roll ∓ yaw is defined; take yaw = 0.
    return math.atan2(-r[1, 2], r[1, 1]), pitch, 0.0


def _number(x: float) -> str:
    """Shortest text that reads back as the same float (0 for round-off residues)."""
    return repr(0.0 if abs(x) < _ZERO else float(x))


def _numbers(values: Any) -> str:
    return " ".join(_number(float(x)) for x in values)


def split_dh_rows(
    values: Mapping[str, float], theta3: Any = 0
) -> list[tuple[str, Matrix4, Matrix4]]:
    """Each DH row as ``(kind, head, tail)``, numbers for the parameters ``values`` (SI).

    ``kind`` is "revolute" or "prismatic"; ``A_i = head · motion(q_i) · tail`` (see the
    module's docstring).
    """
    import sympy as sp

    from models.derivation import symbols as s

    subs = {s.PARAMETERS[name]: value for name, value in values.items()}

    def num(expr: Any) -> float:
        value = sp.sympify(expr, strict=True).subs(subs)
        if value.free_symbols:
            raise ValueError(f"DH entry {expr} is not constant here: {value}")
        return float(value)

    rows = []
    for i, row in enumerate(dh_table(theta3)):
        variable = s.q[i]
        if variable in sp.sympify(row.theta, strict=True).free_symbols:
            head = _rot_z(num(row.theta - variable))
            tail = _trans(z=num(row.d)) @ _trans(x=num(row.a)) @ _rot_x(num(row.alpha))
            rows.append(("revolute", head, tail))
        elif variable in sp.sympify(row.d, strict=True).free_symbols:
            head = _rot_z(num(row.theta)) @ _trans(z=num(row.d - variable))
            tail = _trans(x=num(row.a)) @ _rot_x(num(row.alpha))
            rows.append(("prismatic", head, tail))
        else:
            raise ValueError(f"DH row {i + 1} does not hold the joint variable {variable}")
    return rows


def _origin(parent: ET.Element, transform: Matrix4) -> None:
    ET.SubElement(
        parent,
        "origin",
        xyz=_numbers(transform[:3, 3]),
        rpy=_numbers(rpy(transform[:3, :3])),
    )


def _inertial(
    link: ET.Element, mass: float, placement: Matrix4, izz: float = 0.0, comment: str = ""
) -> None:
    inertial = ET.SubElement(link, "inertial")
    if comment:
        inertial.append(ET.Comment(f" {comment} "))
    _origin(inertial, placement)
    ET.SubElement(inertial, "mass", value=_number(mass))
    zero = _number(0.0)
    ET.SubElement(
        inertial, "inertia", ixx=zero, ixy=zero, ixz=zero, iyy=zero, iyz=zero, izz=_number(izz)
    )


def _fixed(robot: ET.Element, name: str, parent: str, transform: Matrix4, comment: str) -> None:
    robot.append(ET.Comment(f" {comment} "))
    ET.SubElement(robot, "link", name=name)
    joint = ET.SubElement(robot, "joint", name=f"{parent}_to_{name}", type="fixed")
    _origin(joint, transform)
    ET.SubElement(joint, "parent", link=parent)
    ET.SubElement(joint, "child", link=name)


def _header_comments(robot: ET.Element, p: Mapping[str, float]) -> None:
    """What the file is, how its frames relate to the DH table, and which values are
    illustrative, as comments at the top of ``robot``."""
    illustrative = ", ".join(
        f"{name} = {p[name]:g} {PARAMETERS[name].unit}"
        for name in PARAMETERS
        if PARAMETERS[name].illustrative
    )
    exact = ", ".join(
        f"{name} = {p[name]:g} {PARAMETERS[name].unit}"
        for name in PARAMETERS
        if not PARAMETERS[name].illustrative
    )
    for text in (
        " The Adept (Omron) Cobra i600 as exercise 2.8 models it, written by SCARA Lab from its "
        "standard DH table (A_i = Rot_z(theta_i) Trans_z(d_i) Trans_x(a_i) Rot_x(alpha_i)). ",
        " URDF joints are not DH frames: link C_i's frame is the DH frame R_(i-1) carried by "
        "joint i (origin tail_(i-1) head_i, axis z); the DH frames R1, R2, R3 and E (= O4, "
        "axes of R4) are massless links fixed to the bodies. See models/urdf.py. ",
        f" Parameters: {exact}. URDF holds no gravity: set g along -z of C0 in the tool. ",
        f" Illustrative mass model (no verified public source): {illustrative}. ",
        f" Joint efforts: no public source; {EFFORT_PLACEHOLDER:g} is a placeholder, "
        "not a rating. ",
    ):
        robot.append(ET.Comment(text))


def urdf_tree(params: Mapping[str, Any] | None = None, theta3: Any = 0) -> ET.Element:
    """Return the ``<robot>`` element (see :func:`urdf`)."""
    p = resolve_params(params)  # FieldError naming the parameter, as models.evaluate
    rows = split_dh_rows(p, theta3)
    robot = ET.Element("robot", name=ROBOT_NAME)
    _header_comments(robot, p)
    ET.SubElement(robot, "link", name="C0")

    lengths = {"m1": "lG1", "m2": "lG2"}
    previous_tail = np.eye(4)
    parent = "C0"
    for i, ((kind, head, tail), spec, name) in enumerate(
        zip(rows, JOINTS, JOINT_NAMES, strict=True)
    ):
        body = f"C{i + 1}"
        robot.append(ET.Comment(f" body {body}, moved by joint {name} ({kind}) "))
        link = ET.SubElement(robot, "link", name=body)
        if i < 2:  # G1, G2 on x of the frame (origin O0 / O1, x along x1 / x2)
            mass = f"m{i + 1}"
            placement = _trans(x=p[lengths[mass]])
            _inertial(link, p[mass], placement, comment=f"point mass {mass} at G{i + 1}")
        elif i == 2:  # G3 = O3, the origin of R3 = C3 · tail_3
            placement = np.eye(4)
            placement[:3, 3] = tail[:3, 3]
            _inertial(link, p["m3"], placement, comment="point mass m3 at G3 = O3")
        else:  # massless, I4 about (O4, z4): the frame E = C4 · tail_4
            _inertial(link, 0.0, tail, izz=p["I4"], comment="massless, I4 about (O4, z4)")
        joint = ET.SubElement(robot, "joint", name=name, type=kind)
        _origin(joint, previous_tail @ head)
        ET.SubElement(joint, "parent", link=parent)
        ET.SubElement(joint, "child", link=body)
        ET.SubElement(joint, "axis", xyz="0 0 1")
        ET.SubElement(
            joint,
            "limit",
            lower=_number(spec.lower),
            upper=_number(spec.upper),
            velocity=_number(spec.max_speed),
            effort=_number(EFFORT_PLACEHOLDER),
        )
        if i < 3:
            _fixed(robot, f"R{i + 1}", body, tail, f"DH frame R{i + 1}, fixed to {body}")
        else:
            _fixed(robot, "E", body, tail, "E = O4, the gripper centre, with the axes of R4")
        previous_tail = tail
        parent = body
    return robot


def urdf(params: Mapping[str, Any] | None = None, theta3: Any = 0) -> str:
    """The URDF of the exercise's robot, as XML text.

    Parameters
    ----------
    params : overrides of any of a1, a2, d4, m1, m2, m3, lG1, lG2, I4, g (SI), validated
        as :func:`models.evaluate` validates them (ValueError naming the parameter).
    theta3 : the constant angle θ3 of the DH table, 0 (as printed) or π/2 (the NB's
        alternative, with θ4 measured from the new x3): the robot is the same.

    Returns
    -------
    str
        ``<?xml …?>`` then ``<robot name="cobra_i600_exercise">``: links ``C0`` … ``C4``,
        joints ``theta1``, ``theta2``, ``d3``, ``theta4`` with the i600's position and
        speed limits, and the fixed frames ``R1``, ``R2``, ``R3``, ``E``.
    """
    tree = urdf_tree(params, theta3)
    ET.indent(tree, space="  ")
    return ET.tostring(tree, encoding="unicode", xml_declaration=True) + "\n"
