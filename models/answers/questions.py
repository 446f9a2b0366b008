"""The exercise's questions: their ids, by part, in the exercise's order.

Every other list of question ids is derived from these: the API's ``question`` field,
the catalogue of checkable results, the parts the panels show, the grading sheet.

Examples
--------
>>> QUESTION_IDS
('1a', '1b', '2a', '2b', '2c', '3a', '3b', '3c')
>>> RESULT_QUESTIONS[0], PART_OF["2c"]
('1b', '2')
"""

from __future__ import annotations

from typing import TYPE_CHECKING, Literal

__all__ = [
    "DH_TABLE_QUESTION",
    "PARTS",
    "PART_OF",
    "QUESTION_IDS",
    "RESULT_QUESTIONS",
    "QuestionId",
]

#: The parts of the exercise and the questions in each, in order.
PARTS: dict[str, tuple[str, ...]] = {
    "1": ("1a", "1b"),
    "2": ("2a", "2b", "2c"),
    "3": ("3a", "3b", "3c"),
}
#: Every question, in the exercise's order.
QUESTION_IDS: tuple[str, ...] = tuple(q for qs in PARTS.values() for q in qs)
#: The part each question belongs to.
PART_OF: dict[str, str] = {q: part for part, qs in PARTS.items() for q in qs}
#: The question that asks for the Denavit-Hartenberg table (checked as a table).
DH_TABLE_QUESTION = "1a"
#: The questions that ask for results (formulas), checked one result at a time.
RESULT_QUESTIONS: tuple[str, ...] = tuple(q for q in QUESTION_IDS if q != DH_TABLE_QUESTION)

if TYPE_CHECKING:
    QuestionId = str
else:
    #: A question id as a type: pydantic validates it, and the JSON schema lists the ids.
    QuestionId = Literal[QUESTION_IDS]
