"""A disk cache for the typeset derivation (seconds of sympy work at every start otherwise).

Entries are JSON files in ``$XDG_CACHE_HOME/scara-lab`` (``~/.cache/scara-lab``),
keyed by a hash of every source they depend on (``models/``, ``content/``,
``app/html/typeset.py``, ``app/html/linebreak.py``, ``app/values/panels.py``) and of the
sympy and latex2mathml versions, so a changed derivation can never be served from a stale file.
``SCARA_LAB_CACHE=off`` disables it. A test checks that a cached value equals a
fresh computation.

**A file is never trusted.** Each holds the value and a SHA-256 of its content (with the
sources' key); a file is used only when it is a JSON object of that form, its hash matches,
its value has the shape the caller expects (``valid``), and every piece of markup in it is
MathML made of MathML elements and attributes only (never a script, an event handler or a
link: the value ends up in the page). Anything else (``{}``, ``null``, a truncated file, a
directory, markup injected) is recomputed and the file written again. A temporary file that
cannot be put in place is removed.
"""

from __future__ import annotations

import contextlib
import functools
import hashlib
import json
import os
from collections.abc import Callable
from importlib.metadata import version
from pathlib import Path
from typing import TypeVar
from xml.etree import ElementTree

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


#: The MathML elements and attributes the typeset values use (latex2mathml's output).
MATHML_TAGS = frozenset(
    "math mrow mi mn mo ms mtext mspace msub msup msubsup munder mover munderover mfrac "
    "msqrt mroot mtable mtr mtd mstyle mpadded mphantom menclose mfenced semantics "
    "annotation".split()
)
MATHML_ATTRIBUTES = frozenset(
    "xmlns display displaystyle scriptlevel mathvariant mathsize mathcolor stretchy fence "
    "form separator lspace rspace maxsize minsize movablelimits accent accentunder "
    "columnalign rowalign columnspacing rowspacing columnlines rowlines frame width height "
    "depth voffset linethickness notation encoding symmetric largeop style".split()
)


def _digest(value: object) -> str:
    text = json.dumps(value, sort_keys=True, separators=(",", ":"), ensure_ascii=False)
    return hashlib.sha256((source_key() + text).encode()).hexdigest()


def safe_mathml(text: str) -> bool:
    """True if ``text`` is one ``<math>`` element of MathML elements and attributes only."""
    if "<!" in text or "<?" in text:  # no DOCTYPE, entities, comments or instructions
        return False
    try:
        root = ElementTree.fromstring(text)
    except ElementTree.ParseError:
        return False
    if root.tag.rsplit("}", 1)[-1] != "math":
        return False
    for element in root.iter():
        if element.tag.rsplit("}", 1)[-1] not in MATHML_TAGS:
            return False
        for name, value in element.attrib.items():
            if name.rsplit("}", 1)[-1].lower() not in MATHML_ATTRIBUTES:
                return False
            if name == "style" and any(w in value.lower() for w in ("url(", "expression", "@")):
                return False
    return True


def _markup_is_safe(value: object, key: str = "") -> bool:
    """Markup only under "mathml" keys, and there only :func:`safe_mathml`."""
    if isinstance(value, dict):
        return all(_markup_is_safe(v, str(k)) for k, v in value.items())
    if isinstance(value, list):
        return all(_markup_is_safe(v, key) for v in value)
    if isinstance(value, str):
        if key == "mathml":
            return safe_mathml(value)
        return "<" not in value
    return value is None or isinstance(value, bool | int | float)


def _read(path: Path, valid: Callable[[object], bool]) -> tuple[bool, object]:
    try:
        data = json.loads(path.read_text(encoding="utf-8"))
    except (OSError, ValueError, RecursionError):
        return False, None
    if not isinstance(data, dict) or set(data) != {"sha256", "value"}:
        return False, None
    value = data["value"]
    ok = data["sha256"] == _digest(value) and valid(value) and _markup_is_safe(value)
    return ok, value


def cached(
    name: str, compute: Callable[[], T], valid: Callable[[object], bool] = lambda _v: True
) -> T:
    """``compute()``, read from the cache when a file with the current key holds a value
    that passes every check (see the module's docstring), else computed and written."""
    if not enabled():
        return compute()
    path = cache_dir() / f"{name}-{source_key()}.json"
    ok, value = _read(path, valid)
    if ok:
        return value  # type: ignore[return-value]
    fresh = compute()
    tmp = path.with_suffix(f".{os.getpid()}.tmp")
    try:
        path.parent.mkdir(parents=True, exist_ok=True)
        tmp.write_text(json.dumps({"sha256": _digest(fresh), "value": fresh}), encoding="utf-8")
        tmp.replace(path)
    except OSError:
        with contextlib.suppress(OSError):
            tmp.unlink()
    return fresh


source_key()  # now, while the sources on disk are the ones this process imported
