"""The texts of "check my answer", filled with escaped values: verdict lines, hints, the
sentences of unreadable formulas, the notation's help and the panel's words.

Hints and statuses come from ``content/check_hints.toml``; the sentences of unreadable
formulas and the notation's help from ``content/notation.toml`` (the same texts
:class:`models.answers.notation.NotationError` speaks). Templates are trusted (only ``&``, ``<``,
``>`` escaped); every value, which may come from the student's text, is escaped fully.
"""

from __future__ import annotations

import html
import string
from functools import lru_cache
from typing import Any

from content import load
from models.answers.notation_errors import texts as notation_texts

#: A value to put in a template: plain text, and MathML for the HTML version if it has one.
Item = dict[str, str]


@lru_cache(maxsize=1)
def hint_texts() -> dict[str, Any]:
    """``content/check_hints.toml``: statuses, hints, joins and the panel's words, fr and en."""
    return load("check_hints.toml")


def template(section: str, key: str, lang: str) -> str:
    """A template of ``content/check_hints.toml``."""
    return str(hint_texts()[section][key][lang])


def words(lang: str) -> dict[str, str]:
    """The words of the GUI's "check my answer" panel."""
    return {key: str(value[lang]) for key, value in hint_texts()["panel"].items()}


def fill(text: str, values: dict[str, list[Item]], lang: str) -> dict[str, str]:
    """``{"text", "html"}`` of a trusted template filled with values.

    Each value is a list of items ``{"text"[, "mathml"]}``; ``text`` items are escaped
    here, the MathML comes from sympy's printer (never from the student's text).
    """
    text_parts: list[str] = []
    html_parts: list[str] = []
    for literal, name, _spec, _conv in string.Formatter().parse(text):
        text_parts.append(html.escape(literal, quote=False))
        html_parts.append(html.escape(literal, quote=False))
        if name is None:
            continue
        items = values.get(name, [])
        join = template("join", "or" if name in ("configurations", "ranges") else "list", lang)
        joiner = html.escape(join, quote=False)
        text_parts.append(joiner.join(html.escape(i["text"], quote=True) for i in items))
        html_parts.append(
            joiner.join(i.get("mathml") or html.escape(i["text"], quote=True) for i in items)
        )
    return {"text": "".join(text_parts), "html": "".join(html_parts)}


def status_message(status: str, lang: str, seconds: float) -> str:
    """The verdict line of a status (escaped)."""
    return fill(template("status", status, lang), {"seconds": [{"text": f"{seconds:g}"}]}, lang)[
        "text"
    ]


def hint(template_key: str, values: dict[str, list[Item]], lang: str) -> dict[str, str]:
    """A hint's ``{"text", "html"}``."""
    return fill(template("hint", template_key, lang), values, lang)


def error_kinds() -> tuple[str, ...]:
    """The kinds of unreadable formulas that have a sentence."""
    return tuple(notation_texts()["error"])


def error_sentence(kind: str, data: dict[str, str], lang: str) -> dict[str, str]:
    """The sentence of an unreadable formula, ``{"text", "html"}``, its values escaped
    (in the HTML, the student's fragments are set in ``<code>``)."""
    table = notation_texts()["error"].get(kind) or notation_texts()["error"]["not_text"]
    key = f"{lang}_suggestion" if data.get("suggestion") and f"{lang}_suggestion" in table else lang
    text_parts: list[str] = []
    html_parts: list[str] = []
    for literal, name, _spec, _conv in string.Formatter().parse(str(table[key])):
        text_parts.append(html.escape(literal, quote=False))
        html_parts.append(html.escape(literal, quote=False))
        if name is None:
            continue
        value = html.escape(str(data.get(name, "")), quote=True)
        text_parts.append(value)
        code = name in ("fragment", "name", "suggestion", "symbol", "command", "character")
        html_parts.append(f"<code>{value}</code>" if code and value else value)
    return {"text": "".join(text_parts), "html": "".join(html_parts)}


def notation_help(lang: str) -> dict[str, Any]:
    """The notation's help: ``summary`` and the reading ``rules``."""
    help_ = notation_texts()["help"][lang]
    return {"summary": str(help_["summary"]), "rules": [str(r) for r in help_["rules"]]}
