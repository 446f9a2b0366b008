"""Read a student's Denavit–Hartenberg table, cell by cell, into sympy (SI units).

A table is 4 rows of 4 cells, in the printed order α_i, a_i, θ_i, d_i. Each cell is read by
:mod:`models.answers.notation` (never ``eval``, ``sympify`` or ``parse_expr``), then
checked for what a DH cell may hold:

* an angle cell (α, θ): numbers in rad, ``π``, and the joint variables ``θ1 θ2 θ4``;
* a length cell (a, d): numbers **in mm** (as the exercise's table), ``a1 a2 d4``, ``d3``;
* a joint variable in the wrong column is read (the criterion says what is wrong with it);
  a length in an angle cell, any other name, a matrix, text longer than
  :data:`MAX_CELL_LENGTH` characters: :class:`DHCellError`, naming the row and the column.

Length cells are converted to metres: ``a1`` stays the symbol a1 (m), ``325`` becomes
13/40, ``d3`` stays d3 (m), so that the table's rows are :class:`~models.derivation.robot.DHRow`
of the same symbols as the exercise's.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

import sympy as sp

from models.answers import notation
from models.answers.notation_errors import NotationError
from models.derivation import symbols as s
from models.derivation.robot import DHRow

__all__ = [
    "COLUMNS",
    "MAX_CELL_LENGTH",
    "DHCellError",
    "StudentTable",
    "cell_text",
    "check_shape",
    "read_table",
]

#: The columns of the table, as printed.
COLUMNS: tuple[str, ...] = ("alpha", "a", "theta", "d")
#: Longest cell read, in characters (the longest sensible cell, ``θ4 + π/2``, has 8).
MAX_CELL_LENGTH = 60
#: The joint variables, in the order of q.
JOINT_SYMBOLS: tuple[sp.Symbol, ...] = (s.theta1, s.theta2, s.d3, s.theta4)
#: The lengths of the exercise a cell may name (m).
LENGTH_SYMBOLS: tuple[sp.Symbol, ...] = (s.a1, s.a2, s.d4)
_ANGLE_COLUMNS = ("alpha", "theta")
_MM = sp.Rational(1, 1000)


class DHCellError(ValueError):
    """A table that cannot be judged: ``kind`` says why, ``row`` (1…4) and ``column`` where.

    Kinds: ``shape`` (not 4 rows), ``row_shape`` (a row that is not 4 cells), ``not_text``,
    ``empty``, ``too_long``, ``notation`` (the reader's own ``notation_kind`` and sentence),
    ``matrix``, ``unit`` (a length in an angle cell), ``name`` (a name a DH cell cannot hold).
    """

    def __init__(
        self,
        kind: str,
        row: int | None = None,
        column: str | None = None,
        notation_error: NotationError | None = None,
        **data: Any,
    ) -> None:
        self.kind = kind
        self.row = row
        self.column = column
        self.notation_error = notation_error
        self.data: dict[str, Any] = data
        super().__init__(f"{kind} (row {row}, column {column})")


@dataclass(frozen=True)
class StudentTable:
    """A table as read: the rows in SI (sympy), the texts as typed, the reader's notes."""

    rows: tuple[DHRow, ...]
    texts: tuple[tuple[str, ...], ...]
    notes: frozenset[str] = field(default_factory=frozenset)

    def cell(self, row: int, column: str) -> sp.Expr:
        """The cell of ``row`` (1…4) and ``column`` (SI)."""
        return getattr(self.rows[row - 1], column)  # type: ignore[no-any-return]


def _course_name(symbol: sp.Basic) -> str:
    """A symbol as the course writes it: ``a_1`` → ``a1``, ``l_{G_1}`` → ``lG1``."""
    return str(symbol).replace("theta", "θ").translate(str.maketrans("", "", "_{}"))


def _read_cell(text: Any, row: int, column: str) -> tuple[sp.Expr, frozenset[str]]:
    if not isinstance(text, str):
        raise DHCellError("not_text", row, column)
    if len(text) > MAX_CELL_LENGTH:
        raise DHCellError("too_long", row, column, length=len(text), limit=MAX_CELL_LENGTH)
    if not text.strip():
        raise DHCellError("empty", row, column)
    try:
        reading = notation.read(text)
    except NotationError as exc:
        raise DHCellError("notation", row, column, notation_error=exc) from None
    except (RecursionError, MemoryError, OverflowError):
        raise DHCellError(
            "too_long", row, column, length=len(text), limit=MAX_CELL_LENGTH
        ) from None
    value = reading.value
    if isinstance(value, sp.MatrixBase):
        raise DHCellError("matrix", row, column)
    allowed = set(JOINT_SYMBOLS) | set(LENGTH_SYMBOLS)
    others = sorted(_course_name(x) for x in value.free_symbols - allowed)
    if others:
        raise DHCellError("name", row, column, name=others[0])
    if column in _ANGLE_COLUMNS:
        lengths = sorted(_course_name(x) for x in value.free_symbols & set(LENGTH_SYMBOLS))
        if lengths:
            raise DHCellError("unit", row, column, name=lengths[0])
        return value, reading.notes
    # A length cell is in mm: every length it names is read in mm too.
    in_mm = {x: x / _MM for x in (*LENGTH_SYMBOLS, s.d3)}
    return sp.expand(value.xreplace(in_mm) * _MM), reading.notes


def check_shape(answer: Any) -> None:
    """Refuse, without reading a cell, what is not 4 rows of 4 strings of at most
    :data:`MAX_CELL_LENGTH` characters (:class:`DHCellError`); cheap, for a caller that hands
    the table to a worker afterwards."""
    if not isinstance(answer, (list, tuple)) or len(answer) != 4:
        raise DHCellError("shape", count=len(answer) if isinstance(answer, (list, tuple)) else 0)
    for i, row in enumerate(answer, start=1):
        if not isinstance(row, (list, tuple)) or len(row) != 4:
            raise DHCellError("row_shape", i)
        for column, cell in zip(COLUMNS, row, strict=True):
            if not isinstance(cell, str):
                raise DHCellError("not_text", i, column)
            if len(cell) > MAX_CELL_LENGTH:
                raise DHCellError("too_long", i, column, length=len(cell), limit=MAX_CELL_LENGTH)


def read_table(answer: Any) -> StudentTable:
    """Read a table given as 4 rows of 4 strings (α, a, θ, d), else :class:`DHCellError`.

    >>> t = read_table([["0", "a1", "θ1", "0"], ["π", "275", "th2", "0"],
    ...                 ["pi", "0", "0", "d3"], ["π", "0", "θ4", "-20"]])
    >>> t.rows[1].a, t.rows[3].d
    (11/40, -1/50)
    """
    check_shape(answer)
    rows: list[DHRow] = []
    notes: set[str] = set()
    for i, row in enumerate(answer, start=1):
        values = []
        for column, cell in zip(COLUMNS, row, strict=True):
            value, cell_notes = _read_cell(cell, i, column)
            values.append(value)
            notes |= cell_notes
        rows.append(DHRow(*values))
    texts = tuple(tuple(str(c) for c in row) for row in answer)
    return StudentTable(tuple(rows), texts, frozenset(notes))


def cell_text(value: sp.Expr, column: str) -> str:
    """A cell of a table of :mod:`models` (SI) in the course's notation (mm, π, θ1…).

    >>> cell_text(s.theta4 + sp.pi / 2, "theta"), cell_text(sp.Rational(-1, 50), "d")
    ('θ4 + π/2', '-20')
    """
    if column not in _ANGLE_COLUMNS:
        value = sp.expand(value.xreplace({x: x * _MM for x in (*LENGTH_SYMBOLS, s.d3)}) / _MM)
    text = sp.sstr(value, order="lex")
    for old, new in (("theta_", "θ"), ("pi", "π"), ("_", "")):
        text = text.replace(old, new)
    return text
