"""A student's B and C of 3(c) (and optionally their H) as a forward model for "Run my model".

The course writes ``τ = H q̈ + B [q̇ⱼ²] + C [q̇ₐq̇_b] + G``: **B** (4×4) the coefficients of the
squared velocities, **C** (4×6) those of the products in the order of
:data:`models.derivation.symbols.C_PAIRS` (12, 13, 14, 23, 24, 34; ``C[0,0]`` is C₁₁₂), as
the checker's ``B[i,j]`` and ``C[i,k]``. Each is a whole matrix read as the checker reads one
(:func:`models.answers.answer_check.whole.entry_texts`, then the safe reader entry by entry,
never ``eval``). With g = 0 the student's ``b = B [q̇ⱼ²] + C [q̇ₐq̇_b]``, and H is the **true
H** (what 3(a) computed), or the student's when they give one. The model is then run exactly
as a τ's (:func:`models.answers.student_model.run_beside_true`).
"""

from __future__ import annotations

import sympy as sp

from models.answers import notation
from models.answers.answer_check.catalogue import catalogue
from models.answers.answer_check.whole import WholeAnswer, entry_texts
from models.answers.notation_errors import NotationError
from models.answers.student_model import ModelError, StudentModel, held_joints
from models.derivation import symbols as s

#: The course's velocity matrices of 3(c) and their sizes: ``B`` (4×4) multiplies the squared
#: velocities [q̇ⱼ²], ``C`` (4×6) the products [q̇ₐq̇_b] in the order of
#: :data:`models.derivation.symbols.C_PAIRS` (12, 13, 14, 23, 24, 34).
COEFFICIENTS: dict[str, tuple[int, int]] = {"B": (4, 4), "C": (4, len(s.C_PAIRS))}
#: The sizes of the matrices a student may give for a model: B, C and, optionally, H.
SHAPES: dict[str, tuple[int, int]] = {**COEFFICIENTS, "H": (4, 4)}


def velocity_products() -> dict[str, sp.Matrix]:
    """The columns B and C multiply: [q̇ⱼ²] and [q̇ₐq̇_b]."""
    return {
        "B": sp.Matrix([x**2 for x in s.qd]),
        "C": sp.Matrix([s.qd[a - 1] * s.qd[b - 1] for a, b in s.C_PAIRS]),
    }


def coefficient_model(b: sp.Matrix, c: sp.Matrix) -> StudentModel:
    """The model of a student's B and C with the **true H** (3(a)'s, from the catalogue):
    ``b = B [q̇ⱼ²] + C [q̇ₐq̇_b]`` (g = 0: no G)."""
    h = sp.Matrix(4, 4, lambda i, j: catalogue()[f"H[{i},{j}]"].expr)
    products = velocity_products()
    bias = (b * products["B"] + c * products["C"]).xreplace({s.g: sp.S.Zero})
    return StudentModel(h, sp.Matrix(bias), (), frozenset())


def _read_matrix(name: str, answer: WholeAnswer) -> tuple[sp.Matrix, frozenset[str]]:
    """One of B, C and H (a whole text or a grid of texts) read entry by entry."""
    rows, cols = SHAPES[name]
    try:
        texts = entry_texts(answer)
    except NotationError as exc:
        raise ModelError("unreadable", None, exc, matrix=name) from None
    lengths = tuple(len(r) for r in texts)
    if len(texts) != rows or set(lengths) != {cols}:
        raise ModelError(
            "wrong_shape", None, matrix=name, shape=(rows, cols), got=(len(texts), lengths)
        )
    values: list[list[sp.Expr]] = []
    notes: set[str] = set()
    for i, row in enumerate(texts):
        values.append([])
        for j, text in enumerate(row):
            where = (i, j)
            try:
                reading = notation.read(text, catalogue()[f"{name}[{i},{j}]"].names)
            except NotationError as exc:
                raise ModelError("unreadable", None, exc, matrix=name, entry=where) from None
            value = reading.value
            if not isinstance(value, sp.Expr) or isinstance(value, sp.MatrixBase):
                raise ModelError("vector", None, matrix=name, entry=where)
            if value.has(*s.qdd):
                raise ModelError("acceleration", None, matrix=name, entry=where)
            values[-1].append(value)
            notes |= reading.notes
    return sp.Matrix(values), frozenset(notes)


def read_coefficients(b: WholeAnswer, c: WholeAnswer, h: WholeAnswer | None = None) -> StudentModel:
    """The model of a student's B (4×4, of [q̇ⱼ²]) and C (4×6, of [q̇ₐq̇_b]), each a whole
    matrix as the checker reads one (a text: rows by ``;`` or new lines, entries by ``&``
    or a comma and a space, or LaTeX ``bmatrix``; or a grid of texts), with the true H, or
    the student's ``h`` (4×4) when given (a joint whose row and column of it are zero is
    held, as for a τ).

    Raises :class:`ModelError` naming the matrix (and the entry): ``wrong_shape``,
    ``unreadable``, ``vector`` (an entry that is not one formula), ``acceleration`` (an
    entry with a q̈: B, C and H multiply accelerations or velocities, they hold none).
    """
    b_matrix, b_notes = _read_matrix("B", b)
    c_matrix, c_notes = _read_matrix("C", c)
    model = coefficient_model(b_matrix, c_matrix)
    notes = b_notes | c_notes
    if h is None:
        return StudentModel(model.H, model.b, model.held, notes)
    h_matrix, h_notes = _read_matrix("H", h)
    h_matrix = h_matrix.xreplace({s.g: sp.S.Zero})
    return StudentModel(h_matrix, model.b, held_joints(h_matrix), notes | h_notes)
