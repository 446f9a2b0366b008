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
from app.instructor.grading import AnswerIn, Sheet, grade, read_sheet
from app.instructor.marking import load_marking_rule, mark, parse_marking_rule
from models.answers.dh_table import printed_cells
from tests.support.grading_sheets import right_answers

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
    # 3a: 5 energies (weight 1) and 10 entries of H (weight 0.5): 10 shares of 0.4 point.
    got = items(
        ("3a", "2T1", "right"),
        ("3a", "H[0,1]", "right"),
        ("3a", "H[1,0]", "right"),  # the same result (H is symmetric): counted once
        ("3a", "2T3", "wrong"),
    )
    marks = mark(got, {}, rule)
    assert marks["points"]["3a"] == 0.6
    assert [i["points"] for i in got] == [0.4, 0.2, 0, 0]
    assert marks["total"] == 0.6 and marks["out_of"] == 16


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
    marks = mark(got, {"2c": 1}, rule)
    assert [i["counted"] for i in got] == [False, True, True, True, True, True, True]
    assert [i["marked"] for i in got] == [True, True, True, True, False, False, True]
    assert marks["points"] == {
        "1a": 3,
        "1b": 0,
        "2a": 0,
        "2b": 0,
        "2c": 1,
        "3a": 0,
        "3b": 0.2,
        "3c": 0,
    }
    assert marks["total"] == 4.2
    assert marks["by_hand"] == {"2b": 0, "2c": 1}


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
    with pytest.raises(ValueError, match=r"^by_hand\.2b: at most 1 points"):
        mark([], {"2b": 1.5}, load_marking_rule())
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
    assert result["points"]["1b"] == round(2 / 12, 3) and result["total"] == round(2 / 12, 3)


# --- with the real checker -------------------------------------------------------------


def example_sheet() -> dict[str, Any]:
    return tomllib.loads(EXAMPLE.read_text("utf-8"))


def test_the_example_sheet_gets_the_verdicts_its_comments_announce() -> None:
    result = grade(read_sheet(EXAMPLE).sheet)
    assert [i["verdict"] for i in result["items"]] == EXAMPLE_VERDICTS
    # 1a a DH table in another convention, 1.5; 1b 2 of 12 entries of 2 points; 2a 1 of 6
    # components of 1 point (the first v_E[2] is superseded); 2b 1 by hand; 2c det J (1)
    # + 0.5 by hand; 3a 2T4 = 1 of 10 shares of 4 points; 3b G3 = 1 of 5 shares of 1 point;
    # 3c τ3 = 1 of 7 of 2 points.
    expected = {
        "1a": 1.5,
        "1b": round(2 * 2 / 12, 3),
        "2a": round(1 / 6, 3),
        "2b": 1,
        "2c": 1.5,
        "3a": 0.4,
        "3b": 0.2,
        "3c": round(2 / 7, 3),
    }
    assert result["points"] == expected
    total = 1.5 + 2 * 2 / 12 + 1 / 6 + 1 + 1.5 + 0.4 + 0.2 + 2 / 7
    assert result["total"] == round(total, 3) and result["out_of"] == 16


def test_a_sheet_with_every_result_right_and_full_marks_by_hand_gets_16() -> None:
    answers: list[dict[str, Any]] = [
        {"question": question, "quantity": quantity, "answer": text}
        for quantity, (question, text) in right_answers().items()
    ]
    answers.append({"question": "1a", "quantity": "dh_table", "answer": printed_cells()})
    sheet = Sheet.model_validate({"answers": answers, "by_hand": {"2b": 1, "2c": 1}, "lang": "en"})
    result = grade(sheet)
    wrong = [(i["quantity"], i["verdict"]) for i in result["items"] if i["verdict"] != "right"]
    assert wrong == []
    assert result["total"] == 16 and all(
        result["points"][q.id] == q.points for q in load_marking_rule().questions
    )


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
    assert lines[1].startswith("Camille Martin") and lines[1].endswith("5.386/16")
    assert lines[2].split() == ["Dominique", "0", "0", "0", "0", "1", "0", "0", "0", "1/16"]
    rows = list(csv.DictReader(marks.open(encoding="utf-8")))
    assert [r["student"] for r in rows] == ["Camille Martin", "Dominique"]
    assert rows[0]["total"] == "5.386" and rows[0]["unknown"] == "1" and rows[1]["2c"] == "1"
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
