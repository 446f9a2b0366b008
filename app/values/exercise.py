"""The exercise as ``GET /api/exercise`` gives it: question by question, each printed answer
with the derived result and the verdict, the errata explained, and the remarks."""

from __future__ import annotations

from dataclasses import asdict
from typing import Any

from app.html.exercise_text import load_errata, load_exercise, load_remarks
from app.values.panels import exercise_comparisons
from content import Lang


def exercise_description(lang: Lang) -> dict[str, Any]:
    """Each question (text as printed, in French, or in English), its printed answers
    (LaTeX as printed, MathML), the derived results (sympy) and the comparisons; for each
    erratum, the explanation; and the remarks."""
    text = load_exercise(lang)
    answers = exercise_comparisons()
    by_question: dict[str, list[dict[str, Any]]] = {}
    for a in answers:
        by_question.setdefault(a["question"], []).append(a)
    explanations = {e.id: e.text(lang) for e in load_errata()}
    questions = []
    for q in text.questions:
        items = [dict(a, explanation=explanations.get(a["id"])) for a in by_question.get(q.id, [])]
        questions.append(
            {
                "id": q.id,
                "part": q.part,
                "points": q.points,
                "statement": q.statement,
                "statement_after": q.statement_after,
                "answer_text": q.answer_text,
                "dh_table": asdict(q.dh_table) if q.dh_table else None,
                "answers": items,
            }
        )
    return {
        "lang": lang,
        "title": text.title,
        "questions": questions,
        "errata": [a["id"] for a in answers if not a["matches"]],
        "remarks": [
            {"id": r.id, "question": r.question, "text": r.text(lang)} for r in load_remarks()
        ],
    }
