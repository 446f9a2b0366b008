"""Matrices and vectors checked whole: the forms they are typed in, the grid of verdicts,
the size, unit vectors, and errors carried from the student's own factors.

Expected values written by hand from the DH table (θ3 = 0): ⁰A₁ = [[c1, −s1, 0, a1 c1],
[s1, c1, 0, a1 s1], [0, 0, 1, 0], [0, 0, 0, 1]], ¹A₂ = [[c2, s2, 0, a2 c2], [s2, −c2, 0,
a2 s2], [0, 0, −1, 0], [0, 0, 0, 1]] (z₂ = −z₀), ⁰A₂ = [[c12, s12, 0, a1 c1 + a2 c12],
[s12, −c12, 0, a1 s1 + a2 s12], [0, 0, −1, 0], [0, 0, 0, 1]], ⁰A₄ as in
test_student_answers; at q = 0, ⁰A₄ = [[1, 0, 0, a1 + a2], [0, −1, 0, 0], [0, 0, −1, d4],
[0, 0, 0, 1]]; ω = (θ̇1 + θ̇2 + θ̇4) z₀, V_E = a1 θ̇1 y₁ − a2 (θ̇1 + θ̇2) y₂ − ḋ3 z₀ (y₂ points
against the arm's left normal, since z₂ = −z₀).
"""

from __future__ import annotations

import pytest

from models.answers import answer_check as ac
from models.answers.notation import NotationError
from models.answers.notation_matrix import split_matrix

A1 = "c1, -s1, 0, a1 c1; s1, c1, 0, a1 s1; 0, 0, 1, 0; 0, 0, 0, 1"
A2 = "c2, s2, 0, a2 c2; s2, -c2, 0, a2 s2; 0, 0, -1, 0; 0, 0, 0, 1"
A02 = "c12, s12, 0, a1 c1 + a2 c12; s12, -c12, 0, a1 s1 + a2 s12; 0, 0, -1, 0; 0, 0, 0, 1"
A04_ROWS = [
    ["c124", "s124", "0", "a1 c1 + a2 c12"],
    ["s124", "-c124", "0", "a1 s1 + a2 s12"],
    ["0", "0", "-1", "d4 - d3"],
    ["0", "0", "0", "1"],
]


def _latex(rows: list[list[str]], env: str = "bmatrix") -> str:
    body = r" \\ ".join(" & ".join(r) for r in rows)
    return rf"\begin{{{env}}} {body} \end{{{env}}}"


@pytest.mark.parametrize(
    "answer",
    [
        "; ".join(", ".join(r) for r in A04_ROWS),
        "\n".join(" & ".join(r) for r in A04_ROWS),
        _latex(A04_ROWS),
        _latex(A04_ROWS, "pmatrix"),
        "[" + ", ".join("[" + ", ".join(r) + "]" for r in A04_ROWS) + "]",
        A04_ROWS,  # a JSON array of arrays
    ],
)
def test_a04_whole_in_every_form(answer: object) -> None:
    r = ac.check_whole("A04", answer)  # type: ignore[arg-type]
    assert r.verdict == "right" and r.codes == ()
    assert len(r.entry_verdicts()) == 16


def test_one_wrong_entry_is_marked_in_the_grid_with_its_hint() -> None:
    rows = [list(r) for r in A04_ROWS]
    rows[2][3] = "d3 - d4"
    r = ac.check_whole("A04", rows)
    assert r.verdict == "wrong"
    bad = {k: v for k, v in r.entry_verdicts().items() if v != "right"}
    assert bad == {"A04[2,3]": "wrong"}
    assert r.grid[2][3].result is not None and r.grid[2][3].result.hint == "sign"
    assert r.codes == ("entries_wrong",) and r.issues[0].data["count"] == 1


def test_an_unreadable_entry_is_an_entry_of_the_grid() -> None:
    rows = [list(r) for r in A04_ROWS]
    rows[0][0] = "c124 +"
    r = ac.check_whole("A04", rows)
    assert r.verdict == "wrong" and r.grid[0][0].verdict == "invalid"
    assert r.grid[0][0].error is not None and r.grid[0][0].error.kind == "missing_operand"


