"""models.answers.answer_check: the catalogue, exact verdicts, and the hints for typical
mistakes."""

from __future__ import annotations

import time

import pytest
import sympy as sp

from models.answers import answer_check as ac
from models.answers.notation import NotationError, course_shorthand
from models.derivation import symbols as s
from models.derivation.derive import Derivation

# ---------------------------------------------------------------------------------------------
# The catalogue


def test_catalogue_ids_and_questions(derivation: Derivation) -> None:
    cat = ac.catalogue()

    def whole(name: str, rows: int, cols: int) -> list[str]:
        if cols == 1:
            return [name] + [f"{name}[{k}]" for k in range(rows)]
        return [name] + [f"{name}[{i},{j}]" for i in range(rows) for j in range(cols)]

    expected_ids = (
        [x for k in ("A1", "A2", "A3", "A4", "A02", "A03", "A04", "A04_q0") for x in whole(k, 4, 4)]
        + whole("omega_4", 3, 1)
        + whole("v_E", 3, 1)
        + ["J_vec"]
        + whole("J_R0", 6, 4)
        + ["J_vec_shape", "J_R0_shape"]
        + whole("J_R2", 6, 4)
        + ["det_J_R2", "det_J_R0", "singular_set"]
        + [x for k in ("V_G1", "V_G2", "V_G3") for x in whole(k, 3, 1)]
        + ["2T1", "2T2", "2T3", "2T4", "2T"]
        + [f"H[{i},{j}]" for i in range(4) for j in range(4)]
        + [f"G[{i}]" for i in range(4)]
        + ["V"]
        + [f"B[{i},{j}]" for i in range(4) for j in range(4)]
        + [f"C[{i},{k}]" for i in range(4) for k in range(6)]
        + ["tau1", "tau2", "tau3", "tau4"]
    )
    assert list(cat) == expected_ids
    for q in cat.values():
        assert q.question in ac.QUESTIONS
        assert q.label and q.latex
    grouped = ac.quantities_by_question()
    assert list(grouped) == list(ac.QUESTIONS)
    assert {f"A04[{i},{j}]" for i in range(4) for j in range(4)} < {q.id for q in grouped["1b"]}
    assert {q.id for q in grouped["2c"] if q.part_of is None} == {
        "J_R2",
        "det_J_R2",
        "det_J_R0",
        "singular_set",
    }
    assert [q.id for q in grouped["3c"]][-4:] == ["tau1", "tau2", "tau3", "tau4"]


def test_catalogue_expressions_are_the_derivation(derivation: Derivation) -> None:
    d = derivation
    cat = ac.catalogue()
    assert cat["A04[0,3]"].expr == d.A04[0, 3]
    assert cat["det_J_R2"].expr == d.det_J_R2
    assert cat["omega_4[2]"].expr == d.omega_4[2]
    assert cat["v_E[1]"].expr == d.v_E[1]
    assert cat["2T3"].expr == d.twice_T_bodies[2]
    assert cat["2T"].expr == d.twice_T
    assert cat["H[0,1]"].expr == d.H[0, 1]
    assert cat["G[2]"].expr == -s.g * s.m3
    assert cat["B[0,1]"].expr == d.B[0, 1]
    assert cat["tau4"].expr == d.tau[3]


def test_c_pair_order_follows_c_pairs(derivation: Derivation) -> None:
    """C[i,k] multiplies q̇_a q̇_b with (a, b) = C_PAIRS[k]: C[0,0] is the course's C_{1,12}."""
    cat = ac.catalogue()
    for i in range(4):
        for k, (a, b) in enumerate(s.C_PAIRS):
            q = cat[f"C[{i},{k}]"]
            assert q.expr == derivation.C[i, k]
            assert q.velocity_product == s.qd[a - 1] * s.qd[b - 1]
            assert q.label == f"C{i + 1},{a}{b}".translate(
                str.maketrans("0123456789", "₀₁₂₃₄₅₆₇₈₉")
            )
    c112 = cat["C[0,0]"].expr
    assert sp.simplify(c112 + 2 * s.a1 * sp.sin(s.theta2) * (s.m2 * s.lG2 + s.m3 * s.a2)) == 0


