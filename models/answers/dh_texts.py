"""The sentences of the DH table check, in French or English, from ``content/dh_table.toml``.

Plain text, not escaped: the app escapes what it puts in a page. The data of a sentence are
codes (``up``, ``above``, ``theta``…) translated through ``[word]``, and numbers.
"""

from __future__ import annotations

import tomllib
from functools import lru_cache
from importlib import resources
from typing import Any

from models.answers.dh_cells import DHCellError
from models.answers.dh_table import Choice, DHVerdict, Problem
from models.answers.notation_errors import fill

__all__ = ["choice_text", "error_text", "note_text", "problem_text", "texts", "verdict_text"]

#: Data fields whose value is a code of ``[word]``.
_WORDS = ("column", "found_column", "where", "student", "figure", "kind")


@lru_cache(maxsize=1)
def texts() -> dict[str, Any]:
    """``content/dh_table.toml``."""
    text = resources.files("content").joinpath("dh_table.toml").read_text("utf-8")
    return tomllib.loads(text)


def _fill(template: str, data: dict[str, Any], lang: str) -> str:
    words = texts()["word"][lang]
    filled = {k: words.get(str(v), v) if k in _WORDS else v for k, v in data.items()}
    return fill(template, filled)


def _row_data(row: int | None, column: str | None) -> dict[str, Any]:
    data: dict[str, Any] = {"row": row, "column": column}
    if row is not None:
        data |= {"prev": row - 1, "next": row + 1, "frame": row}
    return data


def problem_text(problem: Problem, lang: str = "en") -> str:
    """The sentence of a broken rule."""
    data = _row_data(problem.row, problem.column) | problem.data
    return _fill(texts()["rule"][problem.rule][lang], data, lang)


def choice_text(choice: Choice, lang: str = "en") -> str:
    """The sentence of a free choice."""
    return _fill(texts()["choice"][choice.code][lang], choice.data, lang)


def note_text(note: str, lang: str = "en") -> str | None:
    """The sentence of a reader's note, or None for a note this check does not mention."""
    table = texts()["note"].get(note)
    return None if table is None else str(table[lang])


def verdict_text(verdict: DHVerdict, lang: str = "en") -> str:
    """The verdict line: right, right in another convention (saying how), or wrong."""
    if verdict.verdict == "wrong":
        return str(texts()["verdict"]["wrong"][lang])
    if verdict.convention == "figure":
        return str(texts()["verdict"]["right"][lang])
    template = texts()["difference"][lang]
    parts = [fill(template, d) for d in verdict.differences]
    joined = ", ".join(parts)
    return fill(texts()["verdict"]["other"][lang], {"differences": joined})


def error_text(error: DHCellError, lang: str = "en") -> str:
    """Why a table cannot be read, naming the row and the column."""
    data = _row_data(error.row, error.column) | error.data
    if error.notation_error is not None:
        data["reason"] = error.notation_error.message(lang)
    return _fill(texts()["error"][error.kind][lang], data, lang)
