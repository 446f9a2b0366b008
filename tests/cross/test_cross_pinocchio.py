"""models.evaluate against pinocchio, a model built from the DH table and the mass model alone.

The pinocchio model (``tests/support/pinocchio_model.py``) never reads the derivation: it turns each
standard DH row into an RZ or PZ joint and places the exercise's point masses and I4. Every
comparison is at random states within the Cobra i600's limits, with the default parameters and
with random positive overrides passed the same to both sides; the tolerance is 1e-9 (SI).
"""

from __future__ import annotations

import random

import numpy as np
import pinocchio as pin
import pytest
import sympy as sp
from hypothesis import given
from hypothesis import strategies as st

from models import evaluate
from models.derivation import symbols as s
from models.derivation.robot import DEFAULT_PARAMS, JOINTS
from tests.conftest import accelerations, joint_speeds, joint_values
from tests.support.pinocchio_model import build_model

TOL = 1e-9
WORLD = pin.LOCAL_WORLD_ALIGNED


def parameter_overrides() -> st.SearchStrategy[dict[str, float]]:
    """Either no override or every parameter scaled by a factor in [0.3, 3] (signs kept)."""
    scaled = st.fixed_dictionaries(
        {name: st.floats(0.3, 3.0).map(lambda k, v=v: k * v) for name, v in DEFAULT_PARAMS.items()}
    )
    return st.one_of(st.none(), scaled)


class State:
    """One state evaluated by both sides."""

    def __init__(self, q, qd, qdd, params, theta3=sp.S.Zero):
        self.q, self.qd, self.qdd = (np.array(x, dtype=float) for x in (q, qd, qdd))
        self.ours = evaluate(list(q), list(qd), list(qdd), params)
        self.model, self.frame_id = build_model(params, theta3)
        self.data = self.model.createData()
        pin.forwardKinematics(self.model, self.data, self.q, self.qd, self.qdd)
        pin.updateFramePlacements(self.model, self.data)

    def frame(self, name: str) -> pin.SE3:
        return self.data.oMf[self.model.getFrameId(name)]

    def jacobian(self) -> np.ndarray:
        return pin.computeFrameJacobian(self.model, self.data, self.q, self.frame_id, WORLD)

    def mass_matrix(self) -> np.ndarray:
        h = pin.crba(self.model, self.model.createData(), self.q)
        return np.triu(h) + np.triu(h, 1).T

    def gravity(self) -> np.ndarray:
        return pin.computeGeneralizedGravity(self.model, self.model.createData(), self.q).copy()

    def nle(self, qd) -> np.ndarray:
        data = self.model.createData()
        return pin.nonLinearEffects(self.model, data, self.q, np.asarray(qd, float)).copy()


def close(actual, expected, what: str) -> None:
    np.testing.assert_allclose(actual, expected, rtol=0, atol=TOL, err_msg=what)


states = given(
    q=joint_values(), qd=joint_speeds(), qdd=accelerations(), params=parameter_overrides()
)


@states
def test_pose_of_E_is_A04(q, qd, qdd, params):
    both = State(q, qd, qdd, params)
    close(both.data.oMf[both.frame_id].homogeneous, both.ours["A04"], "A04")


@states
def test_elementary_transforms_are_the_dh_frames(q, qd, qdd, params):
    both = State(q, qd, qdd, params)
    previous = pin.SE3.Identity()
    for i in range(4):
        current = both.frame(f"R{i + 1}")
        close((previous.inverse() * current).homogeneous, both.ours["A"][i], f"A{i + 1}")
        previous = current


@states
def test_jacobian_at_E_in_R0_and_in_R2(q, qd, qdd, params):
    both = State(q, qd, qdd, params)
    j0 = both.jacobian()  # rows: linear (vx, vy, vz) first, then angular
    close(j0, both.ours["J_R0"], "J_R0")
    r2 = both.frame("R2").rotation
    close(np.vstack([r2.T @ j0[:3], r2.T @ j0[3:]]), both.ours["J_R2"], "J_R2")
    close(np.linalg.det(j0[[0, 1, 2, 5]]), both.ours["det_J_R0"], "det_J_R0")


@states
def test_velocity_of_E_and_angular_velocity_of_C4(q, qd, qdd, params):
    both = State(q, qd, qdd, params)
    twist = pin.getFrameVelocity(both.model, both.data, both.frame_id, WORLD)
    close(twist.linear, both.ours["v_E"], "v_E")
    close(twist.angular, both.ours["omega_4"], "omega_4")


@states
def test_mass_matrix_is_crba(q, qd, qdd, params):
    both = State(q, qd, qdd, params)
    close(both.mass_matrix(), both.ours["H"], "H")


@states
def test_torques_are_rnea(q, qd, qdd, params):
    both = State(q, qd, qdd, params)
    tau = pin.rnea(both.model, both.model.createData(), both.q, both.qd, both.qdd)
    close(tau, both.ours["tau"], "tau")
    close(both.mass_matrix() @ both.qdd, both.ours["tau_terms"]["inertial"], "tau inertial")


