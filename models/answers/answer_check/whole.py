"""Matrices and vectors checked whole: every entry checked as a result of its own, a grid of
verdicts, the size, and errors carried from the student's own earlier answers.

A matrix answer is the text of a whole matrix (:mod:`models.answers.notation_matrix` cuts
it into entries) or a grid of texts (a JSON array of arrays, the GUI's grid). A vector may
also be one formula with the frames' unit vectors ``x0 … z4`` (``(th1d + th2d + th4d) z0``),
projected on R0. Each entry is then read and checked by
:func:`models.answers.answer_check.verdict.check_text` (its own quantity: ``A04[1,2]``).

**Carried-forward errors.** ⁰A₂ = ⁰A₁ ¹A₂, ⁰A₃ = ⁰A₂ ²A₃, ⁰A₄ = ⁰A₃ ³A₄: a wrong ⁰Aₖ equal
to the product of the student's own factors (``own``, as checked earlier) is *consistent*
with them, and the hint says which factor holds the error, and where.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from typing import Any

import sympy as sp

from models.answers import notation
from models.answers.answer_check.catalogue import Quantity, catalogue
from models.answers.answer_check.diagnosis import Issue
from models.answers.answer_check.exact import exact_zero
from models.answers.answer_check.probing import Probe, clearly_different
from models.answers.answer_check.verdict import CheckResult, Verdict, check, check_text
from models.answers.notation_errors import NotationError
from models.answers.notation_matrix import is_grid, split_matrix
from models.derivation.labels import Label

#: An answer to a whole: its text, or its entries' texts row by row.
WholeAnswer = str | Sequence[Sequence[str]]

#: The products a transform of R0 is, by the student's own factors (longest first).
CHAINS: dict[str, tuple[tuple[str, ...], ...]] = {
    "A02": (("A1", "A2"),),
    "A03": (("A02", "A3"), ("A1", "A2", "A3")),
    "A04": (("A03", "A4"), ("A1", "A2", "A3", "A4")),
}


@dataclass(frozen=True)
class EntryResult:
    """One entry of a whole: its quantity id, and its check or the reason it was not read.

    A cell of the vector Jacobian (a vector: three entries of ⁰J) has its own ``label``
    and the verdicts of the entries it stands for, ``parts``.
    """

    quantity: str
    result: CheckResult | None = None
    error: NotationError | None = None
    expr: Any = None
    label: Label | None = None
    parts: Mapping[str, str] | None = None

    @property
    def verdict(self) -> str:
        """``right``, ``wrong`` or ``invalid``."""
        return "invalid" if self.result is None else self.result.verdict


@dataclass(frozen=True)
class WholeResult:
    """The verdict on a whole matrix or vector: right when every entry is right.

    ``grid``: the entries' results, row by row (empty when the size is wrong); ``issues``:
    what concerns the whole (``wrong_shape``, ``consistent_with_own``); ``consistent``: the
    answer equals the product of the student's own factors (a carried-forward error).
    """

    quantity: str
    verdict: Verdict
    grid: tuple[tuple[EntryResult, ...], ...]
    issues: tuple[Issue, ...] = ()
    consistent: bool = False

    @property
    def codes(self) -> tuple[str, ...]:
        return tuple(i.code for i in self.issues)

    def entry_verdicts(self) -> dict[str, str]:
        """Every entry's verdict, by its quantity id (a Jacobian's cell: its entries of ⁰J)."""
        out: dict[str, str] = {}
        for row in self.grid:
            for e in row:
                out.update(e.parts if e.parts is not None else {e.quantity: e.verdict})
        return out


def basis_names() -> dict[str, sp.Matrix]:
    """The unit vectors of R0 … R4 by name (``x0`` … ``z4``), each a column in R0, from the
    catalogue's ⁰A₁ … ⁰A₄ (a check worker has the catalogue, not the derivation)."""
    c = catalogue()
    frames = [sp.eye(4), c["A1"].expr, c["A02"].expr, c["A03"].expr, c["A04"].expr]
    out = {}
    for i, frame in enumerate(frames):
        for k, axis in enumerate("xyz"):
            out[f"{axis}{i}"] = frame[:3, k]
    return out


def _label(q: Quantity) -> Label:
    return Label(q.label, q.latex)


def entry_texts(answer: WholeAnswer) -> list[list[str]]:
    """The entries' texts of a whole answer, row by row (a text is cut by
    :func:`~models.answers.notation_matrix.split_matrix`). Raises NotationError."""
    if isinstance(answer, str):
        return split_matrix(answer)
    rows = [list(r) for r in answer]
    if not rows or not all(isinstance(e, str) for r in rows for e in r):
        raise NotationError("not_text")
    return rows