def test_a_wrong_size_gets_a_sentence_not_a_grid() -> None:
    r = ac.check_whole("A04", "; ".join(", ".join(r[:3]) for r in A04_ROWS[:3]))
    assert r.verdict == "wrong" and r.grid == () and r.codes == ("wrong_shape",)
    assert (r.issues[0].data["got_rows"], r.issues[0].data["got_cols"]) == (3, 3)
    r = ac.check_whole("A04", "c124, s124, 0, 0; s124; 0; 0")
    assert r.codes == ("ragged_rows",)


def test_matrix_refusals() -> None:
    with pytest.raises(NotationError) as caught:
        ac.check_whole("A04", r"\begin{vmatrix} a & b \end{vmatrix}")
    assert caught.value.kind == "matrix_environment"
    with pytest.raises(NotationError) as caught:
        ac.check_whole("A04", "c124, , 0, 1")
    assert caught.value.kind == "matrix_empty_entry"
    with pytest.raises(NotationError):
        split_matrix("; ".join(["0"] * 9))


def test_the_decimal_comma_is_not_a_separator() -> None:
    assert split_matrix("0,5, a1; 1, 0") == [["0,5", "a1"], ["1", "0"]]


def test_the_steps_of_1b_and_q_zero() -> None:
    assert ac.check_whole("A1", A1).verdict == "right"
    assert ac.check_whole("A2", A2).verdict == "right"
    assert ac.check_whole("A02", A02).verdict == "right"
    q0 = "1, 0, 0, a1 + a2; 0, -1, 0, 0; 0, 0, -1, d4; 0, 0, 0, 1"
    assert ac.check_whole("A04_q0", q0).verdict == "right"
    r = ac.check_whole("A04_q0", "1, 0, 0, a1 + a2; 0, 1, 0, 0; 0, 0, 1, d4; 0, 0, 0, 1")
    assert {k for k, v in r.entry_verdicts().items() if v != "right"} == {
        "A04_q0[1,1]",
        "A04_q0[2,2]",
    }
    assert r.codes == ("entries_wrong", "look_at_q0")  # the scene at q = 0 shows R4
    # Entry by entry too.
    assert ac.check_text("A1[0,1]", "-s1")[1].verdict == "right"
    assert ac.check_text("A02[1,3]", "a1 s1 + a2 s12")[1].verdict == "right"


def test_a_product_consistent_with_the_students_own_factors_names_the_factor() -> None:
    wrong_a2 = A2.replace("-c2", "c2")  # entry (2, 2) of ¹A₂ has the wrong sign
    carried = "c12, -sin(th1 - th2), 0, a1 c1 + a2 c12; s12, cos(th1 - th2), 0, a1 s1 + a2 s12"
    carried += "; 0, 0, -1, 0; 0, 0, 0, 1"  # ⁰A₁ times that ¹A₂
    r = ac.check_whole("A02", carried, {"A1": A1, "A2": wrong_a2})
    assert r.verdict == "wrong" and r.consistent and r.codes[0] == "consistent_with_own"
    data = r.issues[0].data
    assert [f.text for f in data["factors"]] == ["⁰A₁", "¹A₂"]
    assert [w.text for w in data["where"]] == ["¹A₂ (2, 2)"]
    # Not the product of the own factors: no such hint.
    r = ac.check_whole("A02", A02.replace("-c12", "c12"), {"A1": A1, "A2": wrong_a2})
    assert not r.consistent and "consistent_with_own" not in r.codes


