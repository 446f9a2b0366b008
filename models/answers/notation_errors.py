"""Why a text is not a formula of the notation: a kind code and its data; texts in content/.

:class:`NotationError` carries a ``kind`` (a key of ``[error.*]`` in
``content/notation.toml``) and the data its sentence needs (``column``, ``fragment``,
``name``, ``suggestion``, ``limit``…). The sentence, in French or English, is built from
that file by :meth:`NotationError.message`; ``str(error)`` is the English one. Nothing
reads a message to find out what went wrong: code reads ``kind``.
"""

from __future__ import annotations

import string
from functools import lru_cache
from typing import Any

from content import load, require_lang

#: The languages of the texts.


@lru_cache(maxsize=1)
def texts() -> dict[str, Any]:
    """``content/notation.toml``: the help of the notation and the sentence of each error kind."""
    return load("notation.toml")


def error_kinds() -> tuple[str, ...]:
    """Every kind of :class:`NotationError`, as written in ``content/notation.toml``."""
    return tuple(texts()["error"])


def fill(template: str, data: dict[str, Any]) -> str:
    """``template`` with ``{placeholders}`` from ``data`` (a missing one is left empty)."""
    out = []
    for literal, name, _spec, _conv in string.Formatter().parse(template):
        out.append(literal)
        if name is not None:
            out.append(str(data.get(name, "")))
    return "".join(out)


class NotationError(ValueError):
    """The text is not a formula of the course's notation: ``kind`` says why, ``data`` where.

    >>> e = NotationError("unknown_name", name="x", column=4)
    >>> e.kind, e.data["column"]
    ('unknown_name', 4)
    """

    def __init__(self, kind: str, **data: Any) -> None:
        if kind not in texts()["error"]:
            raise KeyError(f"no text for the notation error kind {kind!r}")
        self.kind = kind
        self.data: dict[str, Any] = data
        super().__init__(self.message("en"))

    def template(self, lang: str) -> str:
        """The sentence's template in ``lang`` (the variant ``…_suggestion`` when there is one)."""
        table = texts()["error"][self.kind]
        if self.data.get("suggestion") and f"{lang}_suggestion" in table:
            return str(table[f"{lang}_suggestion"])
        return str(table[lang])

    def message(self, lang: str = "en") -> str:
        """The sentence a student reads, in ``lang`` (plain text, not escaped)."""
        return fill(self.template(require_lang(lang)), self.data)
