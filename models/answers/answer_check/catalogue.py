"""The catalogue of checkable results: every result a student can check, by id.

:func:`catalogue` lists them with the question each answers and the derived expression
from :func:`models.derivation.derive.derive` (θ3 = 0, as printed). Matrix and vector ids use
**0-based** ``[row, column]`` indices, like sympy; labels (from :mod:`models.derivation.labels`)
use the course's 1-based indices:

* ``1b``: ``A04[i,j]`` (the 16 entries of ⁰A₄);
* ``2a``: ``omega_4[k]`` and ``v_E[k]`` (components on x₀, y₀, z₀ for k = 0, 1, 2);
* ``2c``: ``det_J_R2`` (det ²J, the course's) and ``det_J_R0`` (det ⁰J = −det ²J);
* ``3a``: ``2T1`` … ``2T4``, ``2T``, ``H[i,j]``;
* ``3b``: ``G[i]`` (``G[2]`` is G₃ = −m₃g) and ``V`` (accepted up to a constant);
* ``3c``: ``B[i,j]`` (coefficient of q̇ⱼ² in τᵢ), ``C[i,k]`` (coefficient of the
  product q̇ₐq̇_b in τᵢ, where (a, b) = :data:`models.derivation.symbols.C_PAIRS` [k], 1-based:
  k = 0…5 ↔ 12, 13, 14, 23, 24, 34; so ``C[0,0]`` is the course's C₁₁₂), and
  ``tau1`` … ``tau4`` (which may use the course's names ``H11`` … ``H44`` of 3a and
  ``G1`` … ``G4`` of 3b; not ``B12`` or ``C112``, which 3(c) asks to compute).
"""

from __future__ import annotations

import threading
from collections.abc import Mapping
from dataclasses import dataclass

import sympy as sp

from models.answers.questions import RESULT_QUESTIONS
from models.derivation import symbols as s
from models.derivation.derive import Derivation, derive
from models.derivation.labels import LABELS, Label, entry
from models.derivation.q3_dynamic_model import centres_of_gravity

#: The questions that ask for results, in the exercise's order.
QUESTIONS: tuple[str, ...] = RESULT_QUESTIONS


@dataclass(frozen=True)
class Confusion:
    """A known mix-up: an answer equal to ``expr`` gets the hint ``code`` naming ``label``."""

    code: str
    expr: sp.Expr
    label: Label


@dataclass(frozen=True)
class Quantity:
    """One checkable result.

    ``label``/``latex``: its name, plain Unicode and LaTeX; ``expr``: the derived
    expression. ``simplest`` marks results the question asks in their simplest form (1b,
    2a), ``up_to_constant`` the potential (any term independent of q is accepted),
    ``velocity_product`` the product of joint velocities a B or C entry multiplies in τ,
    ``names`` the course's names the answer may use (τ: ``H11``, ``G3``…), ``confusions``
    the known mix-ups with another result (det ⁰J for det ²J), ``sign_code`` the hint of an
    answer of the wrong sign (G: ``gravity_sign``, which names the convention G = ∂V/∂q).
    ``shape``: (rows, columns) of a matrix or vector checked whole (``expr`` is then a
    Matrix, and each entry is a quantity of its own, :meth:`entry_id`); ``part_of``: the
    whole an entry belongs to.
    """

    id: str
    question: str
    label: str
    latex: str
    expr: sp.Expr
    simplest: bool = False
    up_to_constant: bool = False
    velocity_product: sp.Expr | None = None
    names: Mapping[str, sp.Expr] | None = None
    confusions: tuple[Confusion, ...] = ()
    sign_code: str = "sign"
    shape: tuple[int, int] | None = None
    part_of: str | None = None
    form: str | None = None

    @property
    def kind(self) -> str:
        """``expr`` (one formula), ``matrix`` or ``vector`` (checked whole, entry by entry),
        ``shape`` (a size, ``2x4``), ``set`` (a condition on q, compared as a set) or
        ``vector_matrix`` (the vector Jacobian: a matrix of vectors)."""
        if self.form is not None:
            return self.form
        if self.shape is None:
            return "expr"
        return "vector" if self.shape[1] == 1 and self.id not in _MATRIX_IDS else "matrix"

    def entry_id(self, i: int, j: int = 0) -> str:
        """The id of one entry of a matrix or vector quantity (``A1[0,3]``, ``v_E[2]``)."""
        return f"{self.id}[{i}]" if self.kind == "vector" else f"{self.id}[{i},{j}]"


def _quantity(qid: str, question: str, label: Label, expr: sp.Expr, **kw: object) -> Quantity:
    return Quantity(qid, question, label.text, label.latex, expr, **kw)  # type: ignore[arg-type]


