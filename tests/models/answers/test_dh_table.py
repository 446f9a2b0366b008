"""models.answers.dh_table: a student's DH table of question 1(a) judged against the Cobra's
geometry: right, right in another convention, or wrong with the first broken rule of each
row; the free choices; hostile cells refused by models.answers.dh_cells."""

from __future__ import annotations

import copy

import numpy as np
import pytest
import sympy as sp
from hypothesis import given
from hypothesis import strategies as st

from models.answers import dh_texts
from models.answers.dh_cells import COLUMNS, MAX_CELL_LENGTH, DHCellError, read_table
from models.answers.dh_table import check, figure_frames, printed_cells, student_frames
from models.derivation import symbols as s
from models.derivation.q1_geometric_model import cumulative_transforms, elementary_transforms
from models.derivation.robot import DEFAULT_PARAMS

PRINTED = printed_cells()


def changed(**cells: str) -> list[list[str]]:
    """The printed table with some cells changed: ``alpha2="0"``, ``d4="20"``…"""
    table = copy.deepcopy(PRINTED)
    for key, text in cells.items():
        column, row = key[:-1], int(key[-1])
        table[row - 1][COLUMNS.index(column)] = text
    return table


def problems(table: list[list[str]]) -> list[tuple[int, str | None, str]]:
    return [(p.row, p.column, p.rule) for p in check(table).problems]


def test_the_printed_table_is_the_exercises_as_typed() -> None:
    assert PRINTED == [
        ["0", "a1", "θ1", "0"],
        ["π", "a2", "θ2", "0"],
        ["π", "0", "0", "d3"],
        ["π", "0", "θ4", "d4"],
    ]


def test_the_printed_table_is_right_in_the_figures_convention_with_no_choice() -> None:
    verdict = check(PRINTED)
    assert (verdict.verdict, verdict.convention, verdict.choices, verdict.problems) == (
        "right",
        "figure",
        (),
        (),
    )


def test_the_printed_numbers_in_mm_are_the_same_table() -> None:
    table = [["0", "325", "th1", "0"], ["pi", "275", "theta2", "0"], ["pi", "0", "0", "q3"]]
    table.append(["π", "0", "θ4", "-20"])
    assert check(table).convention == "figure"


def test_the_nb_variant_is_right_and_its_choice_is_named() -> None:
    verdict = check(printed_cells(sp.pi / 2))
    assert (verdict.verdict, verdict.convention) == ("right", "figure")
    assert [(c.code, c.data) for c in verdict.choices] == [("theta3", {"value": "π/2"})]
    assert "x3 is along y2" in dh_texts.choice_text(verdict.choices[0], "en")


def test_the_students_frames_of_the_printed_table_are_models_0A1_to_0A4() -> None:
    q = (0.3, -1.1, 0.05, 2.0)
    subs = dict(zip(s.q, q, strict=True)) | {
        s.a1: DEFAULT_PARAMS["a1"],
        s.a2: DEFAULT_PARAMS["a2"],
        s.d4: DEFAULT_PARAMS["d4"],
    }
    expected = [
        np.array(m.subs(subs), dtype=float) for m in cumulative_transforms(elementary_transforms())
    ]
    frames = student_frames(read_table(PRINTED), q)
    assert np.allclose(frames, expected, atol=1e-12)
    assert np.allclose(figure_frames(q), expected, atol=1e-12)


@pytest.mark.parametrize(
    ("table", "relations", "choices"),
    [
        # z1 points down: θ2 turns the other way
        (changed(alpha1="π", alpha2="0"), ["−θ2"], []),
        (changed(theta2="-θ2"), ["−θ2"], []),
        # an offset of π on θ1
        (changed(theta1="θ1 + π"), ["θ1 + π"], []),
        (changed(theta1="θ1 - π/2", a1="a1"), None, None),
        # z2 up and d4 = +20: the quill's d3 counts upward, θ4 turns the other way
        (changed(alpha2="0", d4="20"), ["−d3", "−θ4"], ["z4_direction"]),
        (changed(d3="-d3"), ["−d3"], []),
        (changed(theta4="-θ4"), ["−θ4"], []),
    ],
)
def test_tables_of_another_convention_say_which_variable_differs(
    table: list[list[str]], relations: list[str] | None, choices: list[str] | None
) -> None:
    verdict = check(table)
    assert (verdict.verdict, verdict.convention) == ("right", "other")
    if relations is not None:
        assert [d["relation"] for d in verdict.differences] == relations
        assert all(f"figure's {r}" in dh_texts.verdict_text(verdict, "en") for r in relations)
    if choices is not None:
        assert [c.code for c in verdict.choices] == choices