@states
def test_gravity_terms(q, qd, qdd, params):
    both = State(q, qd, qdd, params)
    close(both.gravity(), both.ours["G"], "G")
    close(both.gravity(), both.ours["tau_terms"]["gravity"], "tau_terms gravity")
    potential = pin.computePotentialEnergy(both.model, both.model.createData(), both.q)
    close(potential, both.ours["V"], "V")


@states
def test_centrifugal_plus_coriolis_is_nonlinear_effects_minus_gravity(q, qd, qdd, params):
    both = State(q, qd, qdd, params)
    terms = both.ours["tau_terms"]
    close(both.nle(both.qd) - both.gravity(), terms["centrifugal"] + terms["coriolis"], "c(q, q̇)")


@states
def test_kinetic_energy(q, qd, qdd, params):
    both = State(q, qd, qdd, params)
    t = pin.computeKineticEnergy(both.model, both.model.createData(), both.q, both.qd)
    close(t, both.ours["T"], "T")
    # Body by body: ½ vᵀ I v with each joint's spatial velocity and inertia (joint frame).
    bodies = [0.5 * both.model.inertias[i].vtiv(both.data.v[i]) for i in range(1, 5)]
    close(bodies, both.ours["T_bodies"], "T_bodies")


def test_course_B_and_C_coefficients_from_nonlinear_effects():
    """B and C, entry by entry: the bias forces of unit speeds and of pairs of unit speeds."""
    rng = random.Random(11)
    for _ in range(10):
        q = [rng.uniform(j.lower, j.upper) for j in JOINTS]
        params = {k: v * rng.uniform(0.3, 3.0) for k, v in DEFAULT_PARAMS.items()}
        both = State(q, [0.0] * 4, [0.0] * 4, params)
        g = both.gravity()
        unit = np.eye(4)
        centrifugal = np.column_stack([both.nle(unit[j]) - g for j in range(4)])
        close(centrifugal, both.ours["B"], "B")
        coriolis = np.column_stack(
            [
                both.nle(unit[i - 1] + unit[j - 1])
                - both.nle(unit[i - 1])
                - both.nle(unit[j - 1])
                + g
                for i, j in s.C_PAIRS
            ]
        )
        close(coriolis, both.ours["C"], "C")


@pytest.mark.parametrize("theta3", [sp.S.Zero, sp.pi / 2])
def test_either_choice_of_theta3_gives_the_same_robot(theta3):
    """The NB of 1(a): θ3 = π/2 (θ4 entry θ4 + π/2) changes no output of the model."""
    rng = np.random.default_rng(3)
    for _ in range(20):
        q = [rng.uniform(j.lower, j.upper) for j in JOINTS]
        qd = [rng.uniform(-j.max_speed, j.max_speed) for j in JOINTS]
        qdd = rng.uniform(-20, 20, 4).tolist()
        both = State(q, qd, qdd, None, theta3)
        close(both.data.oMf[both.frame_id].homogeneous, both.ours["A04"], "A04")
        close(both.jacobian(), both.ours["J_R0"], "J_R0")
        close(both.mass_matrix(), both.ours["H"], "H")
        tau = pin.rnea(both.model, both.model.createData(), both.q, both.qd, both.qdd)
        close(tau, both.ours["tau"], "tau")


def test_elementary_transforms_with_theta3_half_pi():
    """The field ``A_theta3_half_pi``: the DH frames of the model built with θ3 = π/2."""
    rng = np.random.default_rng(5)
    for _ in range(20):
        q = [rng.uniform(j.lower, j.upper) for j in JOINTS]
        params = {k: v * rng.uniform(0.3, 3.0) for k, v in DEFAULT_PARAMS.items()}
        both = State(q, [0.0] * 4, [0.0] * 4, params, sp.pi / 2)
        previous = pin.SE3.Identity()
        for i in range(4):
            current = both.frame(f"R{i + 1}")
            relative = (previous.inverse() * current).homogeneous
            close(relative, both.ours["A_theta3_half_pi"][i], f"A{i + 1} (θ3 = π/2)")
            previous = current


def test_the_pinocchio_model_is_the_exercise_robot():
    """Guard on the builder itself: joint kinds, masses and the printed ⁰A₄ at q = 0."""
    model, frame_id = build_model()
    kinds = [model.joints[i].shortname() for i in range(1, 5)]
    assert kinds == ["JointModelRZ", "JointModelRZ", "JointModelPZ", "JointModelRZ"]
    p = DEFAULT_PARAMS
    masses = [model.inertias[i].mass for i in range(1, 5)]
    assert masses == [p["m1"], p["m2"], p["m3"], 0.0]
    data = model.createData()
    pin.framesForwardKinematics(model, data, np.zeros(4))
    expected = np.array(
        [[1, 0, 0, p["a1"] + p["a2"]], [0, -1, 0, 0], [0, 0, -1, p["d4"]], [0, 0, 0, 1]]
    )
    close(data.oMf[frame_id].homogeneous, expected, "printed ⁰A₄ at q = 0")
