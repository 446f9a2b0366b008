"""The exercise's text for the panels: question statements and errata explanations (HTML)."""

from __future__ import annotations

from functools import lru_cache

from app.gui.render import esc, heading


@lru_cache(maxsize=2)
def question_texts(lang: str) -> dict[str, str]:
    """HTML heading and statement of each question, by id (empty until the text loads)."""
    return {}


def erratum_explanation(answer_id: str, lang: str) -> str | None:
    """HTML explanation of an erratum, if the content has one."""
    del answer_id, lang
    return None


__all__ = ["erratum_explanation", "esc", "heading", "question_texts"]