# ---------------------------------------------------------------------------------------------
# Right answers, several spellings

RIGHT = {
    "A04[0,3]": [
        "a1*c1 + a2*c12",
        "a1*cos(theta1) + a2*cos(theta1 + theta2)",
        "a2*c12 + a1*c1",
        "a1*c1 + a2*(c1*c2 - s1*s2)",
        "a1*cos(θ1) + a2*cos(θ1 + θ2)",
        "a₁·c₁ + a₂·c₁₂",
        "a1*c1 + a2*c12 + th3",
    ],
    "A04[0,0]": ["c124", "cos(th1 + th2 + th4)", "cos(theta1+theta2+theta4)"],
    "A04[1,1]": ["-c124", "-(c12*c4 - s12*s4)"],
    "A04[2,3]": ["d4 - d3", "-d3 + d4", "-(d3 - d4)"],
    "A04[3,3]": ["1", "c1^2 + s1^2"],
    "A04[0,2]": ["0"],
    "omega_4[2]": ["th1d + th2d + th4d", "θ̇1 + θ̇2 + θ̇4", "theta1dot + thd2 + t4d"],
    "v_E[0]": [
        "-a1*s1*th1d - a2*s12*(th1d + th2d)",
        "-(a1*s1 + a2*s12)*th1d - a2*s12*th2d",
    ],
    "v_E[2]": ["-d3d", "-ḋ3", "-d3dot"],
    "det_J_R2": ["a1*a2*s2", "a1*a2*sin(theta2)", "s2*a2*a1"],
    "det_J_R0": ["-a1*a2*s2"],
    "2T1": ["m1*lG1^2*th1d^2", "m1*lG1**2*th1d**2", "m1*l_G1^2*θ̇1²"],
    "2T2": [
        "m2*(a1^2 + lG2^2 + 2*a1*lG2*c2)*th1d^2 + m2*lG2^2*th2d^2"
        " + 2*m2*(lG2^2 + a1*lG2*c2)*th1d*th2d",
    ],
    "2T3": [
        "m3*(a1^2 + a2^2 + 2*a1*a2*c2)*th1d^2 + m3*a2^2*th2d^2 + m3*d3d^2"
        " + 2*m3*(a2^2 + a1*a2*c2)*th1d*th2d",
    ],
    "2T4": ["I4*(th1d + th2d + th4d)^2", "I4*(θ̇1 + θ̇2 + θ̇4)²"],
    "H[1,1]": ["m2*lG2^2 + m3*a2^2 + I4"],
    "H[0,1]": ["m2*lG2^2 + m3*a2^2 + a1*c2*(m2*lG2 + m3*a2) + I4"],
    "H[1,0]": ["m2*lG2^2 + m3*a2^2 + a1*c2*(m2*lG2 + m3*a2) + I4"],
    "H[2,2]": ["m3"],
    "G[2]": ["-m3*g", "-g*m3"],
    "G[0]": ["0"],
    "V": ["-m3*g*d3"],
    "B[1,0]": ["a1*s2*(m2*lG2 + m3*a2)"],
    "B[0,1]": ["-a1*s2*(m2*lG2 + m3*a2)"],
    "C[0,0]": ["-2*a1*s2*(m2*lG2 + m3*a2)"],
    "C[1,0]": ["0"],
    "tau3": ["m3*d3dd - m3*g", "m3*(d3dd - g)", "H33*d3dd - m3*g"],
    "tau4": ["I4*(th1dd + th2dd + th4dd)", "H41*th1dd + H42*th2dd + H44*th4dd"],
    "tau1": [
        "H11*th1dd + H12*th2dd + H14*th4dd - a1*s2*(m2*lG2 + m3*a2)*th2d^2"
        " - 2*a1*s2*(m2*lG2 + m3*a2)*th1d*th2d",
    ],
    "tau2": ["H21*th1dd + H22*th2dd + H24*th4dd + a1*s2*(m2*lG2 + m3*a2)*th1d^2"],
}


@pytest.mark.parametrize(
    ("quantity", "text"), [(q, t) for q, texts in RIGHT.items() for t in texts]
)
def test_right_answers_in_several_spellings(quantity: str, text: str) -> None:
    _expr, result = ac.check_text(quantity, text)
    assert result.verdict == "right", result
    assert result.hint in (None, "simplify_further", "theta3_zero")