@pytest.mark.parametrize(
    ("table", "codes"),
    [
        (changed(theta3="π/2"), ["theta3", "theta4_zero"]),  # θ3 not compensated in θ4
        (changed(theta4="θ4 + π/2"), ["theta4_zero"]),
        (changed(alpha4="0"), ["z4_direction"]),
        (changed(a2="0", a3="a2"), ["prismatic_axis"]),  # a2 sits in row 3
        (changed(d1="50", d2="-50"), ["origin_along_axis"]),
        (changed(theta1="θ1 + π", a1="-a1", theta2="θ2 + π"), ["x_axis"]),
        (changed(alpha1="π", alpha2="0", theta2="-θ2"), None),  # z1 down, θ2 compensated
    ],
)
def test_free_choices_keep_the_figures_convention_and_are_named(
    table: list[list[str]], codes: list[str] | None
) -> None:
    verdict = check(table)
    assert (verdict.verdict, verdict.convention) == ("right", "figure")
    if codes is not None:
        assert [c.code for c in verdict.choices] == codes
    for choice in verdict.choices:
        assert dh_texts.choice_text(choice, "fr") and dh_texts.choice_text(choice, "en")


@pytest.mark.parametrize(
    ("table", "expected"),
    [
        # z2 up with d4 still -20: d3 counts the other way, row 2's α
        (changed(alpha2="0"), [(2, "alpha", "sense_axis"), (4, "d", "origin_E")]),
        (changed(alpha1="π/2"), [(1, "alpha", "axis_direction")]),
        (changed(alpha4="π/2"), [(4, "alpha", "z4_gripper")]),
        # a2 forgotten: R3 beside the quill instead of on it
        (changed(a2="0"), [(3, "a", "axis_position")]),
        (changed(a1="a2", a2="a1"), [(1, "a", "axis_position")]),
        (changed(theta1="θ1 + π/4"), [(1, "theta", "axis_position")]),
        (changed(d4="-d4"), [(4, "d", "origin_E")]),
        (changed(d4="0"), [(4, "d", "origin_E")]),
        (changed(a3="20"), [(3, "a", "axis_position")]),
        # a variable counting the other way is named, and the walk goes on with it
        (changed(theta1="-θ1", d4="0"), [(1, "theta", "sense_variable"), (4, "d", "origin_E")]),
        (
            changed(theta2="-θ2", a2="0"),
            [(2, "theta", "sense_variable"), (3, "a", "axis_position")],
        ),
        (changed(theta1="2θ1"), [(1, "theta", "variable_form")]),
        (changed(theta1="0"), [(1, "theta", "variable_missing")]),
        # the prismatic variable in θ: named in row 3, nothing after it blamed
        (changed(theta3="d3", d3="0"), [(3, "d", "variable_place")]),
        (changed(d2="θ1"), [(2, "d", "variable_extra")]),
        (changed(theta4="θ4 + θ2"), [(4, "theta", "variable_extra")]),
    ],
)
def test_wrong_tables_name_the_first_broken_rule_of_each_row(
    table: list[list[str]], expected: list[tuple[int, str, str]]
) -> None:
    verdict = check(table)
    assert (verdict.verdict, verdict.convention) == ("wrong", None)
    assert problems(table) == expected
    for problem in verdict.problems:
        text = dh_texts.problem_text(problem, "en")
        assert text.startswith(f"Row {problem.row}")
        assert dh_texts.problem_text(problem, "fr").startswith(f"Ligne {problem.row}")


def test_the_sentence_of_alpha2_zero_says_z2_points_up() -> None:
    problem = check(changed(alpha2="0")).problems[0]
    assert dh_texts.problem_text(problem, "en").startswith(
        "Row 2, column α: z2 points up, the figure's points down"
    )


def test_r3_beside_the_quill_gives_the_distance_in_mm() -> None:
    (problem,) = check(changed(a2="0")).problems
    assert problem.data["distance"] == "275.0"


_ANGLES = st.sampled_from(["0", "π/6", "π/4", "π/3", "π/2", "2π/3", "π", "-π/2", "-π/3"])