@pytest.mark.parametrize(
    ("quantity", "text"),
    [
        ("omega_4", "(th1d + th2d + th4d) z0"),
        ("omega_4", "(θ̇1 + θ̇2 + θ̇4) \\vec{z}_0"),
        ("omega_4", "-(th1d + th2d + th4d) z2 + 0 x1"),
        ("omega_4", "0; 0; th1d + th2d + th4d"),
        ("omega_4", "(0, 0, th1d + th2d + th4d)"),
        ("v_E", "a1 th1d y1 - a2 (th1d + th2d) y2 - d3d z0"),
        ("v_E", "a1 th1d y_1 - a2 (th1d + th2d) y⃗2 - d3d z⃗0"),
    ],
)
def test_vectors_with_unit_vectors_or_components(quantity: str, text: str) -> None:
    assert ac.check_whole(quantity, text).verdict == "right"


def test_a_vector_says_which_component_is_wrong() -> None:
    r = ac.check_whole("v_E", "a1 th1d y1 - a2 (th1d + th2d) y2 + d3d z0")
    assert {k for k, v in r.entry_verdicts().items() if v != "right"} == {"v_E[2]"}
    assert r.grid[2][0].result is not None and r.grid[2][0].result.hint == "sign"
    with pytest.raises(NotationError) as caught:
        ac.check_whole("v_E", "a1 th1d")
    assert caught.value.kind == "vector_expected"
    assert ac.check_whole("v_E", "a; b").codes == ("wrong_size",)


def test_the_velocities_of_the_centres_of_mass() -> None:
    # G1 = lG1 x1: V_G1 = lG1 θ̇1 y1.
    assert ac.check_whole("V_G1", "lG1 th1d y1").verdict == "right"
    r = ac.check_whole("V_G1", "lG1 th1d x1")
    assert r.verdict == "wrong"
    # G2 = O1 + lG2 x2: V_G2 = a1 θ̇1 y1 − lG2 (θ̇1 + θ̇2) y2 (y2 = −y of the arm).
    assert ac.check_whole("V_G2", "a1 th1d y1 - lG2 (th1d + th2d) y2").verdict == "right"
    assert ac.check_whole("V_G2", "a1 th1d y1 + lG2 th2d y2").verdict == "wrong"


def test_the_vector_jacobian_cell_by_cell() -> None:
    """J⃗: column i is z_{i−1} × O_{i−1}E over z_{i−1} (revolute), z₂ over 0 (d3). By hand:
    z0 × O0E = a1 y1 − a2 y2 (y2 points against the arm's left normal), z1 × O1E = −a2 y2,
    z2 = −z0, z3 = z0; θ4 moves E along no direction (E on the axis of joint 4)."""
    right = [["a1 y1 - a2 y2", "-a2 y2", "z2", "0"], ["z0", "z1", "0", "z3"]]
    r = ac.check_whole("J_vec", right)
    assert r.verdict == "right"
    assert set(r.entry_verdicts()) == {f"J_R0[{i},{j}]" for i in range(6) for j in range(4)}
    wrong = [["a1 y1", "-a2 y2", "z0", "0"], ["z0", "z0", "0", "z3"]]
    r = ac.check_whole("J_vec", wrong)
    assert [[e.verdict for e in row] for row in r.grid] == [
        ["wrong", "right", "wrong", "right"],
        ["right", "right", "right", "right"],
    ]
    cell = r.grid[0][2].result
    assert cell is not None and cell.codes[:2] == ("wrong_component", "sign")
    assert r.codes == ("entries_wrong", "jacobian_columns")
    assert ac.check_whole("J_vec", [["0", "0"], ["0", "0"]]).codes == ("wrong_shape",)
    r = ac.check_whole("J_vec", [["a1", "0", "0", "0"], ["0", "0", "0", "0"]])
    assert r.grid[0][0].error is not None and r.grid[0][0].error.kind == "vector_expected"


def test_one_formula_for_a_whole_matrix_is_not_a_matrix() -> None:
    from models.answers.notation import NotationError

    with pytest.raises(NotationError) as info:
        ac.check_whole("A04", "a1 c1 + a2 c12")
    assert info.value.kind == "matrix_expected"
    assert info.value.message("en").startswith("⁰A₄ is a 4×4 matrix, not one formula")
    # A vector's components, or one row, are still a size to discuss, not a refusal.
    assert ac.check_whole("A04", "c124; s124").codes == ("wrong_shape",)
