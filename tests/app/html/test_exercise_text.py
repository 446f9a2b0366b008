"""The exercise's text as data (content/exercise.*.toml, content/errata.toml) and its loader."""

from __future__ import annotations

import dataclasses
import os
import re
import tomllib
from collections import Counter
from collections.abc import Iterator
from importlib import resources
from pathlib import Path
from typing import Any

import pytest
import sympy as sp
from latex2mathml.converter import convert

from app.html.exercise_text import (
    LANGUAGES,
    LAYOUT_BLOCKS,
    Erratum,
    Exercise,
    Question,
    Remark,
    load_errata,
    load_erratum,
    load_exercise,
    load_remarks,
)
from models.answers.notation import course_shorthand
from models.answers.printed_answers import errata, printed_answers
from models.derivation import q1_geometric_model as q1
from models.derivation import symbols as s
from models.derivation.robot import PARAMETERS, DHRow, dh_table

QUESTION_IDS = ["1a", "1b", "2a", "2b", "2c", "3a", "3b", "3c"]
POINTS = [3, 2, 1, 1, 2, 4, 1, 2]
PART_TITLES_FR = {1: "Étude géométrique", 2: "Modèle cinématique direct", 3: "Étude dynamique"}
CONTENT_FILES = ["exercise.fr.toml", "exercise.en.toml", "errata.toml"]
# The seed lives next to the repository in the project's shared folder (not shipped).
SEED = Path(__file__).resolve().parents[4] / "shared" / "seed" / "000_0245424bc6f68f34.txt"

MATH = re.compile(r"(?<!\\)\$(.+?)(?<!\\)\$", re.DOTALL)


def content_text(name: str) -> str:
    return resources.files("content").joinpath(name).read_text("utf-8")


def content_data(name: str) -> dict[str, Any]:
    return tomllib.loads(content_text(name))


def strings(obj: Any, path: str = "") -> Iterator[tuple[str, str]]:
    """Every string of a TOML document, with its path (``question[2].answer_text``…)."""
    if isinstance(obj, str):
        yield path, obj
    elif isinstance(obj, dict):
        for k, v in obj.items():
            yield from strings(v, f"{path}.{k}" if path else k)
    elif isinstance(obj, list):
        for i, v in enumerate(obj):
            yield from strings(v, f"{path}[{i}]")


def all_content_strings() -> Iterator[tuple[str, str]]:
    for name in CONTENT_FILES:
        for path, text in strings(content_data(name)):
            yield f"{name}:{path}", text


def math_segments(text: str) -> list[str]:
    return MATH.findall(text)


def normalise_latex(tex: str) -> str:
    """LaTeX with spacing, ``\\left``/``\\right`` and braces around one token removed."""
    tex = re.sub(r"\\left|\\right|\\,|\\;|\\quad|\s+", "", tex)
    return re.sub(r"\{(\\?[A-Za-z0-9]+)\}", r"\1", tex)


# --- structure -------------------------------------------------------------------------


@pytest.mark.parametrize("lang", LANGUAGES)
def test_every_question_is_there_with_its_printed_points(lang: str) -> None:
    ex = load_exercise(lang)
    assert ex.lang == lang
    assert [q.id for q in ex.questions] == QUESTION_IDS
    assert [q.points for q in ex.questions] == POINTS
    assert ex.total_points == sum(POINTS)
    assert [q.part for q in ex.questions] == [int(q.id[0]) for q in ex.questions]
    assert [p.number for p in ex.parts] == [1, 2, 3]


def test_both_languages_share_ids_points_answers_and_layout() -> None:
    fr, en = load_exercise("fr"), load_exercise("en")
    assert (fr.number, len(fr.introduction)) == (en.number, len(en.introduction))
    for qf, qe in zip(fr.questions, en.questions, strict=True):
        assert (qf.id, qf.part, qf.points, qf.answers, qf.layout) == (
            qe.id,
            qe.part,
            qe.points,
            qe.answers,
            qe.layout,
        )
        assert len(qf.paragraphs) == len(qe.paragraphs)
        assert len(qf.statement_paragraphs) == len(qe.statement_paragraphs)
        assert (qf.dh_table is None, qf.nb is None, qf.details is None) == (
            qe.dh_table is None,
            qe.nb is None,
            qe.details is None,
        )
    for pf, pe in zip(fr.parts, en.parts, strict=True):
        assert (pf.number, len(pf.intro), len(pf.data)) == (pe.number, len(pe.intro), len(pe.data))
    assert [len(p.sub) for p in fr.dh_nb.points] == [len(p.sub) for p in en.dh_nb.points]
    assert fr.question("1a").dh_table.rows == en.question("1a").dh_table.rows  # type: ignore[union-attr]