def read_whole(q: Quantity, answer: WholeAnswer) -> list[list[str]] | sp.Matrix:
    """The entries' texts (a grid), or for a vector typed as one formula with unit vectors,
    its components on R0 (a Matrix). Raises NotationError."""
    if q.kind == "vector" and isinstance(answer, str) and not is_grid(answer):
        value = notation.read(answer, basis_names()).value
        if not isinstance(value, sp.MatrixBase):
            raise NotationError("vector_expected", label=q.label)
        return sp.Matrix(value)
    return entry_texts(answer)


def _shape_issue(q: Quantity, rows: int, cols: list[int]) -> Issue | None:
    want_rows, want_cols = q.shape or (1, 1)
    if q.kind == "vector" and ((rows == 1 and cols[0] == want_rows) or set(cols) == {1}):
        got = cols[0] if rows == 1 else rows
        if got == want_rows:
            return None
        return Issue("wrong_size", {"label": _label(q), "rows": want_rows, "got_rows": got})
    if len(set(cols)) > 1:
        return Issue("ragged_rows", {"label": _label(q), "counts": cols})
    if rows != want_rows or cols[0] != want_cols:
        return Issue(
            "wrong_shape",
            {
                "label": _label(q),
                "rows": want_rows,
                "cols": want_cols,
                "got_rows": rows,
                "got_cols": cols[0],
            },
        )
    return None


def _check_entry(q: Quantity, i: int, j: int, text_or_expr: Any) -> EntryResult:
    entry = catalogue()[q.entry_id(i, j)]
    try:
        if isinstance(text_or_expr, str):
            expr, result = check_text(entry, text_or_expr)
        else:
            expr, result = text_or_expr, check(entry, text_or_expr)
    except NotationError as exc:
        return EntryResult(entry.id, error=exc)
    return EntryResult(entry.id, result=result, expr=expr)


def _as_matrix(q: Quantity, answer: WholeAnswer) -> sp.Matrix | None:
    """A whole answer read as a Matrix of q's shape, or None (unreadable, wrong size)."""
    try:
        read = read_whole(q, answer)
        if isinstance(read, sp.MatrixBase):
            return sp.Matrix(read)
        rows = len(read)
        cols = [len(r) for r in read]
        if _shape_issue(q, rows, cols) is not None:
            return None
        values = [[notation.read(e).value for e in r] for r in read]
        m = sp.Matrix(values)
        return m.reshape(*q.shape) if q.shape and m.shape != q.shape else m
    except NotationError:
        return None


def _differ(x: sp.Expr, y: sp.Expr, probe: Probe) -> bool:
    """Whether two entries differ: a numeric witness (quick), else the exact test."""
    if clearly_different(probe(x), probe(y)):
        return True
    return exact_zero(sp.expand(x - y), simplify=False) is False


def _equal(a: sp.Matrix, b: sp.Matrix, probe: Probe) -> bool:
    if a.shape != b.shape:
        return False
    return not any(_differ(a[k], b[k], probe) for k in range(len(a)))


def _carried(q: Quantity, answer: sp.Matrix, own: Mapping[str, WholeAnswer]) -> Issue | None:
    """``consistent_with_own`` if ``answer`` is the product of the student's own factors,
    naming the factors and the wrong entries of each."""
    for chain in CHAINS.get(q.id, ()):
        if not all(name in own for name in chain):
            continue
        factors = [(catalogue()[name], _as_matrix(catalogue()[name], own[name])) for name in chain]
        if any(m is None for _f, m in factors):
            continue
        product = factors[0][1]
        for _f, m in factors[1:]:
            product = product * m  # type: ignore[operator]
        probe = Probe()
        if not _equal(answer, product, probe):  # type: ignore[arg-type]
            continue
        wrong: list[Label] = []
        for f, m in factors:
            assert m is not None
            for k in range(len(m)):
                i, j = divmod(k, m.cols)
                if _differ(m[k], f.expr[i, j], probe):
                    entry = catalogue()[f.entry_id(i, j)]
                    wrong.append(Label(entry.label, entry.latex))
        if not wrong:
            continue  # right factors: their product is the right answer
        return Issue(
            "consistent_with_own",
            {"factors": [_label(f) for f, _m in factors], "where": wrong[:6]},
        )
    return None


