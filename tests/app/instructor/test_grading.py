"""Grading answer sheets: the marking rule (content/marking.toml), POST /api/grade and
``scara-lab grade``. Unit tests of the marking use a stand-in checker; the end-to-end ones
use the real "check my answer" (its worker processes)."""

from __future__ import annotations

import csv
import json
import tomllib
from importlib import resources
from pathlib import Path
from typing import Any

import pytest
from fastapi.testclient import TestClient

from app import check
from app.api.main import create_app
from app.cli import main
from app.html.exercise_text import load_exercise
from app.instructor.grading import grade
from app.instructor.marking import load_marking_rule, mark, parse_marking_rule
from app.instructor.sheet import AnswerIn, Sheet, read_sheet
from models.answers.dh_table import printed_cells
from tests.support.grading_sheets import right_answers, right_results

EXAMPLE = Path(str(resources.files("content").joinpath("answer_sheet.example.toml")))
#: The verdicts the example's comments announce, in its order.
EXAMPLE_VERDICTS = [
    "right",  # the DH table, in another convention
    "right",
    "right",
    "wrong",
    "wrong",
    "right",
    "right",
    "right",
    "invalid",
    "right",
    "wrong",
    "right",
    "unknown",
    "right",  # A1 whole
    "wrong",  # A04 at q = 0, one entry wrong
    "right",  # ω with a unit vector
    "right",  # the size of J⃗
    "right",  # J⃗ whole, 2 rows of vectors
    "wrong",  # the singular set without θ2 = π
]


# --- the marking rule ------------------------------------------------------------------


def test_marking_rule_gives_each_question_its_printed_points() -> None:
    rule = load_marking_rule()
    exercise = load_exercise("fr")
    assert [q.id for q in rule.questions] == [q.id for q in exercise.questions]
    assert [q.points for q in rule.questions] == [q.points for q in exercise.questions]
    assert rule.out_of == exercise.total_points == 16 == 3 + 2 + 1 + 1 + 2 + 4 + 1 + 2
    for q in rule.questions:
        assert sum(q.share(r) for r in q.results) + q.by_hand == q.points, q.id


def test_every_marked_quantity_is_checkable_in_its_question() -> None:
    catalogue = {
        x["id"]: q["id"] for q in check.quantities("fr")["questions"] for x in q["quantities"]
    }
    for quantity, question in load_marking_rule().marked_quantities().items():
        assert catalogue.get(quantity) == question, quantity


def test_bad_marking_rules_are_refused_naming_the_place() -> None:
    with pytest.raises(ValueError, match=r"question\[0\]\.by_hand: more than"):
        parse_marking_rule({"question": [{"id": "1a", "points": 3, "by_hand": 4}]}, "r")
    with pytest.raises(ValueError, match=r"no result to share them"):
        parse_marking_rule({"question": [{"id": "1a", "points": 3, "results": []}]}, "r")
    with pytest.raises(ValueError, match=r"results\[0\]: expected a quantity id"):
        parse_marking_rule({"question": [{"id": "1b", "points": 2, "results": [3]}]}, "r")


def items(*rows: tuple[str, str, str]) -> list[dict[str, Any]]:
    return [{"question": q, "quantity": x, "verdict": v} for q, x, v in rows]


def test_a_question_is_shared_by_weight_and_any_of_counts_once() -> None:
    rule = load_marking_rule()
    # 3a: 5 energies (weight 1), 7 entries of H (weight 0.5) and H's 3 zeros of row 3
    # (weight 0.125): 8.875 shares of 4 points.
    got = items(
        ("3a", "2T1", "right"),
        ("3a", "H[0,1]", "right"),
        ("3a", "H[1,0]", "right"),  # the same result (H is symmetric): counted once
        ("3a", "2T3", "wrong"),
        ("3a", "H[2,0]", "right"),  # a structural zero: a smaller share
    )
    marks = mark(got, {}, rule)
    share = 4 / 8.875
    assert marks["points"]["3a"] == round(share * (1 + 0.5 + 0.125), 3)
    assert [i["points"] for i in got] == [
        round(share, 3),
        round(share / 2, 3),
        0,
        0,
        round(share / 8, 3),
    ]
    assert marks["out_of"] == 16