def test_part_titles_and_the_blocks_the_brief_names() -> None:
    fr = load_exercise("fr")
    assert {p.number: p.title for p in fr.parts} == PART_TITLES_FR
    assert len(fr.mass_data) == 5
    assert [len(p.sub) for p in fr.dh_nb.points] == [0, 0, 2]
    assert fr.question("2a").details is not None
    assert fr.question("3b").answer_text.startswith("À part $G_3$, tous les $G_i$ sont nuls car")
    assert fr.question("1b").answer_text.startswith("On vérifie bien que")
    assert fr.question("2c").paragraphs[1].startswith("Après suppression des deux lignes de zéros")


def test_unknown_language_is_refused() -> None:
    with pytest.raises(ValueError, match="lang"):
        load_exercise("de")
    with pytest.raises(ValueError, match="lang"):
        load_errata()[0].text("es")


def test_loaded_objects_are_cached_and_frozen() -> None:
    ex = load_exercise("fr")
    assert load_exercise("fr") is ex
    with pytest.raises(dataclasses.FrozenInstanceError):
        ex.title = "x"  # type: ignore[misc]
    assert isinstance(ex, Exercise) and isinstance(ex.questions[0], Question)


def test_statements_leave_the_points_to_the_points_field() -> None:
    for lang in LANGUAGES:
        for q in load_exercise(lang).questions:
            assert not re.search(r"\(\d+ points?\)", q.statement), (lang, q.id)


# --- the printed answers ---------------------------------------------------------------


def test_every_printed_answer_belongs_to_exactly_one_question() -> None:
    printed = {a.id: a for a in printed_answers()}
    for lang in LANGUAGES:
        ex = load_exercise(lang)
        counts = Counter(a for q in ex.questions for a in q.answers)
        assert set(counts) == set(printed)
        assert all(n == 1 for n in counts.values()), counts
        for q in ex.questions:
            # and to the question that content/printed_answers.toml says it answers
            assert all(printed[a].question == q.id for a in q.answers), q.id


def test_layout_shows_every_block_once_in_reading_order() -> None:
    for lang in LANGUAGES:
        for q in load_exercise(lang).questions:
            ids = [t for t in q.layout if t not in LAYOUT_BLOCKS]
            assert set(ids) <= set(q.answers), q.id
            assert ids == [a for a in q.answers if a in ids], q.id  # same order
            assert q.layout.count("text") == len(q.paragraphs), q.id
            for block in ("dh_table", "nb", "details"):
                assert q.layout.count(block) == (getattr(q, block) is not None), (q.id, block)


def _rhs(latex: str) -> str:
    return latex.rsplit(" = ", 1)[-1]


def test_answers_not_in_the_layout_are_written_inside_the_prose_or_another_formula() -> None:
    printed = {a.id: a for a in printed_answers()}
    for lang in LANGUAGES:
        for q in load_exercise(lang).questions:
            shown = [printed[t].latex for t in q.layout if t in printed]
            where = normalise_latex(q.answer_text + " ".join(shown))
            for a in q.answers:
                if a in q.layout:
                    continue
                answer = printed[a]
                if answer.kind == "shape":
                    body = r" \times ".join(str(n) for n in answer.printed)
                else:
                    body = _rhs(answer.latex)
                assert normalise_latex(body) in where, (lang, q.id, a)


# --- errata and remarks ----------------------------------------------------------------


def test_errata_explained_are_exactly_those_the_comparison_rejects() -> None:
    """Fails when the comparison changes: each rejected answer needs its explanation."""
    explained = [e.id for e in load_errata()]
    assert len(explained) == len(set(explained))
    assert set(explained) == {c.answer.id for c in errata()}


def _sentences(text: str) -> int:
    prose = MATH.sub("X", text)
    return len(re.findall(r"[.!?](?=\s|$)", prose))


def test_every_erratum_is_explained_in_both_languages_in_two_to_four_sentences() -> None:
    for e in load_errata():
        for lang in LANGUAGES:
            text = e.text(lang)
            assert text.strip(), (e.id, lang)
            assert 2 <= _sentences(text) <= 4, (e.id, lang, _sentences(text))
    assert load_erratum("3a.2T3").id == "3a.2T3"
    with pytest.raises(KeyError):
        load_erratum("1b.A1")


def test_remarks_are_in_both_languages_and_point_to_a_question() -> None:
    remarks = load_remarks()
    assert len({r.id for r in remarks}) == len(remarks) == 5
    assert {r.question for r in remarks} <= set(QUESTION_IDS)
    for r in remarks:
        assert r.fr.strip() and r.en.strip(), r.id
        assert r.id not in {c.answer.id for c in errata()}