def _ascii(expr: sp.Expr) -> str:
    """A derived expression written in the notation's ASCII names (th1, th1d, d3d, lG2, c12…)."""
    names: dict[sp.Basic, sp.Symbol] = {}
    for i, (x, v, a) in enumerate(zip(s.q, s.qd, s.qdd, strict=True)):
        stem = "d3" if i == 2 else f"th{i + 1}"
        names.update({x: sp.Symbol(stem), v: sp.Symbol(stem + "d"), a: sp.Symbol(stem + "dd")})
    names.update({sym: sp.Symbol(name) for name, sym in s.PARAMETERS.items()})
    shown = course_shorthand(expr)
    for sym in shown.free_symbols:
        if sym.name.startswith(("c_{", "s_{")):
            names[sym] = sp.Symbol(sym.name[0] + sym.name[3:-1])
    return sp.sstr(shown.xreplace(names))


def test_every_derived_result_accepted_in_plain_notation() -> None:
    slowest = 0.0
    for q in ac.catalogue().values():
        if q.kind in ("vector_matrix", "shape", "set"):
            continue  # not formulas: their own tests (test_whole_answers, test_conditions)
        if q.shape is not None:  # a whole: its entries in plain notation, as a grid
            grid = [[_ascii(q.expr[i, j]) for j in range(q.expr.cols)] for i in range(q.expr.rows)]
            assert ac.check_whole(q, grid).verdict == "right", q.id
            continue
        text = _ascii(q.expr)
        started = time.perf_counter()
        _expr, result = ac.check_text(q, text)
        slowest = max(slowest, time.perf_counter() - started)
        assert result.verdict == "right", (q.id, text, result)
        assert result.exact
    assert slowest < 1.0


# ---------------------------------------------------------------------------------------------
# Wrong answers and their hints


def _check(quantity: str, text: str) -> ac.CheckResult:
    _expr, result = ac.check_text(quantity, text)
    assert result.verdict == "wrong", result
    return result


def test_det_in_the_other_frame_names_the_frame() -> None:
    """det ⁰J = −det ²J: the mix-up names the frame, not just a sign."""
    r = _check("det_J_R2", "-a1*a2*s2")
    assert r.codes == ("other_frame",) and r.data["label"].text == "det ⁰J"
    r = _check("det_J_R0", "a1*a2*s2")
    assert r.codes == ("other_frame",) and r.data["label"].text == "det ²J"
    assert _check("det_J_R0", "-a1*a2*c2").hint == "sin_cos"


def test_sign_of_the_whole_answer() -> None:
    assert _check("G[2]", "m3*g").hint == "gravity_sign"  # 3(b): the convention is named
    assert _check("A04[2,3]", "d3 - d4").hint == "sign"
    # The printed B12 has the sign of B21 (an erratum the derivation finds): it is B21.
    r = _check("B[0,1]", "a1*s2*(m2*lG2 + m3*a2)")
    assert r.codes == ("sign", "other_quantity") and r.issues[1].data["label"].text == "B₂₁"


def test_sign_of_one_term() -> None:
    r = _check("A04[0,3]", "a1*c1 - a2*c12")
    assert r.hint == "sign_terms"
    assert r.data["terms"] == [-s.a2 * sp.cos(s.theta1 + s.theta2)]
    r = _check("omega_4[2]", "th1d + th2d - th4d")
    assert r.hint == "sign_terms" and r.data["terms"] == [-s.theta4_d]
    r = _check("tau3", "m3*d3dd + m3*g")
    assert r.hint == "sign_terms" and r.data["terms"] == [s.g * s.m3]


def test_missing_terms() -> None:
    r = _check("A04[0,3]", "a1*c1")
    assert r.codes == ("missing_terms",)
    assert r.data["terms"] == [s.a2 * sp.cos(s.theta1 + s.theta2)]
    r = _check("v_E[0]", "-a1*s1*th1d - a2*s12*th1d")
    assert r.hint == "missing_terms"
    assert r.data["terms"] == [-s.a2 * s.theta2_d * sp.sin(s.theta1 + s.theta2)]
    r = _check("2T4", "I4*(th1d^2 + th2d^2 + th4d^2)")
    assert r.hint == "missing_terms"
    assert len(r.data["terms"]) == 3
    r = _check("tau3", "m3*d3dd")
    assert r.hint == "missing_terms" and r.data["terms"] == [-s.g * s.m3]