def check_whole(
    quantity: str | Quantity, answer: WholeAnswer, own: Mapping[str, WholeAnswer] | None = None
) -> WholeResult:
    """Check a whole matrix or vector, entry by entry (see the module's docstring).

    ``own``: the student's own answers to the factors (``{"A1": text, "A2": grid}``) for
    the carried-forward hint. Raises NotationError when the text cannot be cut into
    entries or read as a vector; an unreadable entry is an entry of the grid.
    """
    q = catalogue()[quantity] if isinstance(quantity, str) else quantity
    if q.shape is None:
        raise ValueError(f"{q.id} is not a matrix or a vector")
    if q.kind == "vector_matrix":
        return check_vector_jacobian(q, answer)
    read = read_whole(q, answer)
    rows_n, cols_n = q.shape
    if isinstance(read, sp.MatrixBase):
        values: list[list[Any]] = [[read[i, 0]] for i in range(read.rows)]
        cells = values if len(values) == rows_n else []
        if not cells:
            issue = Issue("wrong_size", {"label": _label(q), "rows": rows_n, "got_rows": read.rows})
            return WholeResult(q.id, "wrong", (), (issue,))
    else:
        if q.kind == "matrix" and len(read) == 1 and len(read[0]) == 1:
            # One formula for a whole matrix: not a matrix of the wrong size, but no matrix.
            raise NotationError("matrix_expected", label=q.label, rows=rows_n, cols=cols_n)
        shape = _shape_issue(q, len(read), [len(r) for r in read])
        if shape is not None:
            return WholeResult(q.id, "wrong", (), (shape,))
        cells = read if len(read) == rows_n else [[e] for e in read[0]]
    grid = tuple(
        tuple(_check_entry(q, i, j, cells[i][j]) for j in range(cols_n)) for i in range(rows_n)
    )
    verdicts = [e.verdict for row in grid for e in row]
    verdict: Verdict = "right" if all(v == "right" for v in verdicts) else "wrong"
    issues: list[Issue] = []
    consistent = False
    bad = [e for row in grid for e in row if e.verdict != "right"]
    if bad:
        where = [_entry_label(e) for e in bad]
        issues.append(Issue("entries_wrong", {"count": len(bad), "where": where}))
    if verdict == "wrong" and q.id == "A04_q0":
        issues.append(Issue("look_at_q0"))
    if verdict == "wrong" and own and q.id in CHAINS and "invalid" not in verdicts:
        value = sp.Matrix([[e.expr for e in row] for row in grid])
        carried = _carried(q, value, own)
        if carried is not None:
            issues.insert(0, carried)
            consistent = True
    return WholeResult(q.id, verdict, grid, tuple(issues), consistent)


def _entry_label(e: EntryResult) -> Label:
    if e.label is not None:
        return e.label
    entry = catalogue()[e.quantity]
    return Label(entry.label, entry.latex)


_AXES = ("x₀", "y₀", "z₀")


def _vector_cell(q: Quantity, r: int, c: int, text: str) -> EntryResult:
    """One cell of the vector Jacobian: a vector (unit vectors, or 0), its three components
    on R0 checked as the entries (3r … 3r + 2, c) of ⁰J."""
    names = ("V", "ω")
    label = Label(f"J⃗ ({names[r]}, {c + 1})", rf"\vec{{J}}_{{{names[r]},{c + 1}}}")
    cell_id = f"{q.id}[{r},{c}]"
    try:
        value = notation.read(text, basis_names()).value
        if not isinstance(value, sp.MatrixBase):
            if value != 0:
                raise NotationError("vector_expected", label=label.text)
            value = sp.zeros(3, 1)
    except NotationError as exc:
        return EntryResult(cell_id, error=exc, label=label)
    parts: dict[str, str] = {}
    issues: list[Issue] = []
    for k in range(3):
        entry = catalogue()[f"J_R0[{3 * r + k},{c}]"]
        result = check(entry, value[k])
        parts[entry.id] = result.verdict
        if result.verdict == "wrong" and not issues:
            issues.append(Issue("wrong_component", {"axis": _AXES[k]}))
            issues.extend(result.issues[:1])
    verdict: Verdict = "right" if all(v == "right" for v in parts.values()) else "wrong"
    return EntryResult(
        cell_id,
        result=CheckResult(cell_id, verdict, tuple(issues)),
        expr=sp.Matrix(value),
        label=label,
        parts=parts,
    )


def check_vector_jacobian(q: Quantity, answer: WholeAnswer) -> WholeResult:
    """The vector Jacobian J⃗ of 2(b): 2 rows (V and ω) × 4 columns of vectors, each typed
    with the unit vectors (``a1 y1 - a2 y2``, ``z0``, ``0``), compared with ⁰J three
    components at a time."""
    read = entry_texts(answer)
    rows, cols = q.shape or (2, 4)
    shape = _shape_issue(q, len(read), [len(r) for r in read])
    if shape is not None:
        return WholeResult(q.id, "wrong", (), (shape,))
    grid = tuple(tuple(_vector_cell(q, r, c, read[r][c]) for c in range(cols)) for r in range(rows))
    bad = [e for row in grid for e in row if e.verdict != "right"]
    if not bad:
        return WholeResult(q.id, "right", grid)
    where = [_entry_label(e) for e in bad]
    issues = (
        Issue("entries_wrong", {"count": len(bad), "where": where}),
        Issue("jacobian_columns"),
    )
    return WholeResult(q.id, "wrong", grid, issues)