def test_remark_on_theta3_is_what_the_model_computes() -> None:
    """θ3 = π/2 keeps ⁰A₄ only with θ4 → θ4 + π/2: q4's drawn value changes, not q3's."""
    remark = next(r for r in load_remarks() if r.question == "1a")
    assert r"q_{3rep}" in remark.fr and r"\theta_4 + \frac{\pi}{2}" in remark.en
    a04 = q1.cumulative_transforms(q1.elementary_transforms(sp.S.Zero))[3]
    rows = dh_table(sp.pi / 2)
    assert rows[2].d == s.d3 and rows[2].theta == sp.pi / 2  # q3 = d3 is untouched
    assert sp.simplify(rows[3].theta - (s.theta4 + sp.pi / 2)) == 0
    shifted = q1.cumulative_transforms(q1.elementary_transforms(sp.pi / 2))[3]
    assert sp.simplify(shifted - a04).is_zero_matrix
    # Without the change of variable the gripper turns a quarter turn about its axis.
    naive = sp.eye(4)
    for row in (*dh_table()[:2], rows[2], dh_table()[3]):
        naive = naive * q1.dh_transform(row)
    turn = sp.simplify(a04[:3, :3].T * naive[:3, :3])
    assert turn == sp.Matrix([[0, -1, 0], [1, 0, 0], [0, 0, 1]])
    # In the drawn configuration (all joints at 0) the DH angle of row 4 is π/2.
    q0 = dict.fromkeys(s.q, 0)
    assert rows[3].theta.subs(q0) == sp.pi / 2


def test_remark_on_the_sign_of_G_is_what_the_model_computes(derivation) -> None:
    """The course's G_i = ∂V/∂q_i, added on the actuators' side: τ3 at rest is G3 = -m3 g."""
    assert sp.simplify(derivation.V - (-s.m3 * s.g * s.d3)) == 0
    assert derivation.G == sp.Matrix([sp.diff(derivation.V, q) for q in s.q])
    at_rest = {**{x: 0 for x in s.qd}, **{x: 0 for x in s.qdd}}
    assert sp.simplify(derivation.tau.subs(at_rest) - derivation.G) == sp.zeros(4, 1)
    remark = next(r for r in load_remarks() if r.question == "3b")
    for lang in LANGUAGES:
        text = remark.text(lang)
        assert r"$G_i = \frac{\partial V}{\partial q_i}$" in text
        assert "$V = -m_3 g d_3$" in text and "$G_3 = -m_3 g$" in text and "$+m_3 g$" in text


def test_remark_on_the_vector_jacobian_is_what_the_model_computes(derivation) -> None:
    """2 × 4 vectors, and their components in R2 give the 6 × 4 ²J of 2(c)."""
    assert derivation.J_R2.shape == (6, 4)
    assert derivation.J_R2.shape[0] == 3 * 2
    remark = next(r for r in load_remarks() if r.question == "2b")
    for lang in LANGUAGES:
        assert r"$2 \times 4$" in remark.text(lang) and r"$6 \times 4$" in remark.text(lang)
        assert "${}^2J$" in remark.text(lang)


def test_remark_on_the_determinant_frames_is_what_the_model_computes(derivation) -> None:
    assert sp.simplify(derivation.det_J_R0 + derivation.det_J_R2) == 0
    assert sp.simplify(derivation.det_J_R2 - s.a1 * s.a2 * sp.sin(s.theta2)) == 0
    remark = next(r for r in load_remarks() if r.question == "2c")
    assert "$-a_1 a_2 s_2$" in remark.fr and "$-a_1 a_2 s_2$" in remark.en


# --- LaTeX -----------------------------------------------------------------------------


def test_latex_delimiters_are_balanced_in_every_string() -> None:
    for where, text in all_content_strings():
        assert len(re.findall(r"(?<!\\)\$", text)) % 2 == 0, where
        depth = 0
        for brace in re.findall(r"(?<!\\)[{}]", text):
            depth += 1 if brace == "{" else -1
            assert depth >= 0, where
        assert depth == 0, where
        assert text.count(r"\left") == text.count(r"\right"), where
        assert text.count(r"\begin{") == text.count(r"\end{"), where


