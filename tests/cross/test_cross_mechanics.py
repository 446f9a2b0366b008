"""models.derive() against a second symbolic route: sympy.physics.mechanics.

The robot is rebuilt here from the exercise's geometry with mechanics' own frames and points
(``orientnew``/``locatenew``: no matrix of :mod:`models` is reused), with Particles for C1-C3,
a massless RigidBody with inertia I4 about z4 for C4, gravity forces and the joint actuators,
then Lagrange's equations. Every comparison is exact: ``sympy.simplify(difference) == 0``.
"""

from __future__ import annotations

from dataclasses import dataclass

import pytest
import sympy as sp
from sympy.physics import mechanics as me

from models.derivation import symbols as s

T = me.dynamicsymbols._t
#: The generalised coordinates θ1(t), θ2(t), d3(t), θ4(t).
MODEL_Q = list(me.dynamicsymbols("theta1 theta2 d3 theta4"))


@dataclass(frozen=True)
class MechanicsModel:
    q: list[sp.Function]
    frames: dict[str, me.ReferenceFrame]
    points: dict[str, me.Point]
    bodies: list[me.Particle | me.RigidBody]
    mass_matrix: sp.Matrix
    forcing: sp.Matrix
    forcing_actuated: sp.Matrix
    tau_symbols: sp.Matrix


def plain(expr):
    """Replace q(t), q'(t), q''(t) by the symbols of models.derivation.symbols."""
    second = {qi.diff(T, 2): x for qi, x in zip(MODEL_Q, s.qdd, strict=True)}
    first = {qi.diff(T): x for qi, x in zip(MODEL_Q, s.qd, strict=True)}
    zeroth = dict(zip(MODEL_Q, s.q, strict=True))
    return sp.sympify(expr).subs(second).subs(first).subs(zeroth)


def build() -> MechanicsModel:
    th1, th2, d3, th4 = MODEL_Q
    # Frames: R1 = Rot_z(θ1) (α1 = 0); R2 = R1·Rot_z(θ2)·Rot_x(π); R3 = R2·Rot_x(π) (θ3 = 0);
    # R4 = R3·Rot_z(θ4)·Rot_x(π).
    r0 = me.ReferenceFrame("R0")
    r1 = r0.orientnew("R1", "Axis", (th1, r0.z))
    k2 = r1.orientnew("K2", "Axis", (th2, r1.z))
    r2 = k2.orientnew("R2", "Axis", (sp.pi, k2.x))
    r3 = r2.orientnew("R3", "Axis", (sp.pi, r2.x))
    k4 = r3.orientnew("K4", "Axis", (th4, r3.z))
    r4 = k4.orientnew("R4", "Axis", (sp.pi, k4.x))
    # Points: O1 at a1 along x1, O2 at a2 along x2, O3 at d3 along z2, E = O4 at d4 along z3.
    o0 = me.Point("O0")
    o0.set_vel(r0, 0)
    o1 = o0.locatenew("O1", s.a1 * r1.x)
    o2 = o1.locatenew("O2", s.a2 * r2.x)
    o3 = o2.locatenew("O3", d3 * r2.z)
    o4 = o3.locatenew("O4", s.d4 * r3.z)
    g1 = o0.locatenew("G1", s.lG1 * r1.x)
    g2 = o1.locatenew("G2", s.lG2 * r2.x)
    for point in (o1, o2, o3, o4, g1, g2):
        point.set_vel(r0, point.pos_from(o0).dt(r0))

    c1 = me.Particle("C1", g1, s.m1)
    c2 = me.Particle("C2", g2, s.m2)
    c3 = me.Particle("C3", o3, s.m3)
    c4 = me.RigidBody("C4", o4, r4, sp.S.Zero, (me.inertia(r4, 0, 0, s.I4), o4))
    bodies = [c1, c2, c3, c4]

    gravity = [(g1, -s.m1 * s.g * r0.z), (g2, -s.m2 * s.g * r0.z), (o3, -s.m3 * s.g * r0.z)]
    # Actuators, each with its reaction on the preceding body: τ1 ground→C1 about z0, τ2 C1→C2
    # about z1, τ3 a force C2→C3 along z2 (reaction on C2 on the same line, through O2), τ4
    # C3→C4 about z3. C3 only translates relative to C2, so it turns with R2 (= R3's rates).
    tau = sp.Matrix(sp.symbols("tau1:5"))
    actuators = [
        (r1, tau[0] * r0.z),
        (r2, tau[1] * r1.z),
        (r1, -tau[1] * r1.z),
        (o3, tau[2] * r2.z),
        (o2, -tau[2] * r2.z),
        (r4, tau[3] * r3.z),
        (r3, -tau[3] * r3.z),
    ]

    lagrangian = me.Lagrangian(r0, *bodies)
    passive = me.LagrangesMethod(lagrangian, MODEL_Q, forcelist=gravity, frame=r0)
    passive.form_lagranges_equations()
    actuated = me.LagrangesMethod(lagrangian, MODEL_Q, forcelist=gravity + actuators, frame=r0)
    actuated.form_lagranges_equations()
    return MechanicsModel(
        q=MODEL_Q,
        frames={"R0": r0, "R1": r1, "R2": r2, "R3": r3, "R4": r4},
        points={"O0": o0, "O1": o1, "O2": o2, "O3": o3, "O4": o4},
        bodies=bodies,
        mass_matrix=plain(passive.mass_matrix),
        forcing=plain(passive.forcing),
        forcing_actuated=plain(actuated.forcing),
        tau_symbols=tau,
    )