def test_a_whole_answers_its_entries_and_a_consistent_one_earns_half() -> None:
    rule = load_marking_rule()
    entries = {f"A04[{i},{j}]": "right" for i in range(4) for j in range(4)}
    entries["A04[0,3]"] = "wrong"
    whole = {"question": "1b", "quantity": "A04", "verdict": "wrong", "entries": entries}
    marks = mark([dict(whole)], {}, rule)
    # 1b: 8 entries (weight 1), 4 zeros (0.25), ⁰A₄ at q = 0 (2): 11 shares of 2 points;
    # 7 entries and the 4 zeros right.
    assert marks["points"]["1b"] == round(2 * 8 / 11, 3)
    carried = {**whole, "consistent": True}
    marks = mark([carried], {}, rule)
    assert marks["points"]["1b"] == round(2 * 8.5 / 11, 3)  # the wrong entry at half
    off = parse_marking_rule({**tomllib.loads(_rule_text()), "carried_forward": 0}, "r")
    assert mark([dict(carried)], {}, off)["points"]["1b"] == round(2 * 8 / 11, 3)
    # An entry answered on its own later counts last.
    later = items(("1b", "A04[0,3]", "right"))
    marks = mark([dict(whole), *later], {}, rule)
    assert marks["points"]["1b"] == round(2 * 9 / 11, 3)


def _rule_text() -> str:
    return resources.files("content").joinpath("marking.toml").read_text("utf-8")


def test_the_last_answer_to_a_result_counts_and_nothing_is_negative() -> None:
    rule = load_marking_rule()
    got = items(
        ("2c", "det_J_R2", "right"),
        ("2c", "det_J_R2", "wrong"),  # the later answer counts: 0
        ("3b", "V", "wrong"),
        ("3b", "G[2]", "right"),
        ("3c", "B[2,2]", "right"),  # not in the rule: no points
        ("3c", "D[0,0]", "unknown"),
    )
    got.append({"question": "1a", "quantity": "dh_table", "verdict": "right"})
    marks = mark(got, {}, rule)
    assert [i["counted"] for i in got] == [False, True, True, True, True, True, True]
    assert [i["marked"] for i in got] == [True, True, True, True, False, False, True]
    assert marks["points"] == {
        "1a": 3,
        "1b": 0,
        "2a": 0,
        "2b": 0,
        "2c": 0,
        "3a": 0,
        "3b": 0.2,
        "3c": 0,
    }
    assert marks["total"] == 3.2
    assert marks["by_hand"] == {}


def test_a_dh_table_in_another_convention_earns_the_rules_share() -> None:
    rule = load_marking_rule()
    other = [{"question": "1a", "quantity": "dh_table", "verdict": "right", "convention": "other"}]
    assert mark(other, {}, rule)["points"]["1a"] == 1.5
    both = [*other, {"question": "1a", "quantity": "dh_table", "verdict": "wrong"}]
    assert mark(both, {}, rule)["points"]["1a"] == 0  # the last answer counts
    mine = parse_marking_rule(
        {
            "question": [
                {
                    "id": "1a",
                    "points": 3,
                    "results": [{"any_of": ["dh_table"], "other_convention": 1}],
                }
            ]
        },
        "r",
    )
    assert mark([dict(other[0])], {}, mine)["points"]["1a"] == 3
    with pytest.raises(ValueError, match="other_convention: a share from 0 to 1"):
        parse_marking_rule(
            {
                "question": [
                    {
                        "id": "1a",
                        "points": 3,
                        "results": [{"any_of": ["dh_table"], "other_convention": 2}],
                    }
                ]
            },
            "r",
        )


def test_points_by_hand_beyond_the_rule_are_refused() -> None:
    with pytest.raises(ValueError, match=r"^by_hand\.1a: at most 0 points"):
        mark([], {"1a": 3}, load_marking_rule())
    with pytest.raises(ValueError, match=r"^by_hand\.2b: at most 0 points"):
        mark([], {"2b": 1}, load_marking_rule())
    with pytest.raises(ValueError, match=r"^by_hand\.1b: at most 0 points"):
        mark([], {"1b": 1}, load_marking_rule())
    with pytest.raises(ValueError, match=r"^by_hand\.9z: no such question"):
        mark([], {"9z": 1}, load_marking_rule())


