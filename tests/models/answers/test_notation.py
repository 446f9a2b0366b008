"""models.answers.notation: what the reader reads (each decision of content/notation.toml), what it
refuses and why (kind codes, columns), and its bounds against hostile input."""

from __future__ import annotations

import re

import pytest
import sympy as sp

from models.answers.notation import MAX_DEPTH, MAX_LENGTH, NotationError, parse, read
from models.answers.notation_errors import error_kinds, texts
from models.answers.notation_names import resolve
from models.derivation import symbols as s

A1, A2, C1, C12, S2 = s.a1, s.a2, sp.cos(s.theta1), sp.cos(s.theta1 + s.theta2), sp.sin(s.theta2)


def kind(text: str, names: dict[str, sp.Expr] | None = None) -> str:
    with pytest.raises(NotationError) as caught:
        read(text, names)
    return caught.value.kind


# ---------------------------------------------------------------------------------------------
# Reading decisions


@pytest.mark.parametrize(
    ("text", "value"),
    [
        # square brackets and braces group like parentheses
        ("m2*[a1^2 + lG2^2]*th1d^2", s.m2 * (A1**2 + s.lG2**2) * s.theta1_d**2),
        ("{a1 + a2}*c1", (A1 + A2) * C1),
        # implicit products, left to right like *
        ("2a1 s2 (m2 lG2 + m3 a2)", 2 * A1 * S2 * (s.m2 * s.lG2 + s.m3 * A2)),
        ("2(a1 + a2)", 2 * (A1 + A2)),
        ("(a1 + a2)(a1 - a2)", (A1 + A2) * (A1 - A2)),
        ("a1 c1 + a2 c12", A1 * C1 + A2 * C12),
        ("s2(a1 + a2)", S2 * (A1 + A2)),  # s2 is a name: s2 times (…)
        ("1/2 m1", s.m1 / 2),  # a space after the divisor: (1/2)·m1
        ("a1/a2 c1", A1 / A2 * C1),
        # the decimal comma, between two digits
        ("0,5*m1", s.m1 / 2),
        ("1,25a1", sp.Rational(5, 4) * A1),
        ("0.5*m1", s.m1 / 2),
        (".5*m1", s.m1 / 2),
        ("1e-3*a1", A1 / 1000),
        # powers of functions
        ("cos²(θ1)", C1**2),
        ("cos^2(th1)", C1**2),
        ("cos**2(th1)", C1**2),
        ("sin²θ2", S2**2),
        (r"\cos^{2}\theta_1", C1**2),
        ("cos(th1)^2", C1**2),
        ("sin θ2 cos θ1", S2 * C1),  # a bare argument is one name
        ("sqrt(a1^2)", sp.sqrt(A1**2)),
        # powers
        ("a1^2 = a1**2 = a1²".split(" = ")[0], A1**2),
        ("a1**2", A1**2),
        ("a1²", A1**2),
        ("a1⁻¹", 1 / A1),
        ("a1^(1/2)", sp.sqrt(A1)),
        ("a1^{-1}", 1 / A1),
        ("(a1^2)^3", A1**6),
        ("-a1^2", -(A1**2)),
        ("a1*-a2", -A1 * A2),
        # LaTeX
        (r"\frac{a_1}{2}", A1 / 2),
        (r"\dfrac{1}{2} m_1", s.m1 / 2),
        (r"\frac12 m_1", s.m1 / 2),
        (r"\left( a_1 + a_2 \right) \cdot c_1", (A1 + A2) * C1),
        (r"\left[ a_1 \right] \times c_{12}", A1 * C12),
        (r"a_1\,c_1 + a_2\;c_{12}", A1 * C1 + A2 * C12),
        (r"\sqrt{a_1}", sp.sqrt(A1)),
        (r"\pi a_1", sp.pi * A1),
        (r"l_{G_2}", s.lG2),
        (r"\ell_{G_2}", s.lG2),
        (r"\sin(\theta_1+\theta_2)", sp.sin(s.theta1 + s.theta2)),
        # Unicode
        ("a₁·c₁ + a₂·c₁₂", A1 * C1 + A2 * C12),
        ("a1 × c1 − a2", A1 * C1 - A2),
        ("π a1", sp.pi * A1),
        ("a1\u00a0c1", A1 * C1),  # a no-break space (French keyboards)
    ],
)
def test_reads(text: str, value: sp.Expr) -> None:
    assert sp.expand(parse(text) - value) == 0


