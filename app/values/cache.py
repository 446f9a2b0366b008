"""A disk cache for the typeset derivation (seconds of sympy work at every start otherwise).

Entries are JSON files in ``$XDG_CACHE_HOME/scara-lab`` (``~/.cache/scara-lab``),
keyed by a hash of every source they depend on (``models/``, ``content/``,
``app/html/typeset.py``, ``app/html/linebreak.py``, ``app/values/panels.py``) and of the
sympy and latex2mathml versions, so a changed derivation can never be served from a stale file.
``SCARA_LAB_CACHE=off`` disables it. A test checks that a cached value equals a
fresh computation.
"""

from __future__ import annotations

import functools
import hashlib
import json
import os
from collections.abc import Callable
from importlib.metadata import version
from pathlib import Path
from typing import TypeVar

T = TypeVar("T")

_ROOT = Path(__file__).resolve().parents[2]
_SOURCES = (
    "models/**/*.py",
    "content/*.toml",
    "app/html/typeset.py",
    "app/html/linebreak.py",
    "app/values/panels.py",
)


def cache_dir() -> Path:
    base = os.environ.get("XDG_CACHE_HOME") or str(Path.home() / ".cache")
    return Path(base) / "scara-lab"


def enabled() -> bool:
    return os.environ.get("SCARA_LAB_CACHE", "on").lower() not in ("off", "0", "no")


@functools.cache
def source_key() -> str:
    """:func:`compute_source_key`, taken once, when this module is imported with the code it
    describes: a process that runs old code must never file its values under the key of
    newer sources on disk (a server left running while the tree changes)."""
    return compute_source_key()


def compute_source_key() -> str:
    """A hash of the sources and library versions the cached values depend on."""
    h = hashlib.sha256()
    for pattern in _SOURCES:
        for path in sorted(_ROOT.glob(pattern)):
            h.update(path.relative_to(_ROOT).as_posix().encode())
            h.update(path.read_bytes())
    for lib in ("sympy", "latex2mathml"):
        h.update(f"{lib}=={version(lib)}".encode())
    return h.hexdigest()[:20]


def cached(name: str, compute: Callable[[], T]) -> T:
    """``compute()``, read from the cache when a file with the current key exists."""
    if not enabled():
        return compute()
    path = cache_dir() / f"{name}-{source_key()}.json"
    try:
        return json.loads(path.read_text(encoding="utf-8"))  # type: ignore[no-any-return]
    except (OSError, ValueError):
        pass
    value = compute()
    try:
        path.parent.mkdir(parents=True, exist_ok=True)
        tmp = path.with_suffix(f".{os.getpid()}.tmp")
        tmp.write_text(json.dumps(value), encoding="utf-8")
        tmp.replace(path)
    except OSError:
        pass
    return value


source_key()  # now, while the sources on disk are the ones this process imported