def test_missing_coriolis_term_of_tau1() -> None:
    r = _check(
        "tau1",
        "H11*th1dd + H12*th2dd + H14*th4dd - a1*s2*(m2*lG2 + m3*a2)*th2d^2",
    )
    assert r.codes == ("missing_terms",)
    (term,) = r.data["terms"]
    coriolis = -2 * s.a1 * sp.sin(s.theta2) * (s.m2 * s.lG2 + s.m3 * s.a2) * s.theta1_d * s.theta2_d
    assert sp.expand(term - coriolis) == 0


def test_printed_signs_of_tau1_are_sign_errors() -> None:
    """τ1 as printed (+B12, +C112) has the wrong sign on both velocity terms."""
    r = _check(
        "tau1",
        "H11*th1dd + H12*th2dd + H14*th4dd + a1*s2*(m2*lG2 + m3*a2)*th2d^2"
        " + 2*a1*s2*(m2*lG2 + m3*a2)*th1d*th2d",
    )
    assert r.codes == ("sign_terms",)
    assert len(r.data["terms"]) == 2


def test_extra_terms() -> None:
    r = _check("A04[0,3]", "a1*c1 + a2*c12 + d3")
    assert r.codes == ("extra_terms",)
    assert r.data["terms"] == [s.d3]
    r = _check("omega_4[2]", "th1d + th2d + d3d + th4d")
    assert r.hint == "extra_terms" and r.data["terms"] == [s.d3_d]


def test_wrong_variable() -> None:
    r = _check("det_J_R2", "a1*a2*s1")
    assert r.hint == "wrong_variable"
    assert (r.data["used"], r.data["expected"]) == (s.theta1, s.theta2)
    r = _check("A04[0,3]", "a1*c2 + a2*c12")
    assert r.hint == "wrong_variable"
    assert (r.data["used"], r.data["expected"]) == (s.theta2, s.theta1)
    assert r.data["term"] == s.a1 * sp.cos(s.theta2)
    # 2T3 as printed: d3 where the velocity ḋ3 is meant.
    r = _check(
        "2T3",
        "m3*(a1^2 + a2^2 + 2*a1*a2*c2)*th1d^2 + m3*a2^2*th2d^2 + m3*d3^2"
        " + 2*m3*(a2^2 + a1*a2*c2)*th1d*th2d",
    )
    assert r.hint == "wrong_variable"
    assert (r.data["used"], r.data["expected"]) == (s.d3, s.d3_d)


def test_sin_for_cos() -> None:
    assert _check("A04[0,3]", "a1*s1 + a2*s12").hint == "sin_cos"
    assert _check("det_J_R2", "a1*a2*c2").hint == "sin_cos"


def test_constant_factor() -> None:
    r = _check("2T1", "m1*lG1^2*th1d^2/2")
    assert r.hint == "factor" and r.data["factor"] == sp.Rational(1, 2)
    r = _check("C[0,0]", "-a1*s2*(m2*lG2 + m3*a2)")
    assert r.hint == "factor" and r.data["factor"] == sp.Rational(1, 2)
    r = _check(
        "2T3",
        "m3*(a1^2 + a2^2 + 2*a1*a2*c2)*th1d^2 + m3*a2^2*th2d^2 + m3*d3d^2"
        " + m3*(a2^2 + a1*a2*c2)*th1d*th2d",
    )
    assert r.hint == "wrong_coefficient"
    assert r.data["terms"] == [s.theta1_d * s.theta2_d]


def test_coefficient_written_with_its_velocities() -> None:
    r = _check("B[0,1]", "-a1*s2*(m2*lG2 + m3*a2)*th2d^2")
    assert r.hint == "coefficient_only"
    assert r.data["product"] == s.theta2_d**2