@pytest.mark.parametrize(
    ("spellings", "symbol"),
    [
        (
            (
                "th1",
                "theta1",
                "theta_1",
                "t1",
                "q1",
                "θ1",
                "θ_1",
                "θ₁",
                r"\theta_1",
                r"\theta_{1}",
                r"\vartheta_1",
            ),
            s.theta1,
        ),
        (("d3", "d_3", "q3", "d₃"), s.d3),
        (
            (
                "th1d",
                "theta1dot",
                "theta1_dot",
                "theta_1_dot",
                "theta_1d",
                "thd1",
                "thetadot1",
                "t1d",
                "q1d",
                "θ̇1",
                "θ1'",
                "θ1′",
                "th1'",
                "dot_theta1",
                r"\dot{\theta}_1",
                r"\dot{\theta_1}",
                r"\dot\theta_1",
                r"\dot{\theta}_{1}",
            ),
            s.theta1_d,
        ),
        (
            (
                "th1dd",
                "theta1ddot",
                "theta1_ddot",
                "thdd1",
                "θ̈1",
                "θ1''",
                "θ1″",
                "θ̇1'",
                r"\ddot{\theta}_1",
                "q1dd",
            ),
            s.theta1_dd,
        ),
        (
            (
                "d3d",
                "d3dot",
                "d3_dot",
                "d_3_dot",
                "d_3d",
                "q3d",
                "ḋ3",
                "d3'",
                "dot_d3",
                r"\dot{d}_3",
                r"\dot d_3",
                r"\dot{q}_3",
            ),
            s.d3_d,
        ),
        (("d3dd", "d3ddot", "d3_ddot", "d̈3", "d3''", "ddot_d3", r"\ddot{d}_3", "q3dd"), s.d3_dd),
        (("lG1", "l_G1", "lG_1", "l_{G_1}", "lg1", "l_g1"), s.lG1),
        (("lG2", "l_G2", "l_{G2}", "lg2"), s.lG2),
        (("a1", "a_1", "a_{1}", "a₁"), s.a1),
        (("I4", "I_4"), s.I4),
        (("d4", "d_4"), s.d4),
    ],
)
def test_one_name_scheme(spellings: tuple[str, ...], symbol: sp.Symbol) -> None:
    for text in spellings:
        assert parse(text) == symbol, text


def test_shorthands_in_any_order() -> None:
    assert parse("c21") == parse("c12") == sp.cos(s.theta1 + s.theta2)
    assert parse("s_{412}") == sp.sin(s.theta1 + s.theta2 + s.theta4)
    assert kind("c11") == "unknown_name"  # the same angle twice is not a shorthand


def test_theta3_is_the_constant_zero_and_says_so() -> None:
    assert read("a1 + th3") == read("a1 + θ3") and read("a1 + th3").value == A1
    assert read("th3").notes == {"theta3"}
    for text in ("th3d", "θ̇3", "theta3_ddot", r"\ddot{\theta}_3", "θ3'"):
        r = read(text)
        assert r.value == 0 and r.notes == {"theta3_derivative"}, text


def test_course_terms_only_where_given() -> None:
    h = {"H11": sp.Symbol("h"), "C112": sp.Symbol("c"), "G3": sp.Symbol("g3")}
    assert parse("H11 + C_{1,12} + G_3", h) == sp.Symbol("h") + sp.Symbol("c") + sp.Symbol("g3")
    assert parse(r"C_{112} + H_{11}", h) == sp.Symbol("c") + sp.Symbol("h")
    for text in ("H11", "B12", "C112", "G3"):
        assert kind(text) == "course_term_elsewhere"