def test_every_checker_outcome_becomes_a_verdict_and_nothing_is_lost() -> None:
    outcomes = {
        "a": {"status": "checked", "verdict": "right", "message": "Right!", "hints": []},
        "b": {"status": "checked", "verdict": "wrong", "message": "No", "hint": "sign_terms"},
        "c": {"status": "invalid", "message": "Unreadable &lt;x&gt;", "hints": []},
        "d": {"status": "timeout", "message": "Too slow", "hints": []},
    }

    def checker(question: str, quantity: str, answer: str, lang: str) -> dict[str, Any]:
        if quantity == "nope":
            raise ValueError("quantity: unknown")
        return outcomes[answer]

    sheet = Sheet(
        answers=[
            AnswerIn(question="1b", quantity="A04[0,3]", answer="a"),
            AnswerIn(question="1b", quantity="A04[0,0]", answer="b"),
            AnswerIn(question="1b", quantity="A04[1,3]", answer="c"),
            AnswerIn(question="1b", quantity="A04[1,0]", answer="d"),
            AnswerIn(question="1b", quantity="nope", answer="<b>x</b>"),
        ],
        lang="en",
    )
    result = grade(sheet, checker=checker)
    assert [i["verdict"] for i in result["items"]] == [
        "right",
        "wrong",
        "invalid",
        "unchecked",
        "unknown",
    ]
    assert result["items"][2]["message"] == "Unreadable <x>"  # plain text
    assert result["items"][4]["answer"] == "&lt;b&gt;x&lt;/b&gt;"  # escaped, as /api/check
    assert result["counts"] == {"right": 1, "wrong": 1, "invalid": 1, "unknown": 1, "unchecked": 1}
    # 1b: 1 entry of weight 1 right of 11 shares of 2 points.
    assert result["points"]["1b"] == round(2 / 11, 3) and result["total"] == round(2 / 11, 3)


# --- with the real checker -------------------------------------------------------------


def example_sheet() -> dict[str, Any]:
    return tomllib.loads(EXAMPLE.read_text("utf-8"))


def test_the_example_sheet_gets_the_verdicts_its_comments_announce() -> None:
    result = grade(read_sheet(EXAMPLE).sheet)
    assert [i["verdict"] for i in result["items"]] == EXAMPLE_VERDICTS
    # 1a a DH table in another convention, 1.5; 1b 2 entries of weight 1 of 11 shares of
    # 2 points (⁰A₄ at q = 0 is wrong; A1 is a step, worth nothing by itself); 2a ω whole
    # (0.25 + 0.25 + 1) and v_E[2] (1) of 4.5 shares of 1 point (the first v_E[2] is
    # superseded); 2b the size of J⃗ and J⃗ whole (all of ⁰J's entries): 1; 2c det J, 1 of 2
    # (the singular set is wrong); 3a 2T4 = 1 of 8.875 shares of 4 points; 3b G3 = 1 of 5
    # shares of 1 point; 3c τ3 = 1 of 7 of 2.
    expected = {
        "1a": 1.5,
        "1b": 2 * 2 / 11,
        "2a": 2.5 / 4.5,
        "2b": 1,
        "2c": 1,
        "3a": 4 / 8.875,
        "3b": 0.2,
        "3c": 2 / 7,
    }
    assert result["points"] == {q: round(v, 3) for q, v in expected.items()}
    assert result["total"] == round(sum(expected.values()), 3) and result["out_of"] == 16


def test_a_sheet_with_every_result_right_gets_16() -> None:
    """Every point is gradable: no point is left to be given by hand."""
    answers: list[dict[str, Any]] = [
        {"question": question, "quantity": quantity, "answer": text}
        for quantity, (question, text) in right_results().items()
    ]
    answers.append({"question": "1a", "quantity": "dh_table", "answer": printed_cells()})
    sheet = Sheet.model_validate({"answers": answers, "lang": "en"})
    result = grade(sheet)
    wrong = [(i["quantity"], i["verdict"]) for i in result["items"] if i["verdict"] != "right"]
    assert wrong == []
    assert result["total"] == 16 and all(
        result["points"][q.id] == q.points for q in load_marking_rule().questions
    )


def _generic_lagrange(i: int) -> str:
    v = ["th1", "th2", "d3", "th4"]
    terms = [f"H{i}{j + 1}*{v[j]}dd" for j in range(4)]
    terms += [f"B{i}{j + 1}*{v[j]}d^2" for j in range(4)]
    terms += [f"C{i}{a}{b}*{v[a - 1]}d*{v[b - 1]}d" for a, b in ((1, 2), (1, 3), (1, 4))]
    terms += [f"C{i}{a}{b}*{v[a - 1]}d*{v[b - 1]}d" for a, b in ((2, 3), (2, 4), (3, 4))]
    return " + ".join([*terms, f"G{i}"])


