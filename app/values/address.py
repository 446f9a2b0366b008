"""The page's address as a student's state: ``/?q=30,45,100,10&qd=…&lang=en&theta3=90&tab=2``,
and the DH table the student typed in question 1(a): ``dh=0|a1|θ1|0|π|a2|…`` (16 cells).

A student can reload, bookmark or paste the address to the instructor and come back to
the same place. Values are what a person types: degrees and millimetres (and their
rates); the address is written with at most two decimals. Reading is forgiving and
never fails: a value that is not a number, is missing or is out of range falls back
to the default or to the nearest limit, and :class:`Address` lists what was corrected
so the tab can say so. Nothing in the text is evaluated: the DH table's cells are kept as
text (at most 16, each cut to :data:`DH_CELL_MAX` characters), read later by the table's
own safe reader.
"""

from __future__ import annotations

import math
import urllib.parse
from dataclasses import dataclass, field

from app.values.state import THETA3_CHOICES, THETA3_DEGREES, ZERO4, StudentState
from app.values.units import to_display, to_si
from content import LANGUAGES
from models.derivation.robot import JOINTS

#: Longest address query read (a longer one is cut there): room for a DH table's 16 cells.
MAX_QUERY = 2048
#: The DH table's cells in the address (``dh=``), row by row, separated by this.
DH_SEPARATOR = "|"
#: Longest DH cell kept from an address (the table's reader reads no more).
DH_CELL_MAX = 60
#: The parts of the exercise panel, as they appear in the address (``tab=``).
TABS: tuple[str, ...] = ("1", "2", "3", "cycle", "sim")
#: Display ranges of q̇ and q̈ (degrees or mm per s, s²), as the sliders have them.
ACC_RANGE = (3000.0, 3000.0, 10000.0, 6000.0)


def display_ranges() -> dict[str, tuple[tuple[float, float], ...]]:
    """Each slider's range in display units: q within the i600's joint limits, q̇ within
    its speed limits, q̈ within :data:`ACC_RANGE`."""
    q = tuple(
        (round(to_display(i, j.lower), 6), round(to_display(i, j.upper), 6))
        for i, j in enumerate(JOINTS)
    )
    qd = tuple(
        (-round(to_display(i, j.max_speed), 6), round(to_display(i, j.max_speed), 6))
        for i, j in enumerate(JOINTS)
    )
    qdd = tuple((-top, top) for top in ACC_RANGE)
    return {"q": q, "qd": qd, "qdd": qdd}


@dataclass(frozen=True)
class Address:
    """A state read from an address, the open tab, and what had to be corrected."""

    state: StudentState
    tab: str = "1"
    corrections: tuple[str, ...] = field(default=())
    #: The DH table's 16 cells (α1, a1, θ1, d1, α2…), as text; None when not given.
    dh: tuple[str, ...] | None = None
    #: The page prefers reduced motion (``motion=reduced``, added by the page itself when
    #: the browser says ``prefers-reduced-motion``): nothing plays by itself.
    reduced_motion: bool = False


def _number(text: str) -> float | None:
    text = text.strip()
    if not text or len(text) > 24:
        return None
    try:
        value = float(text)
    except ValueError:
        return None
    return value if math.isfinite(value) else None


def _vector(name: str, text: str, corrections: list[str]) -> tuple[float, float, float, float]:
    ranges = display_ranges()[name]
    parts = text.split(",")
    if len(parts) != 4:
        corrections.append(f"{name}: 4 values expected")
    values = []
    for i in range(4):
        lower, upper = ranges[i]
        raw = parts[i] if i < len(parts) else ""
        number = _number(raw)
        if number is None:
            if i < len(parts):
                corrections.append(f"{name}[{i + 1}]: not a number")
            number = 0.0 if lower <= 0.0 <= upper else lower
        elif not lower <= number <= upper:
            corrections.append(f"{name}[{i + 1}] = {number:g} outside [{lower:g}, {upper:g}]")
            number = min(max(number, lower), upper)
        values.append(to_si(i, number))
    return (values[0], values[1], values[2], values[3])