def course_names() -> dict[str, sp.Expr]:
    """The names a τ answer may use, flattened as the reader reads them, with their derived
    values: ``H11`` … ``H44`` (computed in 3a) and ``G1`` … ``G4`` (computed in 3b).

    ``B12``, ``C112``… are not among them: they are what 3(c) asks to compute, so a τ
    that names them would be checked with the values it was asked for (the reader refuses
    them, and points at the quantities ``B[i,j]`` and ``C[i,k]``).
    """
    d = derive()
    names: dict[str, sp.Expr] = {}
    for i in range(4):
        for j in range(4):
            names[f"H{i + 1}{j + 1}"] = d.H[i, j]
        names[f"G{i + 1}"] = d.G[i]
    return names


def tau_row_names(row: int) -> dict[str, sp.Expr]:
    """The names of τ_{row+1} and what each multiplies there: ``H{i}{j}`` → q̈ⱼ, ``G{i}`` → 1.

    τᵢ = Σⱼ Hᵢⱼ q̈ⱼ + (velocity terms) + Gᵢ: a sheet's own values of these names change
    the expected τᵢ by (own − derived) × the factor (grading reads τ with the sheet's H, G).
    """
    out: dict[str, sp.Expr] = {f"H{row + 1}{j + 1}": s.qdd[j] for j in range(4)}
    out[f"G{row + 1}"] = sp.S.One
    return out


def course_name_symbols() -> dict[str, sp.Symbol]:
    """The same names as :func:`course_names`, each as a symbol printed as the course writes
    it (``H_{11}``, ``C_{1,12}``): to show an answer as it was written."""
    names: dict[str, sp.Symbol] = {}
    for i in range(4):
        for j in range(4):
            names[f"H{i + 1}{j + 1}"] = sp.Symbol(entry("H", i, j).latex)
        names[f"G{i + 1}"] = sp.Symbol(entry("G", i).latex)
    return names


def name_quantity(name: str) -> str | None:
    """The quantity a τ name stands for: ``H12`` → ``H[0,1]``, ``G3`` → ``G[2]``; else None."""
    if len(name) == 3 and name[0] == "H" and name[1] in "1234" and name[2] in "1234":
        return f"H[{int(name[1]) - 1},{int(name[2]) - 1}]"
    if len(name) == 2 and name[0] == "G" and name[1] in "1234":
        return f"G[{int(name[1]) - 1}]"
    return None


_CATALOGUE: dict[str, Quantity] = {}
_LOCK = threading.Lock()


def catalogue() -> dict[str, Quantity]:
    """Every checkable result by id, in the exercise's order (see the module's docstring).

    Built once per process (the derivation takes seconds), or given by :func:`install`.
    """
    with _LOCK:
        if not _CATALOGUE:
            _CATALOGUE.update(_build())
    return _CATALOGUE


def install(entries: Mapping[str, Quantity]) -> None:
    """Use ``entries``, built by another process, as the catalogue (a check worker)."""
    with _LOCK:
        _CATALOGUE.clear()
        _CATALOGUE.update(entries)


#: The matrices checked whole (a vector is any other quantity of one column).
_MATRIX_IDS = ("A1", "A2", "A3", "A4", "A02", "A03", "A04", "A04_q0", "J_R0", "J_R2")


def _whole(
    qid: str, question: str, label: Label, value: sp.Matrix, entry_label: str, **kw: object
) -> list[Quantity]:
    """A matrix or vector quantity and one quantity per entry (listed after it)."""
    whole = _quantity(qid, question, label, value, shape=value.shape)
    out = [whole]
    for i in range(value.rows):
        for j in range(value.cols):
            lab = entry(entry_label, i) if whole.kind == "vector" else entry(entry_label, i, j)
            out.append(
                _quantity(whole.entry_id(i, j), question, lab, value[i, j], part_of=qid, **kw)
            )
    return out


def centre_velocities() -> tuple[sp.Matrix, sp.Matrix, sp.Matrix]:
    """V_G1, V_G2, V_G3 relative to R0, in R0 (each 3×1), from the derivation's frames."""
    d = derive()
    positions = centres_of_gravity(d.A0)
    return tuple(sp.simplify(s.time_derivative(p)) for p in positions)  # type: ignore[return-value]


def _build() -> dict[str, Quantity]:
    d = derive()
    out = [*_question_1b(d), *_questions_2a_2b(d), *_question_2c(d), *_question_3(d)]
    return {q.id: q for q in out}


def _question_1b(d: Derivation) -> list[Quantity]:
    out: list[Quantity] = []
    for k in range(4):
        out += _whole(f"A{k + 1}", "1b", LABELS[f"A{k + 1}"], d.A[k], f"A{k + 1}", simplest=True)
    for k in (2, 3):
        out += _whole(f"A0{k}", "1b", LABELS[f"A0{k}"], d.A0[k - 1], f"A0{k}", simplest=True)
    out += _whole("A04", "1b", LABELS["A04"], d.A04, "A04", simplest=True)
    zero_q = {x: sp.S.Zero for x in s.q}
    out += _whole("A04_q0", "1b", LABELS["A04_at_q0"], d.A04.xreplace(zero_q), "A04_at_q0")
    return out


