"""An answer sheet: what a student hands in, as the API takes it and as a file holds it.

A sheet (format: ``content/answer_sheet.example.toml``) is a list of (question, quantity,
answer) in the course's plain notation, and the points the instructor gives by hand;
:mod:`app.instructor.grading` checks and marks it.
"""

from __future__ import annotations

import html
import json
import tomllib
from dataclasses import dataclass
from pathlib import Path
from typing import Annotated, Any, Literal, get_args

from pydantic import BaseModel, ConfigDict, Field, ValidationError

from content import Lang
from models.answers.questions import QUESTION_IDS

#: Most answers one sheet may hold (the catalogue has 94 results).
MAX_ANSWERS = 300
#: Longest answer text kept; a longer one than the checker's limit is "invalid: too long".
MAX_ANSWER_CHARS = 10_000
#: The verdict of an item, from the checker's ``status`` and ``verdict``.
Verdict = Literal["right", "wrong", "invalid", "unknown", "unchecked"]
VERDICTS: tuple[str, ...] = get_args(Verdict)

#: A DH table as a sheet gives it: rows of strings (its check says when it is not 4 × 4).
DHTableIn = Annotated[
    list[
        Annotated[
            list[Annotated[str, Field(max_length=MAX_ANSWER_CHARS, strict=True)]],
            Field(max_length=10),
        ]
    ],
    Field(max_length=10),
]


class AnswerIn(BaseModel):
    """One answer of a sheet."""

    model_config = ConfigDict(extra="forbid")

    question: Annotated[str, Field(min_length=1, max_length=10, strict=True)] = Field(
        description="the question: " + ", ".join(QUESTION_IDS)
    )
    quantity: Annotated[str, Field(min_length=1, max_length=40, strict=True)] = Field(
        description='the result, e.g. "A04[0,3]" (see GET /api/check/quantities)'
    )
    answer: Annotated[str, Field(max_length=MAX_ANSWER_CHARS, strict=True)] | DHTableIn = Field(
        description='the formula in plain notation, e.g. "a1*c1 + a2*c12"; for "dh_table" '
        '(1a), the table: 4 rows of 4 strings α, a, θ, d (mm), e.g. [["0", "a1", "θ1", "0"], …]'
    )

    def key(self) -> str:
        """The answer as one string (a table as JSON), to tell equal answers apart."""
        if isinstance(self.answer, str):
            return self.answer
        return json.dumps(self.answer, ensure_ascii=False)

    def shown(self) -> str:
        """The answer as text (a table's rows separated by " | "), HTML-escaped."""
        if isinstance(self.answer, str):
            return html.escape(self.answer, quote=True)
        rows = (" ; ".join(row) for row in self.answer)
        return html.escape(" | ".join(rows), quote=True)


ByHand = Annotated[float, Field(ge=0, le=100, allow_inf_nan=False)]


class Sheet(BaseModel):
    """An answer sheet: the body of ``POST /api/grade``, and a sheet file's content."""

    model_config = ConfigDict(extra="forbid")

    answers: Annotated[list[AnswerIn], Field(max_length=MAX_ANSWERS)]
    lang: Lang = "fr"
    by_hand: dict[str, ByHand] = Field(
        default_factory=dict,
        description='points given by hand, by question, e.g. {"1a": 2.5} (see the marking rule)',
    )
    student: Annotated[str, Field(max_length=200)] | None = None
    student_id: Annotated[str, Field(max_length=200)] | None = None


@dataclass(frozen=True)
class SheetFile:
    """A sheet read from a file, with the name it is reported under."""

    path: Path
    sheet: Sheet

    @property
    def name(self) -> str:
        return self.sheet.student or self.path.stem


def _first_error(exc: ValidationError) -> str:
    e = exc.errors()[0]
    loc = ".".join(str(x) for x in e.get("loc", ())) or "sheet"
    return f"{loc}: {e.get('msg', 'invalid')}"


def read_sheet(path: Path) -> SheetFile:
    """Read a sheet file, TOML (``.toml``) or JSON (any other name).

    Parameters
    ----------
    path : Path
        The file.

    Returns
    -------
    SheetFile
        The sheet, and the name it is reported under.

    Raises
    ------
    ValueError
        One line, naming the file and the field.
    """
    try:
        text = path.read_text("utf-8")
        data: Any = json.loads(text) if path.suffix.lower() != ".toml" else tomllib.loads(text)
    except (OSError, UnicodeDecodeError, ValueError, RecursionError) as exc:
        reason = (str(exc).splitlines() or [type(exc).__name__])[0]
        raise ValueError(f"{path}: {reason}") from None
    try:
        return SheetFile(path, Sheet.model_validate(data))
    except ValidationError as exc:
        raise ValueError(f"{path}: {_first_error(exc)}") from None
