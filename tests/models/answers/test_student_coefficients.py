""" "Run my model" with the student's B and C: the true ones give the true b exactly and
conserve energy, the printed ones drift, a wrong size or entry is refused naming it."""

from __future__ import annotations

import numpy as np
import pytest
import sympy as sp

from models.answers import student_coefficients as sc
from models.answers import student_model as sm
from models.derivation.derive import derive
from tests.support.run_model import RIGHT_B, RIGHT_C, printed_b_and_c, printed_tau


def zero(m: sp.Matrix) -> bool:
    return all(sp.simplify(e) == 0 for e in m)


def test_the_true_b_and_c_give_exactly_the_true_b_with_the_true_h() -> None:
    d = derive()
    truth = sm.true_model()
    for model in (sc.coefficient_model(d.B, d.C), sc.read_coefficients(RIGHT_B, RIGHT_C)):
        assert zero(model.H - d.H) and zero(model.b - truth.b)
        assert model.held == ()


def test_the_true_b_and_c_conserve_energy_and_the_printed_ones_drift() -> None:
    q0 = (0.0, 0.0, 0.1, 0.0)
    right = sm.run_beside_true(sc.read_coefficients(RIGHT_B, RIGHT_C), q0, None, cpu_seconds=10)
    printed = sm.run_beside_true(sc.read_coefficients(*printed_b_and_c()), q0, None, 10)
    e0 = right.energy_true[0]
    assert right.conserves and right.drift_student < 1e-7 * e0
    assert len(printed.t) == sm.SAMPLES and printed.stopped_student is None
    assert printed.drift_student > 0.1 * e0 and not printed.conserves
    # Only the velocity terms differ from the printed τ's model (whose H is the true one
    # over θ1, θ2, θ4 and d3 is decoupled): the same run, the same energy.
    from_tau = sm.run_beside_true(sm.read_model(printed_tau()), q0, None, cpu_seconds=10)
    assert np.allclose(printed.energy_student, from_tau.energy_student, rtol=1e-6)


@pytest.mark.parametrize(
    ("b", "c", "kind", "matrix", "entry"),
    [
        ("0 & 0; 0 & 0", RIGHT_C, "wrong_shape", "B", None),
        (RIGHT_B, [["0"] * 4] * 4, "wrong_shape", "C", None),
        (RIGHT_B, [["0"] * 6] * 3 + [["0"] * 5], "wrong_shape", "C", None),
        (RIGHT_B, [["0"] * 6] * 3 + [["0"] * 5 + ["a1 +"]], "unreadable", "C", (3, 5)),
        ([["0"] * 4] * 3 + [["0", "th2dd", "0", "0"]], RIGHT_C, "acceleration", "B", (3, 1)),
        (
            [["0"] * 4] * 3 + [["0", "__import__('os')", "0", "0"]],
            RIGHT_C,
            "unreadable",
            "B",
            (3, 1),
        ),
    ],
)
def test_b_or_c_that_cannot_make_a_model_is_refused_naming_it(
    b: object, c: object, kind: str, matrix: str, entry: tuple[int, int] | None
) -> None:
    with pytest.raises(sm.ModelError) as info:
        sc.read_coefficients(b, c)  # type: ignore[arg-type]
    error = info.value
    assert (error.kind, error.matrix, error.entry) == (kind, matrix, entry)
    if kind == "wrong_shape":
        assert error.shape == sc.COEFFICIENTS[matrix]


def test_a_student_h_given_with_b_and_c_replaces_the_true_one() -> None:
    d = derive()
    # The true H as text, printed from the derivation (the reader reads sympy's names).
    true_h = [[sp.sstr(d.H[i, j]) for j in range(4)] for i in range(4)]
    model = sc.read_coefficients(RIGHT_B, RIGHT_C, true_h)
    assert zero(model.H - d.H) and model.held == ()
    q0 = (0.0, 0.0, 0.1, 0.0)
    assert sm.run_beside_true(model, q0, None, cpu_seconds=10).conserves
    diagonal = "I4 & 0 & 0 & 0; 0 & I4 & 0 & 0; 0 & 0 & 0 & 0; 0 & 0 & 0 & I4"
    wrong = sc.read_coefficients(RIGHT_B, RIGHT_C, diagonal)
    assert wrong.held == (2,)  # no d̈3 in that H: held, as for a τ without it
    run = sm.run_beside_true(wrong, q0, None, cpu_seconds=10)
    assert not run.conserves and run.drift_student > 0.1 * run.energy_true[0]
    with pytest.raises(sm.ModelError) as info:
        sc.read_coefficients(RIGHT_B, RIGHT_C, "1 & 0; 0 & 1")
    assert (info.value.kind, info.value.matrix, info.value.shape) == ("wrong_shape", "H", (4, 4))