def test_the_generic_lagrange_tau_with_names_scores_nothing_on_tau() -> None:
    """τ in the generic form, B and C named and never computed, earned 1.14 of 2 points
    when the checker filled the names in; it is refused now, and earns 0."""
    answers = [
        {"question": "3c", "quantity": f"tau{i}", "answer": _generic_lagrange(i)}
        for i in (1, 2, 3, 4)
    ]
    result = grade(Sheet.model_validate({"answers": answers, "lang": "en"}))
    assert [i["verdict"] for i in result["items"]] == ["invalid"] * 4
    assert all("3(c) asks you to compute" in i["hints"][0] for i in result["items"])
    assert result["points"]["3c"] == 0 and result["total"] == 0


def test_tau_is_read_with_the_sheets_own_h_and_g() -> None:
    """A wrong H11 (3a) and a wrong G3 (3b) are counted once: τ1 and τ3 written with the
    names are read with the sheet's own values and judged on what 3(c) adds. A τ written
    out in full is still compared with the derived τ, whatever the sheet's H."""
    b12 = "-a1*s2*(m2*lG2 + m3*a2)"
    tau1 = f"H11*th1dd + H12*th2dd + H14*th4dd + {b12}*th2d^2 + 2*{b12}*th1d*th2d"
    answers = [
        {"question": "3a", "quantity": "H[0,0]", "answer": "m1*lG1^2"},  # wrong
        {"question": "3b", "quantity": "G[2]", "answer": "m3*g"},  # wrong: the sign
        {"question": "3c", "quantity": "tau1", "answer": tau1},
        {"question": "3c", "quantity": "tau3", "answer": "H33*d3dd + G3"},
        {"question": "3c", "quantity": "tau3", "answer": "m3*d3dd + m3*g"},  # its own G3 in full
        {"question": "3c", "quantity": "tau4", "answer": right_answers()["tau4"][1]},
    ]
    result = grade(Sheet.model_validate({"answers": answers, "lang": "en"}))
    got = [(i["quantity"], i["verdict"]) for i in result["items"]]
    assert got == [
        ("H[0,0]", "wrong"),
        ("G[2]", "wrong"),
        ("tau1", "right"),
        ("tau3", "right"),
        ("tau3", "wrong"),  # written out, the carried sign is not the names' business
        ("tau4", "right"),
    ]


@pytest.fixture(scope="module")
def client() -> TestClient:
    return TestClient(create_app())


def test_api_grades_the_example_sheet_in_order(client: TestClient) -> None:
    r = client.post("/api/grade", json=example_sheet())
    assert r.status_code == 200, r.text
    body = r.json()
    sent = example_sheet()["answers"]
    assert [(i["question"], i["quantity"]) for i in body["items"]] == [
        (a["question"], a["quantity"]) for a in sent
    ]
    assert [i["verdict"] for i in body["items"]] == EXAMPLE_VERDICTS
    assert body["out_of"] == 16 and set(body["points"]) == {
        q.id for q in load_exercise("fr").questions
    }


NDJSON = {"Accept": "application/x-ndjson"}


def _lines(text: str) -> list[dict[str, Any]]:
    return [json.loads(line) for line in text.splitlines()]


def test_api_streams_the_progress_of_a_sheet_then_the_same_marks(client: TestClient) -> None:
    sheet = example_sheet()
    total = len(sheet["answers"])
    r = client.post("/api/grade", json=sheet, headers=NDJSON)
    assert r.status_code == 200, r.text
    assert r.headers["content-type"].startswith("application/x-ndjson")
    lines = _lines(r.text)
    steps = [line["progress"] for line in lines[:-1]]
    print(f"\n{total} answers: {len(lines)} lines, {len(steps)} of progress")
    assert steps[0] == {"done": 0, "total": total} and steps[-1] == {"done": total, "total": total}
    assert [s["done"] for s in steps] == list(range(total + 1))  # one line per answer
    plain = client.post("/api/grade", json=sheet)
    assert plain.status_code == 200
    assert lines[-1] == {"result": plain.json()}  # the marks, as the plain answer gives them


