"""The exercise's content as data: its text in French and English, the printed answers, the
errata, the interface strings, the notation's help, the marking rule and the check's hints.

This module is the one reader of those files and the one home of the languages:
:data:`LANGUAGES`, the :data:`Lang` type and :func:`require_lang`. Both ``models`` and ``app``
read ``content`` through it (it imports neither).
"""

from __future__ import annotations

import tomllib
from functools import lru_cache
from importlib import resources
from typing import Any, Literal, TypeAlias

#: The languages of the exercise and of the interface, the first the default.
LANGUAGES: tuple[str, ...] = ("fr", "en")
#: A language code, as a type (for pydantic models and FastAPI queries).
Lang: TypeAlias = Literal["fr", "en"]
#: The default language (the exam's).
DEFAULT_LANG: Lang = "fr"


def require_lang(lang: object) -> Lang:
    """``lang`` if it is one of :data:`LANGUAGES`, else ValueError naming the field.

    >>> require_lang("en")
    'en'
    >>> require_lang("de")
    Traceback (most recent call last):
    ...
    ValueError: lang: expected one of fr, en, got 'de'
    """
    if lang not in LANGUAGES:
        raise ValueError(f"lang: expected one of {', '.join(LANGUAGES)}, got {lang!r:.20}")
    return lang  # type: ignore[return-value]


@lru_cache(maxsize=16)
def load(name: str) -> dict[str, Any]:
    """The TOML file ``content/<name>`` (``"ui.toml"``, ``"errata.toml"``…), parsed once."""
    return tomllib.loads(resources.files(__name__).joinpath(name).read_text("utf-8"))
