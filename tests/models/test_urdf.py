"""The URDF export (models/urdf.py): pinocchio and urdf_parser_py read it, and pinocchio's
numbers on it equal models.evaluate's (⁰A₄ at frame E, H by crba, τ by rnea) to 1e-9."""

from __future__ import annotations

import math
import xml.etree.ElementTree as ET

import numpy as np
import pinocchio as pin
import pytest
import sympy as sp
from fastapi.testclient import TestClient
from hypothesis import given
from hypothesis import strategies as st
from urdf_parser_py.urdf import URDF

from app.api.main import create_app
from app.cli import main
from models import evaluate
from models.derivation.robot import DEFAULT_PARAMS, JOINTS
from models.urdf import rpy, urdf

TOL = 1e-9


def random_states(rng: np.random.Generator, n: int) -> list[tuple[np.ndarray, ...]]:
    lower = np.array([j.lower for j in JOINTS])
    upper = np.array([j.upper for j in JOINTS])
    speed = np.array([j.max_speed for j in JOINTS])
    return [
        (rng.uniform(lower, upper), rng.uniform(-speed, speed), rng.uniform(-5, 5, 4))
        for _ in range(n)
    ]


def scaled_params(rng: np.random.Generator) -> dict[str, float]:
    return {name: float(v * rng.uniform(0.3, 3.0)) for name, v in DEFAULT_PARAMS.items()}


@pytest.mark.parametrize("overrides", [False, True])
@pytest.mark.parametrize("theta3", [sp.S.Zero, sp.pi / 2])
def test_pinocchio_on_the_urdf_equals_evaluate(overrides: bool, theta3: sp.Expr) -> None:
    rng = np.random.default_rng(15 + int(overrides))
    params = scaled_params(rng) if overrides else None
    model = pin.buildModelFromXML(urdf(params, theta3))
    # URDF has no gravity: a tool takes its own (pinocchio's default is 9.81 m/s² along -z).
    g = (params or DEFAULT_PARAMS)["g"]
    model.gravity = pin.Motion(np.array([0.0, 0.0, -g]), np.zeros(3))
    data = model.createData()
    frame = model.getFrameId("E")
    assert [model.names[i] for i in range(1, model.njoints)] == ["theta1", "theta2", "d3", "theta4"]
    for q, qd, qdd in random_states(rng, 40):
        ours = evaluate(list(q), list(qd), list(qdd), params)
        pin.forwardKinematics(model, data, q)
        pin.updateFramePlacements(model, data)
        np.testing.assert_allclose(data.oMf[frame].homogeneous, ours["A04"], atol=TOL, rtol=0)
        h = pin.crba(model, data, q)
        h = np.triu(h) + np.triu(h, 1).T
        np.testing.assert_allclose(h, ours["H"], atol=TOL, rtol=0)
        tau = pin.rnea(model, data, q, qd, qdd)
        np.testing.assert_allclose(tau, ours["tau"], atol=TOL, rtol=0)


def test_dh_frames_are_links_of_the_urdf() -> None:
    """R1…R3 fixed to the bodies are the DH frames ⁰A₁…⁰A₃ (and E is ⁰A₄)."""
    model = pin.buildModelFromXML(urdf())
    data = model.createData()
    q = np.array([0.4, -1.1, 0.12, 2.0])
    ours = evaluate(list(q))
    pin.forwardKinematics(model, data, q)
    pin.updateFramePlacements(model, data)
    expected = np.eye(4)
    for i in range(3):
        expected = expected @ np.asarray(ours["A"][i])
        got = data.oMf[model.getFrameId(f"R{i + 1}")].homogeneous
        np.testing.assert_allclose(got, expected, atol=TOL, rtol=0)