def test_every_formula_renders_as_mathml_without_unknown_commands() -> None:
    """Each formula of the content converts to well-formed MathML: a <math> element with
    content, no <merror>, and no text left as LaTeX (an unknown command stays as "\\cmd")."""
    import xml.etree.ElementTree as ET

    for where, text in all_content_strings():
        for tex in math_segments(text):
            root = ET.fromstring(convert(tex))
            assert root.tag.rsplit("}", 1)[-1] == "math", (where, tex)
            elements = [e.tag.rsplit("}", 1)[-1] for e in root.iter()]
            assert len(elements) > 1 and "merror" not in elements, (where, tex)
            shown = "".join(root.itertext())
            assert shown.strip() and "\\" not in shown, (where, tex, shown)


def test_both_languages_write_the_same_formulas() -> None:
    """A translation changes the words, never the maths."""
    fr = dict(strings(content_data("exercise.fr.toml")))
    en = dict(strings(content_data("exercise.en.toml")))
    assert fr.keys() == en.keys()
    for path in fr:
        assert sorted(math_segments(fr[path])) == sorted(math_segments(en[path])), path
    items: list[Erratum | Remark] = [*load_errata(), *load_remarks()]
    for item in items:
        assert sorted(math_segments(item.text("fr"))) == sorted(math_segments(item.text("en"))), (
            item.id
        )


def test_no_derived_formula_is_typed_into_content() -> None:
    """The corrected results come from models at run time, never from a content file."""
    files = resources.files("content").iterdir()
    texts = [f.read_text("utf-8") for f in files if f.name.endswith(".toml")]
    assert len(texts) > len(CONTENT_FILES)  # these and printed_answers.toml at least
    normalised = [normalise_latex(t) for t in texts]
    for c in errata():
        for tex in (
            sp.latex(c.derived),
            sp.latex(course_shorthand(c.derived)),
            sp.latex(course_shorthand(c.derived), mat_str="bmatrix", mat_delim=""),
        ):
            assert all(tex not in t for t in texts), c.answer.id
            assert all(normalise_latex(tex) not in t for t in normalised), c.answer.id
        assert all(str(c.derived) not in t for t in texts), c.answer.id


# --- the DH table and the seed ---------------------------------------------------------


def test_printed_dh_table_agrees_with_the_model_and_the_robot_data() -> None:
    """The table is transcribed, not computed; it must still be the one models derive from."""
    table = load_exercise("fr").question("1a").dh_table
    assert table is not None
    assert [c.key for c in table.columns] == ["i", "alpha", "a", "theta", "d", "q_represented"]
    mm = {name: round(PARAMETERS[name].default * 1000) for name in ("a1", "a2", "d4")}
    for printed, derived in zip(table.rows, dh_table(), strict=True):
        assert isinstance(derived, DHRow)
        for key in ("alpha", "a", "theta", "d"):
            (cell,) = math_segments(getattr(printed, key))
            symbol, _, value = cell.partition(" = ")
            assert normalise_latex(symbol) == normalise_latex(sp.latex(getattr(derived, key)))
            if value:
                assert int(value) == mm[symbol.replace("_", "")], cell
        assert printed.q_represented == "$0$"
    assert [r.i for r in table.rows] == [1, 2, 3, 4]


def _seed_prose(text: str) -> str:
    text = re.sub(r"\s*\((\d+) points?\)", "", text)
    return re.sub(r"\s+", " ", text.replace("$", ""))


def _unwrap(tex: str) -> str:
    """A formula of the content written as the seed's text extraction has it."""
    tex = tex.replace(r"{}^0A_4", "0A_4").replace(r"{}^2J", "2J").replace(r"2 \times 4", "2×4")
    for name, letter in ((r"\theta", "θ"), (r"\tau", "τ")):
        tex = re.sub(re.escape(name) + r"(?![A-Za-z])", letter, tex)
    return tex


@pytest.mark.skipif(
    not SEED.exists() and os.environ.get("CI") != "true",
    reason="the seed is not next to the repository (never skipped under CI=true)",
)
def test_french_text_is_the_seeds_word_for_word() -> None:
    """Every French phrase and formula of the exercise occurs in the seed (after layout)."""
    seed = _seed_prose(SEED.read_text("utf-8"))
    for where, text in strings(content_data("exercise.fr.toml")):
        if where in {"lang", "number"} or re.search(r"\.(id|key|heading|layout|answers)\b", where):
            continue
        if "columns" in where:  # the table's labels are not text of the seed
            continue
        for tex in math_segments(text):
            assert tex in seed or _unwrap(tex) in seed, (where, tex)
        for chunk in MATH.split(text)[::2]:
            for piece in re.split(r"\n\n", chunk):
                piece = re.sub(r"\s+", " ", piece).strip(" ,")
                if len(piece) > 3:
                    assert piece in seed, (where, piece)