def read(query: str, base: StudentState | None = None) -> Address:
    """The state an address's query stands for (``base`` for what it does not say).

    >>> a = read("q=30,45,100,10&lang=en&tab=2")
    >>> [round(x, 4) for x in a.state.q], a.state.lang, a.tab, a.corrections
    ([0.5236, 0.7854, 0.1, 0.1745], 'en', '2', ())
    >>> read("q=500,x,100").corrections
    ('q: 4 values expected', 'q[1] = 500 outside [-105, 105]', 'q[2]: not a number')
    >>> read("tab=sim&motion=reduced").reduced_motion, read("tab=sim").reduced_motion
    (True, False)
    """
    state = base or StudentState()
    corrections: list[str] = []
    query = query[:MAX_QUERY].lstrip("?")
    changes: dict[str, object] = {}
    tab = "1"
    dh: tuple[str, ...] | None = None
    reduced_motion = False
    try:
        pairs = urllib.parse.parse_qsl(query, keep_blank_values=True, max_num_fields=16)
    except ValueError:
        pairs = []
        corrections.append("address: too many fields")
    for key, value in pairs:
        if key in ("q", "qd", "qdd"):
            changes[key] = _vector(key, value, corrections)
        elif key == "lang":
            if value in LANGUAGES:
                changes["lang"] = value
            else:
                corrections.append("lang: fr or en")
        elif key == "theta3":
            by_degrees = {deg: choice for choice, deg in THETA3_DEGREES.items()}
            if value in by_degrees:
                changes["theta3"] = by_degrees[value]
            else:
                corrections.append("theta3: " + " or ".join(THETA3_DEGREES.values()))
        elif key == "dh":
            dh = _dh_cells(value, corrections)
        elif key == "tab":
            if value in TABS:
                tab = value
            else:
                corrections.append(f"tab: one of {', '.join(TABS)}")
        elif key == "motion":
            reduced_motion = value == "reduced"  # the page's own setting: never corrected
        # Other keys (viser's own, a tracker's) are left alone.
    return Address(state.with_(**changes), tab, tuple(corrections), dh, reduced_motion)


def _dh_cells(text: str, corrections: list[str]) -> tuple[str, ...]:
    """The 16 cells of ``dh=``: padded or cut to 16, each cut to :data:`DH_CELL_MAX`.

    >>> corrections = []
    >>> _dh_cells("0|a1|θ1", corrections)[:4], corrections
    (('0', 'a1', 'θ1', ''), ['dh: 16 cells expected, 3 given'])
    """
    cells = text.split(DH_SEPARATOR)
    if len(cells) != 16:
        corrections.append(f"dh: 16 cells expected, {len(cells)} given")
    cells = (cells + [""] * 16)[:16]
    out = []
    for k, cell in enumerate(cells):
        printable = "".join(c for c in cell if c.isprintable())
        if len(printable) > DH_CELL_MAX or printable != cell:
            corrections.append(f"dh[{k + 1}]: cut to {DH_CELL_MAX} printable characters")
        out.append(printable[:DH_CELL_MAX])
    return tuple(out)


def _fmt(values: tuple[float, ...]) -> str:
    shown = []
    for i, v in enumerate(values):
        x = round(to_display(i, v), 2)
        shown.append(f"{x:g}" if x != 0 else "0")
    return ",".join(shown)


def write(state: StudentState, tab: str = "1", dh: tuple[str, ...] | None = None) -> str:
    """The address query (with its ``?``) of a state, an open tab and a DH table's cells.

    >>> write(StudentState(q=(0.5235987755982988, 0.0, 0.1, 0.0), lang="en"), "2")
    '?q=30,0,100,0&lang=en&tab=2'
    """
    parts = [f"q={_fmt(state.q)}"]
    if state.qd != ZERO4:
        parts.append(f"qd={_fmt(state.qd)}")
    if state.qdd != ZERO4:
        parts.append(f"qdd={_fmt(state.qdd)}")
    if state.lang != "fr":
        parts.append(f"lang={state.lang}")
    if state.theta3 != THETA3_CHOICES[0]:
        parts.append(f"theta3={THETA3_DEGREES[state.theta3]}")
    if tab != "1":
        parts.append(f"tab={tab}")
    if dh and any(cell.strip() for cell in dh):
        cells = (c.replace(DH_SEPARATOR, "")[:DH_CELL_MAX] for c in dh)
        parts.append("dh=" + urllib.parse.quote(DH_SEPARATOR.join(cells), safe=""))
    return "?" + "&".join(parts)