def test_another_reader_parses_the_urdf_with_the_i600_limits_and_masses() -> None:
    robot = URDF.from_xml_string(urdf({"m3": 3.5}))
    moving = [j for j in robot.joints if j.type != "fixed"]
    assert [(j.name, j.type) for j in moving] == [
        ("theta1", "revolute"),
        ("theta2", "revolute"),
        ("d3", "prismatic"),
        ("theta4", "revolute"),
    ]
    # The i600's ranges and speeds as people quote them (degrees, mm).
    lower = [-105, -150, 0, -360]
    upper = [105, 150, 210, 360]
    speed = [386, 720, 1100, 1200]
    for j, lo, hi, v in zip(moving, lower, upper, speed, strict=True):
        unit = 1000 if j.type == "prismatic" else 180 / math.pi
        assert j.limit.lower * unit == pytest.approx(lo)
        assert j.limit.upper * unit == pytest.approx(hi)
        assert j.limit.velocity * unit == pytest.approx(v)
        assert list(j.axis) == [0, 0, 1]
    links = {link.name: link for link in robot.links}
    assert {"C0", "C1", "C2", "C3", "C4", "R1", "R2", "R3", "E"} == set(links)
    assert links["C3"].inertial.mass == 3.5
    assert links["C1"].inertial.mass == DEFAULT_PARAMS["m1"]
    assert list(links["C1"].inertial.origin.xyz) == [DEFAULT_PARAMS["lG1"], 0, 0]
    assert links["C4"].inertial.mass == 0
    assert links["C4"].inertial.inertia.izz == DEFAULT_PARAMS["I4"]
    assert robot.get_root() == "C0"
    assert robot.get_chain("C0", "E", joints=False)[-1] == "E"


def test_bad_parameters_are_refused_naming_them() -> None:
    with pytest.raises(ValueError, match=r"^params\.m1: must be positive"):
        urdf({"m1": -1.0})
    with pytest.raises(ValueError, match=r"^params: unknown parameter 'mass'"):
        urdf({"mass": 1.0})
    with pytest.raises(ValueError, match=r"^params\.a1: must be finite"):
        urdf({"a1": float("nan")})


def test_urdf_is_well_formed_xml_and_says_its_joints_are_not_dh_frames() -> None:
    text = urdf()
    assert text.startswith("<?xml")
    root = ET.fromstring(text)
    assert root.tag == "robot" and root.get("name") == "cobra_i600_exercise"
    assert "URDF joints are not DH frames" in text
    assert "Illustrative mass model" in text


@given(st.tuples(*(st.floats(-math.pi, math.pi) for _ in range(3))))
def test_rpy_reads_back_the_rotation(angles: tuple[float, float, float]) -> None:
    roll, pitch, yaw = angles
    rotation = (
        pin.utils.rotate("z", yaw) @ pin.utils.rotate("y", pitch) @ pin.utils.rotate("x", roll)
    )
    r, p, y = rpy(rotation)
    again = pin.utils.rotate("z", y) @ pin.utils.rotate("y", p) @ pin.utils.rotate("x", r)
    np.testing.assert_allclose(again, rotation, atol=1e-9)


# --- GET /api/robot/urdf and `scara-lab urdf` ------------------------------------------


@pytest.fixture(scope="module")
def client() -> TestClient:
    return TestClient(create_app())


def test_api_gives_the_urdf_with_overrides(client: TestClient) -> None:
    r = client.get("/api/robot/urdf", params={"m3": 3.5, "a1": 0.3})
    assert r.status_code == 200
    assert r.headers["content-type"].startswith("application/xml")
    assert r.text == urdf({"m3": 3.5, "a1": 0.3})
    assert client.get("/api/robot/urdf").text == urdf()


@pytest.mark.parametrize(
    ("query", "field"),
    [
        ({"m3": "-1"}, "m3"),
        ({"m3": "heavy"}, "m3"),
        ({"a1": "nan"}, "a1"),
        ({"a1": "1e300"}, "a1"),
        ({"mass": "1"}, "mass"),
    ],
)
def test_api_refuses_bad_parameters_naming_them(
    client: TestClient, query: dict[str, str], field: str
) -> None:
    r = client.get("/api/robot/urdf", params=query)
    assert r.status_code == 422
    assert r.json()["detail"][0]["loc"] == ["query", field]


def test_cli_writes_the_urdf(capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["urdf", "--param", "m3=3.5"]) == 0
    assert capsys.readouterr().out == urdf({"m3": 3.5})


@pytest.mark.parametrize("arg", ["m3=-1", "m3", "m3=abc", "colour=3"])
def test_cli_refuses_bad_parameters_in_one_line(
    capsys: pytest.CaptureFixture[str], arg: str
) -> None:
    assert main(["urdf", "--param", arg]) == 2
    captured = capsys.readouterr()
    assert captured.out == ""
    assert captured.err.startswith("scara-lab: ") and captured.err.count("\n") == 1