def test_vectors_for_the_printed_answers() -> None:
    x = sp.Matrix([1, 0, 0])
    assert parse("a1*x1 + a2*x1", {"x1": x}) == (A1 + A2) * x
    assert kind("x1*x1", {"x1": x}) == "vector"
    assert kind("cos(x1)", {"x1": x}) == "vector"


# ---------------------------------------------------------------------------------------------
# Refusals: kind, column, fragment, suggestion


@pytest.mark.parametrize(
    ("text", "expected", "data"),
    [
        ("a1c1", "glued_names", {"suggestion": "a1*c1", "column": 1}),
        ("a1 + m2lG2", "glued_names", {"suggestion": "m2*lG2", "column": 6}),
        ("costh1", "glued_names", {"suggestion": "cos(th1)"}),
        ("A1", "unknown_name", {"suggestion": "a1"}),
        ("LG1", "unknown_name", {"suggestion": "lG1"}),
        ("2*x", "unknown_name", {"name": "x", "column": 3}),
        ("a1 2", "missing_operator", {"left": "a1", "right": "2", "column": 4}),
        ("1/2m1", "ambiguous_division", {"column": 4}),
        ("a1/2(a1+a2)", "ambiguous_division", {}),
        ("1, 5", "comma", {"column": 2}),
        ("f(1,5)", "unknown_name", {"name": "f"}),
        ("1,2,3", "number_format", {"fragment": "1,2,3"}),
        ("a1 +", "missing_operand", {"operator": "+", "column": 4}),
        ("(a1]", "mismatched", {"opening": "(", "closing": "]", "open_column": 1, "column": 4}),
        ("a1)", "unopened", {"bracket": ")", "column": 3}),
        ("[a1", "unclosed", {"bracket": "[", "column": 1}),
        ("a^2^3", "unknown_name", {}),  # "a" is not a name, and is said first
        ("a1^2^3", "ambiguous_power", {}),
        ("sin θ2^2", "ambiguous_function_power", {"function": "sin", "argument": "θ2"}),
        ("sin 2θ1", "bare_number_argument", {"function": "sin"}),
        ("cos^-1(th1)", "function_power", {"function": "cos"}),
        ("cos", "function_argument", {"function": "cos"}),
        (r"\foo", "unknown_command", {"command": r"\foo"}),
        (r"\frac{1}", "latex_argument", {"command": r"\frac"}),
        ("θ1'''", "derivative_order", {}),
        ("a1'", "derivative_of_constant", {"name": "a1"}),
        ("c1'", "derivative_target", {"name": "c1"}),
        ("th5", "unknown_joint", {"name": "th5"}),
        ("(θ1)'", "prime_position", {"column": 5}),
        ("a1 = a2", "equation", {"column": 4}),
        ("a1 ; a2", "unexpected_symbol", {"symbol": ";"}),
        ("a1.b", "unexpected_symbol", {"symbol": "."}),
        ("l_{G!}", "subscript", {}),
        ("ａ1", "bad_character", {"code": "U+FF41", "column": 1}),
        ("a1\u202e", "invisible_character", {"code": "U+202E", "column": 3}),
        ("()", "empty_group", {}),
        ("", "empty", {}),
        ("1/0", "division_by_zero", {}),
        ("sqrt(-1)", "complex", {}),
    ],
)
def test_refusals_say_what_and_where(text: str, expected: str, data: dict[str, object]) -> None:
    with pytest.raises(NotationError) as caught:
        read(text)
    error = caught.value
    assert error.kind == expected
    for key, value in data.items():
        assert error.data.get(key) == value, (key, error.data)
    fr, en = error.message("fr"), error.message("en")
    assert fr and en and fr != en
    for jargon in ("List", "Tuple", "BinOp", "literal", "line continuation", "cette constante"):
        assert jargon not in fr and jargon not in en
    assert str(error) == en