def test_zero_or_not() -> None:
    assert _check("G[0]", "m3*g").hint == "should_be_zero"
    assert _check("C[1,0]", "a1*s2").hint == "should_be_zero"
    assert _check("G[2]", "0").hint == "is_not_zero"


def test_equal_only_at_some_configurations() -> None:
    r = _check("A04[0,0]", "c12")
    assert "missing_variable" in r.codes
    assert r.issues[r.codes.index("missing_variable")].data["variables"] == [s.theta4]
    configs = r.issues[r.codes.index("equal_at_some_configurations")].data["configurations"]
    assert configs == [[(s.theta4, 0)]]
    # The check of 1b at q = 0 is not the model.
    r = _check("A04[0,3]", "a1 + a2")
    assert "equal_at_some_configurations" in r.codes
    r = _check("A04[0,0]", "1")
    assert "equal_at_some_configurations" in r.codes


def test_wrong_terms_name_only_the_wrong_ones() -> None:
    r = _check("A04[0,3]", "a1*c1 + a2*c1")
    assert "wrong_terms" in r.codes
    wrong = r.issues[r.codes.index("wrong_terms")].data["terms"]
    assert wrong == [s.a2 * sp.cos(s.theta1)]
    assert r.issues[r.codes.index("missing_variable")].data["variables"] == [s.theta2]


def test_fallback_hint() -> None:
    r = _check("det_J_R2", "a1 + a2*s2^3 + d4")
    assert r.issues  # never an empty "wrong"
    assert all(code in ac.HINT_CODES for code in r.codes)


# ---------------------------------------------------------------------------------------------
# Right, with a remark


def test_right_but_not_simplified() -> None:
    _e, r = ac.check_text("A04[0,0]", "c12*c4 - s12*s4")
    assert r.verdict == "right" and r.hint == "simplify_further"
    assert r.data["simplest"] == sp.cos(s.theta1 + s.theta2 + s.theta4)


def test_potential_up_to_a_constant() -> None:
    _e, r = ac.check_text("V", "-m3*g*d3 + 5")
    assert r.verdict == "right" and r.hint == "up_to_constant"
    _e, r = ac.check_text("V", "m3*g*d3")
    assert r.verdict == "wrong" and r.hint == "sign"


def test_numerically_equal_but_not_proven() -> None:
    # |a1| = a1 for a length, but sympy only knows a1 is real.
    _e, r = ac.check_text("A04[0,3]", "sqrt(a1^2)*c1 + a2*c12")
    assert r.verdict == "right" and r.hint == "numerically_equal" and not r.exact


# ---------------------------------------------------------------------------------------------
# Exact equality


@pytest.mark.parametrize(
    ("expr", "zero"),
    [
        (sp.cos(s.theta1) ** 2 + sp.sin(s.theta1) ** 2 - 1, True),
        (sp.cos(s.theta1 + s.theta2) - sp.cos(s.theta1) * sp.cos(s.theta2), False),
        (sp.sin(2 * s.theta2) - 2 * sp.sin(s.theta2) * sp.cos(s.theta2), True),
        (sp.tan(s.theta1) * sp.cos(s.theta1) - sp.sin(s.theta1), True),
        (s.a1 * s.theta1_d - s.a1 * s.theta1_d, True),
        (s.a1 - s.a2, False),
        (sp.cos(s.theta1 / 2) ** 2 - (1 + sp.cos(s.theta1)) / 2, True),
        (1e-30 * s.a1, False),
    ],
)
def test_is_identically_zero(expr: sp.Expr, zero: bool) -> None:
    assert ac.is_identically_zero(sp.nsimplify(expr, rational=True)) is zero


def test_tiny_difference_is_wrong() -> None:
    """Exact, not numeric: a difference of 10⁻¹² is a difference."""
    _e, r = ac.check_text("det_J_R2", "a1*a2*s2 + 1/1000000000000")
    assert r.verdict == "wrong"


# ---------------------------------------------------------------------------------------------
# Reading: the bounds on top of the parser's


@pytest.mark.parametrize(
    "text",
    [
        "((10**10)**10)**10",
        "((c1**10)**10)**10",
        "(((a1^5)^5)^5)",
        "(a1**10)**3",
        "__import__('os').system('true')",
        "a1" * 300,
        "",
        "1e12**10 * 1e12**10 * 1e12**10 * 1e12**10",
    ],
)
def test_parse_answer_refuses(text: str) -> None:
    q = ac.catalogue()["A04[0,3]"]
    with pytest.raises(NotationError):
        ac.parse_answer(q, text)


