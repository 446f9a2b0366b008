"""The singular set of 2(c) as a set of solutions, and the size of the Jacobians (2b).

By hand: det ²J = a1 a2 sin θ2, zero for θ2 = 0 and θ2 = π modulo 2π, over all real q
(the i600's joint limits do not matter); J⃗ is 2 × 4 (V and ω, one column per joint), ⁰J
6 × 4.
"""

from __future__ import annotations

import pytest
import sympy as sp

from models.answers import answer_check as ac
from models.answers.answer_check.conditions import check_set, check_shape
from models.answers.notation import NotationError


def _set(text: str) -> tuple[str, tuple[str, ...]]:
    _shown, r = check_set(ac.catalogue()["singular_set"], text)
    return r.verdict, r.codes


@pytest.mark.parametrize(
    "text",
    [
        "θ2 = 0 [π]",
        "θ2 = 0 mod π",
        "th2 = 0 (mod pi)",
        "θ2 = kπ",
        "θ2 = k*pi",
        "sin θ2 = 0",
        "s2 = 0",
        "a1 a2 s2 = 0",
        "θ2 = 0 ou θ2 = π",
        "θ2 = 0 or θ2 = -π",
        "θ2 ∈ {0, π}",
        "θ2 = π [π]",
    ],
)
def test_the_forms_of_the_singular_set(text: str) -> None:
    assert _set(text) == ("right", ())


def test_a_missing_solution_is_named_and_an_extra_one_too() -> None:
    assert _set("θ2 = 0") == ("wrong", ("set_missing",))
    _shown, r = check_set(ac.catalogue()["singular_set"], "θ2 = 0 [2π]")
    assert r.issues[0].data["values"] == [sp.pi]
    assert _set("θ2 = π/2 [π]") == ("wrong", ("set_missing", "set_extra"))
    assert _set("cos θ2 = 0") == ("wrong", ("set_missing", "set_extra"))


@pytest.mark.parametrize(
    ("text", "kind"),
    [
        ("θ1 = 0", "condition_variable"),
        ("θ2 = 0 [1]", "condition_period"),
        ("θ2 == 0", "condition_format"),
        ("θ2 ∈ 0, π", "condition_format"),
        ("θ2 = __import__('os')", "unexpected_symbol"),
    ],
)
def test_conditions_refused(text: str, kind: str) -> None:
    with pytest.raises(NotationError) as caught:
        _set(text)
    assert caught.value.kind == kind


def test_sizes_of_the_jacobians() -> None:
    q = ac.catalogue()["J_vec_shape"]
    for text in ("2x4", "2 × 4", "(2, 4)", "2*4"):
        assert check_shape(q, text)[1].verdict == "right", text
    r = check_shape(q, "6 x 4")[1]
    assert r.codes == ("other_shape",) and r.data["label"].text == "⁰J"
    assert check_shape(q, "4x2")[1].codes == ("wrong_shape_answer",)
    assert check_shape(ac.catalogue()["J_R0_shape"], "6x4")[1].verdict == "right"
    with pytest.raises(NotationError) as caught:
        check_shape(q, "deux par quatre")
    assert caught.value.kind == "shape_format"
