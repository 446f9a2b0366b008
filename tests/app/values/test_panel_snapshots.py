"""Snapshots (syrupy) of the panel values at named poses, plus the facts a reviewer checks by hand.

What is snapshotted, per pose: the ``numbers`` part of :func:`app.values.panels.panel_values` (the
fields of ``models.evaluate``), ``status`` and ``readout``. Once: ``units`` and ``C_pairs``,
the ``formulas`` as LaTeX for each θ3 choice, the exercise's verdicts, and one MathML sample
of a formula and of live numbers (to pin the typesetting).

Floats are rounded to 9 significant digits and anything below 1e-12 in magnitude is written 0
(so ``-0.0``, ``6e-17`` and last-ulp changes do not flap); each innermost list of numbers (a
matrix row, a vector) is one line ``"[a, b, c]"`` so that the file reads like the panels.
Update with ``python -m pytest tests/app/values/test_panel_snapshots.py --snapshot-update``.
"""

from __future__ import annotations

import itertools
import math
from typing import Any

import numpy as np
import pytest

from app.values.panels import panel_values
from app.values.state import StudentState
from models.derivation.robot import JOINTS

SIGNIFICANT = 9
ZERO_BELOW = 1e-12


def _num(x: float) -> float:
    x = float(x)
    if abs(x) < ZERO_BELOW:
        return 0.0
    return float(f"{x:.{SIGNIFICANT}g}")


def _is_number(x: Any) -> bool:
    return isinstance(x, int | float) and not isinstance(x, bool)


def compact(value: Any) -> Any:
    """Rounded, with every innermost list of numbers as one readable line."""
    if isinstance(value, dict):
        return {k: compact(v) for k, v in value.items()}
    if isinstance(value, list | tuple):
        if value and all(_is_number(v) for v in value):
            return "[" + ", ".join(f"{_num(v):.{SIGNIFICANT}g}" for v in value) + "]"
        return [compact(v) for v in value]
    if _is_number(value):
        return _num(value)
    return value


def _corner(signs: tuple[int, ...]) -> StudentState:
    """Each joint at its lower (-1) or upper (+1) limit, moving at its top speed that way."""
    q = tuple(j.upper if s > 0 else j.lower for j, s in zip(JOINTS, signs, strict=True))
    qd = tuple(s * j.max_speed for j, s in zip(JOINTS, signs, strict=True))
    return StudentState(q=q, qd=qd)  # type: ignore[arg-type]


POSES: dict[str, StudentState] = {
    # Question 1(b): the check at q = 0 (also the stretched arm, θ2 = 0).
    "q1b_q_zero": StudentState(),
    "stretched_theta2_0_moving": StudentState(
        q=(0.4, 0.0, 0.1, -0.6), qd=(0.5, 1.0, 0.2, -1.0), qdd=(1.0, -0.5, 0.3, 2.0)
    ),
    "folded_theta2_pi": StudentState(
        q=(-0.3, math.pi, 0.05, 0.2), qd=(0.3, -0.4, 0.1, 0.5), qdd=(0.2, 0.1, -0.3, 0.0)
    ),
    "near_singular_theta2_0_05": StudentState(q=(0.2, 0.05, 0.1, 0.0), qd=(0.1, 0.1, 0.0, 0.0)),
    "typical_reach_en": StudentState(
        q=(0.5, 1.2, 0.1, -0.7),
        qd=(1.0, -1.5, 0.3, 2.0),
        qdd=(2.0, -3.0, 0.5, 4.0),
        lang="en",
    ),
    "typical_left_elbow": StudentState(
        q=(-1.2, -1.9, 0.18, 2.5), qd=(-2.0, 3.0, -0.5, 5.0), qdd=(-1.0, 0.5, 2.0, -3.0)
    ),
    "typical_theta3_half_pi": StudentState(
        q=(0.8, -0.7, 0.02, 1.0),
        qd=(0.6, 0.9, -0.2, -1.5),
        qdd=(0.5, -1.0, 1.0, 0.5),
        theta3="pi/2",
    ),
    "typical_custom_params_no_gravity": StudentState(
        q=(0.3, 0.9, 0.1, 0.4),
        qd=(0.7, -0.4, 0.15, 1.1),
        qdd=(1.2, 0.8, -0.6, 0.3),
        params={"a1": 0.4, "a2": 0.25, "d4": -0.05, "m3": 3.0, "g": 0.0},
    ),
    "outside_limits_over_speed": StudentState(
        q=(2.0, 0.5, 0.25, 0.0), qd=(7.0, 13.0, 1.2, 21.0), lang="en"
    ),
    **{
        "corner_" + "".join("+" if s > 0 else "-" for s in signs): _corner(signs)
        for signs in itertools.product((-1, 1), repeat=4)
    },
}


def _describe(state: StudentState) -> dict[str, Any]:
    return {
        "q": list(state.q),
        "qd": list(state.qd),
        "qdd": list(state.qdd),
        "params": dict(state.params),
        "lang": state.lang,
        "theta3": state.theta3,
    }


def _panel(state: StudentState) -> dict[str, Any]:
    values = panel_values(state)
    numbers = {k: v for k, v in values["numbers"].items() if k not in ("units", "C_pairs")}
    return compact(
        {
            "state": _describe(state),
            "numbers": numbers,
            "status": values["status"],
            "readout": values["readout"],
        }
    )


@pytest.mark.parametrize("pose", list(POSES))
def test_panel_values_at_named_poses(pose: str, snapshot: Any) -> None:
    assert _panel(POSES[pose]) == snapshot