def test_course_names_only_for_tau() -> None:
    assert ac.check_text("tau4", "H41*th1dd + H42*th2dd + H44*th4dd")[1].verdict == "right"
    assert ac.check_text("tau3", "H33*d3dd + G3")[1].verdict == "right"
    for text in ("H11*th1d^2", "G3"):
        with pytest.raises(NotationError) as caught:
            ac.check_text("2T", text)
        assert caught.value.kind == "course_term_elsewhere"


def _generic_lagrange(i: int) -> str:
    """τᵢ in the generic form Σⱼ Hᵢⱼ q̈ⱼ + Σⱼ Bᵢⱼ q̇ⱼ² + Σ_{a<b} C_{i,ab} q̇ₐq̇_b + Gᵢ, which
    names every coefficient and computes none."""
    v = ["th1", "th2", "d3", "th4"]
    terms = [f"H{i}{j + 1}*{v[j]}dd" for j in range(4)]
    terms += [f"B{i}{j + 1}*{v[j]}d^2" for j in range(4)]
    terms += [f"C{i}{a}{b}*{v[a - 1]}d*{v[b - 1]}d" for a, b in s.C_PAIRS]
    return " + ".join([*terms, f"G{i}"])


@pytest.mark.parametrize("i", [1, 2, 3, 4])
def test_the_generic_lagrange_form_is_refused_in_tau(i: int) -> None:
    """B and C are what 3(c) asks to compute: a τ that names them is not filled with their
    values (it would be right with no computation done), it is refused with a sentence."""
    with pytest.raises(NotationError) as caught:
        ac.check_text(f"tau{i}", _generic_lagrange(i))
    assert caught.value.kind == "course_term_to_compute"
    assert caught.value.data["quantity"] == f"B[{i - 1},0]"
    assert str(caught.value).startswith(f"B{i}1 (column ")
    assert "is what 3(c) asks you to compute: write its expression, or check" in str(caught.value)


def test_check_refuses_text() -> None:
    """Text never reaches sympify (whose eval would run it)."""
    with pytest.raises(TypeError):
        ac.check("A04[0,3]", "__import__('os')")  # type: ignore[arg-type]
    with pytest.raises(TypeError):
        ac.is_identically_zero("1 - 1")  # type: ignore[arg-type]


def test_hint_codes_documented() -> None:
    """Every code check() returns is in HINT_CODES (the app has a text for each)."""
    seen: set[str] = set()
    for q, texts in {
        "A04[0,3]": [
            "a1*c1",
            "a1*c1 - a2*c12",
            "a1*s1 + a2*s12",
            "a1*c1 + a2*c1",
            "a1*c2 + a2*c12",
        ],
        "2T1": ["m1*lG1^2*th1d^2/2"],
        "B[0,1]": ["-a1*s2*(m2*lG2 + m3*a2)*th2d^2"],
        "G[0]": ["g"],
    }.items():
        for t in texts:
            seen.update(ac.check_text(q, t)[1].codes)
    assert seen <= set(ac.HINT_CODES)


# --- what a hidden set of answers found: refusals and hints ---------------------------------


def _refusal(quantity: str, text: str) -> NotationError:
    with pytest.raises(NotationError) as caught:
        ac.check_text(quantity, text)
    return caught.value


def test_tau1_with_c121_names_c112() -> None:
    e = _refusal("tau1", "H11*th1dd + H12*th2dd + H14*th4dd + C121*th1d*th2d")
    assert e.kind == "course_term_to_compute" and e.data["suggestion"] == "C112"
    assert "only allowed in τ" not in str(e) and "is written C112" in str(e)


def test_a_word_is_not_read_and_zero_is_written_0() -> None:
    e = _refusal("G[0]", "zéro")
    assert e.kind == "word" and e.data["suggestion"] == "0"
    assert "Latin keyboard" not in str(e) and str(e).endswith("words are not read. Write 0.")
    assert _refusal("G[0]", "zero").data["suggestion"] == "0"
    assert _refusal("G[0]", "a1*é").kind == "accented_letter"