def test_api_progress_ends_with_an_error_when_a_sheet_cannot_be_checked(
    client: TestClient, monkeypatch: pytest.MonkeyPatch
) -> None:
    """The server stopping mid-sheet: 200 is sent already, so the last line says 503 and
    there are no marks; the client's share is given back."""
    with monkeypatch.context() as m:
        m.setattr(check.pool(), "closed", True)
        r = client.post("/api/grade", json=example_sheet(), headers=NDJSON)
    assert r.status_code == 200
    lines = _lines(r.text)
    assert lines[0] == {"progress": {"done": 0, "total": len(example_sheet()["answers"])}}
    assert lines[-1]["error"]["status"] == 503 and "result" not in lines[-1]
    assert lines[-1]["error"]["detail"][0]["type"] == "busy"
    again = client.post("/api/grade", json={"answers": []}, headers=NDJSON)
    assert _lines(again.text)[-1]["result"]["total"] == 0  # not 429: the share is back


def test_api_progress_refuses_bad_points_by_hand_before_any_line(client: TestClient) -> None:
    r = client.post("/api/grade", json={"answers": [], "by_hand": {"1a": 5}}, headers=NDJSON)
    assert r.status_code == 422 and r.json()["detail"][0]["loc"] == ["body", "by_hand", "1a"]
    again = client.post("/api/grade", json={"answers": []}, headers=NDJSON)
    assert again.status_code == 200  # not 429: the share is back