@pytest.fixture(scope="module")
def mech() -> MechanicsModel:
    return build()


def assert_zero(difference, what: str) -> None:
    difference = sp.Matrix(difference) if not isinstance(difference, sp.Expr) else difference
    simplified = sp.simplify(difference)
    if isinstance(simplified, sp.MatrixBase):
        assert simplified == sp.zeros(*simplified.shape), f"{what}: {simplified}"
    else:
        assert simplified == 0, f"{what}: {simplified}"


def test_pose_of_E_is_A04(mech, derivation):
    r0, r4 = mech.frames["R0"], mech.frames["R4"]
    rotation = plain(r0.dcm(r4))  # columns: x4, y4, z4 in R0
    position = plain(mech.points["O4"].pos_from(mech.points["O0"]).to_matrix(r0))
    assert_zero(rotation - derivation.A04[:3, :3], "⁰R₄")
    assert_zero(position - derivation.A04[:3, 3], "O0O4")


def test_velocities_of_E_and_C4(mech, derivation):
    r0 = mech.frames["R0"]
    v_e = plain(mech.points["O4"].vel(r0).to_matrix(r0))
    omega = plain(mech.frames["R4"].ang_vel_in(r0).to_matrix(r0))
    assert_zero(v_e - derivation.v_E, "V_E/R0")
    assert_zero(omega - derivation.omega_4, "ω4/0")


def test_kinetic_energy_of_each_body(mech, derivation):
    r0 = mech.frames["R0"]
    for i, body in enumerate(mech.bodies):
        twice_t = plain(2 * body.kinetic_energy(r0))
        assert_zero(twice_t - derivation.twice_T_bodies[i], f"2T_{i + 1}")
    total = plain(2 * sum(body.kinetic_energy(r0) for body in mech.bodies))
    assert_zero(total - derivation.twice_T, "2T")


def test_mass_matrix_is_H(mech, derivation):
    assert_zero(mech.mass_matrix - derivation.H, "H")


def test_gravity_terms(mech, derivation):
    at_rest = mech.forcing.subs(dict.fromkeys(s.qd, 0))
    assert_zero(-at_rest - derivation.G, "G")


def test_torques_are_M_qdd_minus_forcing(mech, derivation):
    tau = mech.mass_matrix * s.qdd - mech.forcing
    assert_zero(tau - derivation.tau, "τ")


def test_actuators_do_the_work_of_tau(mech, derivation):
    """With the joint actuators in the force list, Lagrange's equations solve to τ = derive().tau.

    This also pins the sign convention: the generalised force of each actuator is its τ_i.
    """
    assert_zero(mech.forcing_actuated - mech.forcing - mech.tau_symbols, "actuator forces")
    eom = mech.mass_matrix * s.qdd - mech.forcing_actuated
    solution = sp.solve(list(eom), list(mech.tau_symbols), dict=True)
    assert len(solution) == 1
    solved = sp.Matrix([solution[0][t] for t in mech.tau_symbols])
    assert_zero(solved - derivation.tau, "τ from the actuated equations")


def test_velocity_terms_are_the_course_B_and_C(mech, derivation):
    velocity_part = -mech.forcing - (-mech.forcing.subs(dict.fromkeys(s.qd, 0)))
    course = derivation.B * derivation.qd_squared + derivation.C * derivation.qd_products
    assert_zero(velocity_part - course, "B [q̇²] + C [q̇_i q̇_j]")