def _questions_2a_2b(d: Derivation) -> list[Quantity]:
    out: list[Quantity] = []
    for name in ("omega_4", "v_E"):
        out += _whole(name, "2a", LABELS[name], getattr(d, name), name, simplest=True)
    out.append(
        _quantity(
            "J_vec",
            "2b",
            Label("J⃗", r"\vec{J}"),
            d.J_R0,
            shape=(d.J_R0.rows // 3, d.J_R0.cols),
            form="vector_matrix",
        )
    )
    out += _whole("J_R0", "2b", LABELS["J_R0"], d.J_R0, "J_R0")
    vector_shape = sp.Tuple(d.J_R0.rows // 3, d.J_R0.cols)
    matrix_shape = sp.Tuple(*d.J_R0.shape)
    jvec, j0 = LABELS["J_vector_shape"], Label("dim ⁰J", r"\dim {}^{0}J")
    out.append(
        _quantity(
            "J_vec_shape",
            "2b",
            jvec,
            vector_shape,
            form="shape",
            confusions=(Confusion("other_shape", matrix_shape, LABELS["J_R0"]),),
        )
    )
    out.append(
        _quantity(
            "J_R0_shape",
            "2b",
            j0,
            matrix_shape,
            form="shape",
            confusions=(Confusion("other_shape", vector_shape, Label("J⃗", r"\vec{J}")),),
        )
    )
    return out


def _question_2c(d: Derivation) -> list[Quantity]:
    out: list[Quantity] = []
    out += _whole("J_R2", "2c", LABELS["J_R2"], d.J_R2, "J_R2")
    det_r2, det_r0 = LABELS["det_J_R2"], LABELS["det_J_R0"]
    out.append(
        _quantity(
            "det_J_R2",
            "2c",
            det_r2,
            d.det_J_R2,
            confusions=(Confusion("other_frame", d.det_J_R0, det_r0),),
        )
    )
    out.append(
        _quantity(
            "det_J_R0",
            "2c",
            det_r0,
            d.det_J_R0,
            confusions=(Confusion("other_frame", d.det_J_R2, det_r2),),
        )
    )
    out.append(
        _quantity(
            "singular_set",
            "2c",
            Label("det J = 0", r"\det J = 0"),
            sp.FiniteSet(*d.singular_theta2),
            form="set",
        )
    )
    return out


def _question_3(d: Derivation) -> list[Quantity]:
    out: list[Quantity] = []
    for i, velocity in enumerate(centre_velocities()):
        out += _whole(f"V_G{i + 1}", "3a", LABELS[f"V_G{i + 1}"], velocity, f"V_G{i + 1}")
    for i in range(4):
        out.append(_quantity(f"2T{i + 1}", "3a", LABELS[f"2T{i + 1}"], d.twice_T_bodies[i]))
    out.append(_quantity("2T", "3a", LABELS["2T"], d.twice_T))
    for i in range(4):
        for j in range(4):
            out.append(_quantity(f"H[{i},{j}]", "3a", entry("H", i, j), d.H[i, j]))
    for i in range(4):
        out.append(_quantity(f"G[{i}]", "3b", entry("G", i), d.G[i], sign_code="gravity_sign"))
    out.append(_quantity("V", "3b", LABELS["V"], d.V, up_to_constant=True))
    # B and C entry by entry, each with the velocity product its column multiplies.
    for name, matrix, products in (("B", d.B, d.qd_squared), ("C", d.C, d.qd_products)):
        for i in range(4):
            for k, product in enumerate(products):
                out.append(
                    _quantity(
                        f"{name}[{i},{k}]",
                        "3c",
                        entry(name, i, k),
                        matrix[i, k],
                        velocity_product=product,
                    )
                )
    names = course_names()
    for i in range(4):
        out.append(_quantity(f"tau{i + 1}", "3c", LABELS[f"tau{i + 1}"], d.tau[i], names=names))
    return out


def quantities_by_question() -> dict[str, list[Quantity]]:
    """The catalogue grouped by question id, in :data:`QUESTIONS` order."""
    grouped: dict[str, list[Quantity]] = {q: [] for q in QUESTIONS}
    for quantity in catalogue().values():
        grouped[quantity.question].append(quantity)
    return grouped


def siblings(quantity: Quantity) -> list[Quantity]:
    """The other results of the same question (and of the same matrix or vector, for an
    entry) whose expression differs and is not 0 (an answer equal to one of them was meant
    for it)."""
    return [
        q
        for q in quantities_by_question()[quantity.question]
        if q.kind == "expr"
        and q.part_of == quantity.part_of
        and q.id != quantity.id
        and q.expr != 0
        and q.expr != quantity.expr
    ]