@given(
    theta3=_ANGLES,
    theta4_zero=_ANGLES,
    compensate=st.booleans(),
    z4_up=st.booleans(),
    a2_in_row3=st.booleans(),
    z1_down=st.booleans(),
    h1=st.integers(-100, 100),
    h2=st.integers(-100, 100),
    h3=st.integers(-100, 100),
)
def test_any_table_built_from_the_figures_frames_with_free_choices_is_right(
    theta3: str,
    theta4_zero: str,
    compensate: bool,
    z4_up: bool,
    a2_in_row3: bool,
    z1_down: bool,
    h1: int,
    h2: int,
    h3: int,
) -> None:
    # R1 slid by h1 along joint 2's axis, z1 possibly down (θ2's sign then compensates),
    # R2 by h2 and R3 by h3 along their axes, a2 in row 3 (only with θ3 = 0, where
    # x3 = x2), θ3 any constant, θ4's zero anywhere, z4 up or down; d4 brings R4 to E.
    if a2_in_row3:
        theta3 = "0"
    theta4 = f"θ4 + ({theta4_zero})" + (f" + ({theta3})" if compensate else "")
    z1 = -1 if z1_down else 1
    # heights (mm): O1 = h1; O2 = h1 + z1·d2 = h2, so d2 = z1·(h2 − h1);
    # O3 = O2 − (d3 + h3); O4 = O3 + d4′ must be −d3 − 20, so d4′ = −20 − h2 + h3.
    table = [
        ["π" if z1_down else "0", "a1", "θ1", str(h1)],
        ["0" if z1_down else "π", "0" if a2_in_row3 else "a2", "-θ2" if z1_down else "θ2"],
        ["π", "a2" if a2_in_row3 else "0", theta3, f"d3 + {h3}"],
        ["0" if z4_up else "π", "0", theta4, str(-20 - h2 + h3)],
    ]
    table[1].append(str(z1 * (h2 - h1)))
    verdict = check(table)
    assert (verdict.verdict, verdict.convention, verdict.problems) == ("right", "figure", ())
    codes = {c.code for c in verdict.choices}
    assert ("z4_direction" in codes) == z4_up
    assert ("prismatic_axis" in codes) == a2_in_row3


# -- what cannot be read -------------------------------------------------------------------------


@pytest.mark.parametrize(
    ("cell", "kind"),
    [
        ("x" * 2000, "too_long"),
        ("[" * 30 + "1" + "]" * 29, "notation"),
        ("(" * 29 + ")" * 29, "notation"),
        ("NaN", "notation"),
        ("nan", "notation"),
        ("__import__('os').system('true')", "notation"),
        ("[[1, 0], [0, 1]]", "notation"),
        ("m1", "name"),
        ("th1d", "name"),
        ("", "empty"),
        ("   ", "empty"),
        ("1/0", "notation"),
    ],
)
def test_hostile_cells_are_refused_naming_row_and_column(cell: str, kind: str) -> None:
    with pytest.raises(DHCellError) as caught:
        check(changed(theta2=cell))
    error = caught.value
    assert (error.kind, error.row, error.column) == (kind, 2, "theta")
    assert dh_texts.error_text(error, "en").startswith("Row 2, column θ: ")
    assert dh_texts.error_text(error, "fr").startswith("Ligne 2, colonne θ : ")


def test_a_length_in_an_angle_cell_is_refused() -> None:
    with pytest.raises(DHCellError) as caught:
        check(changed(alpha3="a1"))
    assert (caught.value.kind, caught.value.row, caught.value.column) == ("unit", 3, "alpha")


@pytest.mark.parametrize(
    ("answer", "kind", "row"),
    [
        ([], "shape", None),
        ("0 a1 θ1 0", "shape", None),
        (None, "shape", None),
        (PRINTED[:3], "shape", None),
        ([*PRINTED[:3], ["π", "0", "θ4"]], "row_shape", 4),
        ([PRINTED[0], "π a2 θ2 0", *PRINTED[2:]], "row_shape", 2),
        ([PRINTED[0], ["π", "a2", 2, "0"], *PRINTED[2:]], "not_text", 2),
        ([PRINTED[0], ["π", "a2", [["θ2"]], "0"], *PRINTED[2:]], "not_text", 2),
    ],
)
def test_a_table_that_is_not_4_rows_of_4_strings_is_refused(
    answer: object, kind: str, row: int | None
) -> None:
    with pytest.raises(DHCellError) as caught:
        check(answer)
    assert (caught.value.kind, caught.value.row) == (kind, row)
    assert dh_texts.error_text(caught.value, "en")


def test_a_cell_is_at_most_max_cell_length_characters() -> None:
    assert check(changed(theta4="θ4" + " " * (MAX_CELL_LENGTH - 2))).verdict == "right"
    with pytest.raises(DHCellError):
        check(changed(theta4="θ4" + " " * (MAX_CELL_LENGTH - 1)))


def test_every_text_key_exists_in_both_languages() -> None:
    for section in ("verdict", "rule", "choice", "error", "note"):
        for key, table in dh_texts.texts()[section].items():
            assert set(table) >= {"fr", "en"}, (section, key)