def test_cli_prints_progress_lines_when_standard_error_is_a_log(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    assert main(["grade", str(EXAMPLE), "--details", str(tmp_path)]) == 0
    _out, err = capsys.readouterr()
    total = len(example_sheet()["answers"])
    steps = [line for line in err.splitlines() if line.startswith("grading: ")]
    print("\n" + "\n".join(steps))
    counts = [int(line.split()[1]) for line in steps]
    assert counts == sorted(set(counts)) and counts[-1] == total  # rising, to the end
    assert len(counts) <= 10 and all(line.endswith(f"of {total} answers") for line in steps)


@pytest.mark.parametrize(
    ("body", "loc"),
    [
        ({"answers": [], "by_hand": {"1a": 5}}, ["body", "by_hand", "1a"]),
        ({"answers": "none"}, ["body", "answers"]),
        ({"answers": [{"question": "1b", "quantity": "A04[0,3]", "answer": 3}]}, None),
        ({"answers": [], "lang": "de"}, ["body", "lang"]),
        ({"answers": [], "colour": 1}, ["body", "colour"]),
    ],
)
def test_api_refuses_malformed_sheets_naming_the_field(
    client: TestClient, body: dict[str, Any], loc: list[str] | None
) -> None:
    r = client.post("/api/grade", json=body)
    assert r.status_code == 422, r.text
    got = r.json()["detail"][0]["loc"]
    # an answer is text or a table: its loc names the answer, then the kind expected
    assert got[: len(loc or got[:4])] == (loc or ["body", "answers", 0, "answer"])


def test_cli_grades_a_class_with_csv_and_details(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    first = tmp_path / "camille.toml"
    first.write_text(EXAMPLE.read_text("utf-8"), "utf-8")
    second = tmp_path / "dominique.json"
    second.write_text(
        json.dumps(
            {
                "student": "Dominique",
                "answers": [{"question": "2c", "quantity": "det_J_R0", "answer": "-a1*a2*s2"}],
            }
        ),
        "utf-8",
    )
    broken = tmp_path / "broken.toml"
    broken.write_text("answers = 3\n", "utf-8")
    marks = tmp_path / "marks.csv"
    details = tmp_path / "details"
    code = main(
        [
            "grade",
            str(first),
            str(broken),
            str(second),
            "--csv",
            str(marks),
            "--details",
            str(details),
            "--lang",
            "en",
        ]
    )
    out, err = capsys.readouterr()
    assert code == 2  # the broken sheet
    assert f"scara-lab: {broken}: answers: " in err
    lines = out.splitlines()
    assert lines[0].split() == ["student", "1a", "1b", "2a", "2b", "2c", "3a", "3b", "3c", "total"]
    assert lines[1].startswith("Camille Martin") and lines[1].endswith("5.356/16")
    assert lines[2].split() == ["Dominique", "0", "0", "0", "0", "1", "0", "0", "0", "1/16"]
    rows = list(csv.DictReader(marks.open(encoding="utf-8")))
    assert [r["student"] for r in rows] == ["Camille Martin", "Dominique"]
    assert rows[0]["total"] == "5.356" and rows[0]["unknown"] == "1" and rows[1]["2c"] == "1"
    text = (details / "camille.md").read_text("utf-8")
    assert text.startswith("# Marks for Camille Martin\n")
    assert "| 9 | 3a | H[0,0] | `m1*lG1^2 + (` | invalid | 0 |" in text
    assert "Superseded by a later answer" in text
    assert sorted(p.name for p in details.iterdir()) == ["camille.md", "dominique.md"]


def test_an_unknown_question_is_said_to_be_unknown() -> None:
    from app.instructor.grading import check_item

    def checker(question: str, quantity: str, answer: str, lang: str) -> dict[str, Any]:
        raise ValueError("quantity: unknown")

    for lang, says in (("fr", "La question « 9z » n'existe pas"), ("en", 'no question "9z"')):
        item = check_item(AnswerIn(question="9z", quantity="x", answer="1"), lang, checker)
        assert item["verdict"] == "unknown" and says in item["message"]
        assert "1a, 1b, 2a, 2b, 2c, 3a, 3b, 3c" in item["message"]
        known = check_item(AnswerIn(question="2c", quantity="x", answer="1"), lang, checker)
        assert "2c" in known["message"] and "9z" not in known["message"]


def test_one_sheet_and_a_french_title_with_elision(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    """« graded one sheet », « Correction d'Alice » and « Correction de Bruno »."""
    details = tmp_path / "details"
    for name in ("Alice Dupont", "Bruno Petit"):
        sheet = tmp_path / "sheet.toml"
        sheet.write_text(
            f'student = "{name}"\nlang = "fr"\n[[answers]]\nquestion = "2c"\n'
            'quantity = "det_J_R2"\nanswer = "a1*a2*s2"\n',
            "utf-8",
        )
        assert main(["grade", str(sheet), "--details", str(details)]) == 0
        err = capsys.readouterr().err
        assert "graded one sheet, one answer (one distinct check)" in err
        title = (details / "sheet.md").read_text("utf-8").splitlines()[0]
        assert title == (
            "# Correction d'Alice Dupont" if name[0] == "A" else "# Correction de Bruno Petit"
        )


def test_a_carried_forward_error_earns_half_on_a_sheet() -> None:
    """⁰A₄ wrong only because the sheet's own ³A₄ is wrong: half of each wrong entry's share;
    an own answer too long to read is ignored, never an error. By hand: ⁰A₃ = [[c12, −s12,
    0, a1 c1 + a2 c12], [s12, c12, 0, a1 s1 + a2 s12], [0, 0, 1, −d3], [0, 0, 0, 1]]; a ³A₄
    with (1, 2), (2, 2), (3, 3) of the wrong sign gives ⁰A₄ wrong in (1, 2), (2, 2), (3, 3)."""
    a03 = "c12, -s12, 0, a1 c1 + a2 c12; s12, c12, 0, a1 s1 + a2 s12; 0, 0, 1, -d3; 0, 0, 0, 1"
    a4_wrong = "c4, -s4, 0, 0; s4, c4, 0, 0; 0, 0, 1, d4; 0, 0, 0, 1"
    a04 = (
        "c124, -s124, 0, a1 c1 + a2 c12; s124, c124, 0, a1 s1 + a2 s12;"
        " 0, 0, 1, d4 - d3; 0, 0, 0, 1"
    )
    answers = [
        {"question": "1b", "quantity": "A03", "answer": a03},
        {"question": "1b", "quantity": "A4", "answer": a4_wrong},
        {"question": "1b", "quantity": "A04", "answer": a04},
        {"question": "1b", "quantity": "A1", "answer": "0" * 5000},
    ]
    result = grade(Sheet.model_validate({"answers": answers, "lang": "en"}))
    item = result["items"][2]
    assert item["verdict"] == "wrong" and item["consistent"] is True
    assert item["hints"][0] == (
        "Consistent with your ⁰A₃, ³A₄: it is their product; the error is in ³A₄ (1, 2),"
        " ³A₄ (2, 2), ³A₄ (3, 3)."
    )
    wrong = {q for q, v in item["entries"].items() if v != "right"}
    assert wrong == {"A04[0,1]", "A04[1,1]", "A04[2,2]"}
    # 1b: 11 shares of 2 points; right: (1,1), (1,4), (2,1), (2,4), (3,4) and the 4 zeros of
    # weight 0.25: 6 shares, plus half of (1,2), (2,2), (3,3): 1.5.
    assert result["points"]["1b"] == round(2 * (6 + 1.5) / 11, 3)
    assert result["items"][3]["verdict"] == "invalid"