def _latex_only(value: Any) -> Any:
    if isinstance(value, dict) and set(value) == {"latex", "mathml"}:
        return value["latex"]
    if isinstance(value, dict):
        return {k: _latex_only(v) for k, v in value.items()}
    if isinstance(value, list):
        return [_latex_only(v) for v in value]
    return value


@pytest.mark.parametrize("theta3", ["0", "pi/2"])
def test_formulas_latex(theta3: str, snapshot: Any) -> None:
    formulas = panel_values(StudentState(theta3=theta3))["formulas"]
    assert _latex_only(formulas) == snapshot


def test_mathml_sample_pins_the_typesetting(snapshot: Any) -> None:
    values = panel_values(StudentState())
    sample = {
        "formula A04 (MathML)": values["formulas"]["A04"]["mathml"],
        "live A04 at q = 0 (MathML)": values["live"]["A04"],
        "live det_J_R2 at q = 0 (MathML)": values["live"]["det_J_R2"],
    }
    assert sample == snapshot


def test_units_c_pairs_exercise_and_notice(snapshot: Any) -> None:
    values = panel_values(StudentState(lang="en"))
    exercise = [
        {
            "id": e["id"],
            "question": e["question"],
            "label": e["label"],
            "matches": e["matches"],
            "printed": e["printed"]["latex"],
            "derived": e["derived"]["latex"],
            "difference": e["difference"]["latex"] if e["difference"] else None,
            "mismatched_entries": e["mismatched_entries"],
        }
        for e in values["exercise"]
    ]
    assert {
        "units": values["numbers"]["units"],
        "C_pairs": values["numbers"]["C_pairs"],
        "exercise": exercise,
        "illustrative": values["illustrative"],
    } == snapshot


# Facts checked by hand against the exercise (independent of the snapshot files).


def test_q_zero_matches_question_1b_by_hand() -> None:
    values = panel_values(StudentState())
    n = values["numbers"]
    # a1 + a2 = 0.6 along x0; x4 = x0, z4 = -z0 (three rotations by π about x); z = d4.
    np.testing.assert_allclose(
        n["A04"],
        [[1, 0, 0, 0.6], [0, -1, 0, 0], [0, 0, -1, -0.02], [0, 0, 0, 1]],
        atol=1e-12,
    )
    assert n["det_J_R2"] == pytest.approx(0.0, abs=1e-15)
    assert n["det_J_R0"] == pytest.approx(0.0, abs=1e-15)
    assert n["singular"] is True
    assert values["status"]["singularity_level"] == "singular"
    assert n["outside_limits"] == []
    # At rest: no velocity, no kinetic energy; τ is gravity alone, all on d3 (m3 g, up: -z0).
    assert n["v_E"] == [0.0, 0.0, 0.0] and n["T"] == 0.0
    np.testing.assert_allclose(n["tau"], n["G"], atol=1e-12)
    np.testing.assert_allclose(n["G"], [0.0, 0.0, -2.19 * 9.81, 0.0], atol=1e-12)
    assert values["readout"]["E"] == "x = 600.0 mm, y = 0.0 mm, z = -20.0 mm"


def test_stretched_and_folded_arm_are_singular_by_hand() -> None:
    for name in ("stretched_theta2_0_moving", "folded_theta2_pi"):
        values = panel_values(POSES[name])
        n = values["numbers"]
        assert n["singular"] is True, name
        assert n["det_J_R2"] == pytest.approx(0.0, abs=1e-15), name
        assert values["status"]["messages"][0]["level"] == "error", name
    folded = panel_values(POSES["folded_theta2_pi"])["numbers"]
    assert folded["outside_limits"] == ["theta2"]  # ±150° on the i600
    # Folded: E at |a1 - a2| = 0.05 m from the axis.
    assert math.hypot(folded["A04"][0][3], folded["A04"][1][3]) == pytest.approx(0.05)


def test_corners_are_inside_the_limits_and_at_top_speed() -> None:
    corners = [name for name in POSES if name.startswith("corner_")]
    assert len(corners) == 16
    for name in corners:
        values = panel_values(POSES[name])
        n = values["numbers"]
        assert n["outside_limits"] == [] and n["over_speed_limits"] == [], name
        assert n["singular"] is False, name
        # |det ²J| = a1 a2 |sin θ2| with θ2 = ±150°.
        assert abs(n["det_J_R2"]) == pytest.approx(0.325 * 0.275 * 0.5, rel=1e-12), name
        assert values["status"]["singularity_level"] == "ok", name
    beyond = panel_values(POSES["outside_limits_over_speed"])["numbers"]
    assert beyond["outside_limits"] == ["theta1", "d3"]
    assert beyond["over_speed_limits"] == ["theta1", "theta2", "d3", "theta4"]


def test_near_singular_level() -> None:
    status = panel_values(POSES["near_singular_theta2_0_05"])["status"]
    assert status["singularity_level"] == "near"
    assert status["singularity_index"] == pytest.approx(math.sin(0.05))
    assert status["messages"][0]["level"] == "warning"


def test_compact_rounding() -> None:
    assert compact([1.0000000000000002, -0.0, 6e-17, 0.6000000000000001]) == "[1, 0, 0, 0.6]"
    assert compact({"x": 1 / 3, "ok": True, "names": ["d3"]}) == {
        "x": 0.333333333,
        "ok": True,
        "names": ["d3"],
    }
    assert compact([[1, 2], [3, 4.5]]) == ["[1, 2]", "[3, 4.5]"]
