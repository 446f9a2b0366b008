"""The question ids, written once in models.answers.questions, and every list derived from them."""

from __future__ import annotations

import typing

from fastapi.testclient import TestClient

from app.api.main import create_app
from app.html.exercise_text import load_exercise
from app.instructor.marking import load_marking_rule
from models.answers import answer_check as ac
from models.answers.questions import (
    DH_TABLE_QUESTION,
    PART_OF,
    PARTS,
    QUESTION_IDS,
    RESULT_QUESTIONS,
    QuestionId,
)


def test_the_ids_read_in_the_exercise_order_part_by_part():
    assert QUESTION_IDS == tuple(q for qs in PARTS.values() for q in qs)
    assert all(q.startswith(PART_OF[q]) for q in QUESTION_IDS)
    assert RESULT_QUESTIONS == tuple(q for q in QUESTION_IDS if q != DH_TABLE_QUESTION)
    assert typing.get_args(QuestionId) == QUESTION_IDS


def test_the_catalogue_checks_a_result_of_every_result_question_and_no_other():
    assert ac.QUESTIONS == RESULT_QUESTIONS
    asked = {q.question for q in ac.catalogue().values()}
    assert asked == set(RESULT_QUESTIONS)


def test_the_exercise_text_and_the_marking_rule_have_exactly_these_questions():
    for lang in ("fr", "en"):
        assert tuple(q.id for q in load_exercise(lang).questions) == QUESTION_IDS
    assert tuple(q.id for q in load_marking_rule().questions) == QUESTION_IDS


def test_the_api_schema_lists_the_ids_and_refuses_any_other_by_its_field():
    client = TestClient(create_app())
    schema = client.get("/openapi.json").json()
    question = schema["components"]["schemas"]["CheckRequest"]["properties"]["question"]
    assert tuple(question["enum"]) == QUESTION_IDS
    assert question["description"] == "the question: " + ", ".join(QUESTION_IDS)
    r = client.post("/api/check", json={"question": "4a", "quantity": "A04[0,3]", "answer": "1"})
    assert r.status_code == 422
    assert [d["loc"][-1] for d in r.json()["detail"]] == ["question"]