def test_one_half_as_a_character_is_to_be_written_1_2() -> None:
    e = _refusal("2T1", "½ m1 lG1² th1d²")
    assert e.kind == "fraction_character" and e.data["suggestion"] == "1/2"
    assert "looks like a letter" not in str(e) and "write 1/2" in str(e)


def test_an_equation_gets_the_right_hand_side_message_whatever_its_left_side() -> None:
    for text in ("τ3 = m3(d3dd + g)", "2T1 = m1 lG1² th1d²"):
        e = _refusal("tau3" if text.startswith("τ") else "2T1", text)
        assert e.kind == "equation" and "right-hand side only" in str(e)


def test_c_with_a_comma_as_its_label_writes_it_is_c112() -> None:
    e = _refusal("tau1", "H11*th1dd + C1,12*th1d*th2d")
    assert e.kind == "course_term_to_compute" and e.data["suggestion"] == "C112"
    assert e.data["name"] == "C1,12" and "decimal" not in str(e)


def test_a_function_glued_to_a_name_and_a_capital_function_get_suggestions() -> None:
    e = _refusal("A04[0,3]", "a1cos(θ1) + a2*c12")
    assert e.kind == "glued_names" and e.data["suggestion"] == "a1*cos(θ1)"
    e = _refusal("det_J_R2", "a1*a2*Sin(θ2)")
    assert e.kind == "unknown_name" and e.data["suggestion"] == "sin"


@pytest.mark.parametrize(
    ("quantity", "text"),
    [
        ("tau4", "I4*(th1dd + th2dd + th4dd) + 1e-9"),
        ("V", "-m3 g (d3 + 1e-9 d3)"),
        (
            "2T2",
            "m2*(a1^2 + lG2^2 + 2*a1*lG2*c2)*th1d^2 + m2*lG2^2*th2d^2"
            " + 2*m2*(lG2^2 + a1*lG2*c2)*th1d*th2d + 0,000000001",
        ),
    ],
)
def test_a_tiny_difference_gets_no_false_hint(quantity: str, text: str) -> None:
    """The probes' tolerance took 1e-9 for 0: sine and cosine "swapped" (no trig in the
    answer), "equal only for θ2 = 0". Hints are as exact as the verdict."""
    r = _check(quantity, text)
    assert r.verdict == "wrong" and r.codes == ("tiny_difference",)
    difference = r.data["difference"]
    assert 0 < abs(float(difference.subs({x: 1 for x in difference.free_symbols}))) < 1e-8


def test_a_hint_from_the_probes_is_confirmed_exactly() -> None:
    """A sine for a cosine plus a tiny term: the swap does not explain it exactly."""
    assert _check("det_J_R0", "-a1*a2*c2").hint == "sin_cos"
    assert "sin_cos" not in _check("det_J_R0", "-a1*a2*c2*(1 + 1e-9)").codes
    assert _check("A04[0,3]", "a1*s1 + a2*s12").hint == "sin_cos"


def test_equal_only_when_is_stated_on_the_summed_angle() -> None:
    """sqrt(1 − s12²) = |c12|: equal when c12 ≥ 0, that is −π/2 ≤ θ1 + θ2 ≤ π/2 (not a
    range of θ1 that depends on the random θ2, nor a single point)."""
    r = _check("A04[0,3]", "a1 c1 + a2 sqrt(1 - s12^2)")
    ranges = next(i.data["ranges"] for i in r.issues if i.code == "equal_on_range")
    assert ranges == [(s.theta1 + s.theta2, -sp.pi / 2, sp.pi / 2)]
    r = _check("A04[0,0]", "sqrt(1 - s124^2)")
    assert r.codes == ("equal_on_range",)
    assert r.data["ranges"] == [(s.theta1 + s.theta2 + s.theta4, -sp.pi / 2, sp.pi / 2)]
    r = _check("A04[0,3]", "a1*sqrt(c1^2) + a2*c12")
    ranges = next(i.data["ranges"] for i in r.issues if i.code == "equal_on_range")
    assert ranges == [(s.theta1, -sp.pi / 2, sp.pi / 2)]
