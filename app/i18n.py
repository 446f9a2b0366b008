"""Interface strings in French and English, read from ``content/ui.toml``."""

from __future__ import annotations

from functools import lru_cache

from content import load, require_lang


@lru_cache(maxsize=1)
def strings() -> dict[str, dict[str, str]]:
    """Every interface string, by key then language."""
    return load("ui.toml")


def t(key: str, lang: str, **values: object) -> str:
    """The string ``key`` in ``lang``, with ``{placeholders}`` filled in."""
    return strings()[key][require_lang(lang)].format(**values)


def table(prefix: str, lang: str) -> dict[str, str]:
    """Every string whose key starts with ``prefix_``, by the rest of its key, in ``lang``
    (a module's interface strings: ``table("classroom", "fr")["folder"]``)."""
    return _table(prefix, require_lang(lang))


@lru_cache(maxsize=64)
def _table(prefix: str, lang: str) -> dict[str, str]:
    start = prefix + "_"
    return {k[len(start) :]: v[lang] for k, v in strings().items() if k.startswith(start)}
