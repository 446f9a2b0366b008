"""Interface strings in French and English, read from ``content/ui.toml``."""

from __future__ import annotations

import tomllib
from functools import lru_cache
from importlib import resources

LANGUAGES: tuple[str, ...] = ("fr", "en")


@lru_cache(maxsize=1)
def strings() -> dict[str, dict[str, str]]:
    """Every interface string, by key then language."""
    text = resources.files("content").joinpath("ui.toml").read_text("utf-8")
    return tomllib.loads(text)


def t(key: str, lang: str, **values: object) -> str:
    """The string ``key`` in ``lang``, with ``{placeholders}`` filled in."""
    if lang not in LANGUAGES:
        raise ValueError(f"lang: expected one of {', '.join(LANGUAGES)}, got {lang!r}")
    return strings()[key][lang].format(**values)


def table(prefix: str, lang: str) -> dict[str, str]:
    """Every string whose key starts with ``prefix_``, by the rest of its key, in ``lang``
    (a module's interface strings: ``table("classroom", "fr")["folder"]``)."""
    if lang not in LANGUAGES:
        raise ValueError(f"lang: expected one of {', '.join(LANGUAGES)}, got {lang!r}")
    return _table(prefix, lang)


@lru_cache(maxsize=64)
def _table(prefix: str, lang: str) -> dict[str, str]:
    start = prefix + "_"
    return {k[len(start) :]: v[lang] for k, v in strings().items() if k.startswith(start)}