def test_every_kind_has_a_whole_sentence_in_each_language_with_the_same_placeholders() -> None:
    """Each kind reads as a sentence in French and in English (a capital or a quoted name
    first, a full stop last), the two differ, and both fill the same placeholders: a French
    sentence cannot drop the column the English one points at."""
    placeholder = re.compile(r"(?<!\{)\{(\w+)\}(?!\})")
    for kind_ in error_kinds():
        table = texts()["error"][kind_]
        fr, en = table["fr"], table["en"]
        assert fr != en, kind_
        for text in (fr, en):
            assert text[0].isupper() or text[0] in "«“{\\", (kind_, text)
            assert text.rstrip().endswith((".", "?", ")")), (kind_, text)
        assert set(placeholder.findall(fr)) == set(placeholder.findall(en)), kind_


def test_resolve_is_the_name_scheme() -> None:
    assert resolve("theta1", 2)[0] == s.theta1_dd
    with pytest.raises(NotationError):
        resolve("th1dd", 1)  # a third derivative


# ---------------------------------------------------------------------------------------------
# Hostile input of the new forms: bounded, refused with a kind, never a crash


@pytest.mark.parametrize(
    ("text", "expected"),
    [
        ("[" * (MAX_DEPTH + 1) + "a1" + "]" * (MAX_DEPTH + 1), "too_deep"),
        ("{" * (MAX_DEPTH + 1) + "a1" + "}" * (MAX_DEPTH + 1), "too_deep"),
        ("(" * 1000 + "a1" + ")" * 1000, "too_long"),  # 2002 characters: too long first
        ("(" * 999 + ")" * 999, "too_deep"),
        (r"\frac{" * 150 + "1" + "}{2}" * 150, "too_deep"),
        (r"\frac{" * 1000 + "1" + "}{2}" * 1000, "too_long"),
        (r"\sqrt{" * 60 + "a_1" + "}" * 60, "too_deep"),
        ("cos(" * 60 + "th1" + ")" * 60, "too_deep"),
        (r"\left(" * 60 + "a_1" + r"\right)" * 60, "too_deep"),
        ("a1^{1000}", "exponent"),
        ("a1^{10^{10}}", "exponent"),
        ("{a1^{10}}^{10}", "too_many_powers"),
        ("((a1^5)^5)^5", "too_many_powers"),
        ("cos^9(cos^9(th1)^3)", "too_many_powers"),
        ("a1 " * 600, "too_many_powers"),  # an implicit product of 600 factors: a1^600
        ("(a1+a2)" * 250, "too_many_powers"),
        ("9" * 40, "number_too_large"),
        ("1e13", "number_too_large"),
        ("99999999999^10*99999999999^10*99999999999^10", "number_too_large"),
        ("th1" + "'" * 100, "derivative_order"),
        (r"\dot{\dot{\theta}}_1", "latex_argument"),
        (r"\frac{\frac{1}{0}}{2}", "division_by_zero"),
        ("0,0,0,0", "number_format"),
        ("a1" + "_1" * 500, "unknown_name"),
        ("l_{" * 100, "unclosed"),
        ("x" * MAX_LENGTH, "unknown_name"),
        ("x" * (MAX_LENGTH + 1), "too_long"),
        ("θ" * 600, "unknown_name"),
        ("²" * 10, "exponent"),
        ("a1" + "²" * 3, "exponent"),
        ("\\" * 10, "unknown_command"),
        ("_" * 10, "unexpected_symbol"),
        ("'" * 10, "prime_position"),
    ],
)
def test_hostile_new_forms(text: str, expected: str) -> None:
    assert kind(text) == expected


def test_long_answers_up_to_the_limit_are_read() -> None:
    text = " + ".join(["m1*lG1^2*th1d^2"] * 110)  # 1,978 characters
    assert len(text) <= MAX_LENGTH
    assert parse(text) == 110 * s.m1 * s.lG1**2 * s.theta1_d**2
