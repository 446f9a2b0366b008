"""The left-hand sides of the exercise's results, written once: plain Unicode and LaTeX.

The derived formulas (``app.values.panels``), the printed-vs-derived comparisons
(``app.values.panels.DERIVED_LHS``) and the catalogue of "check my answer"
(:mod:`models.answers.answer_check.catalogue`) all take their labels from here.

>>> LABELS["det_J_R2"].latex, LABELS["2T3"].text
('\\\\det({}^{2}J)', '2T₃')
>>> entry("C", 0, 0).text, entry("A04", 0, 3).latex
('C₁,₁₂', '\\\\left({}^{0}A_{4}\\\\right)_{14}')
"""

from __future__ import annotations

from dataclasses import dataclass

from models.derivation.symbols import C_PAIRS

_SUB = str.maketrans("0123456789", "₀₁₂₃₄₅₆₇₈₉")
_SUPER = str.maketrans("0123456789", "⁰¹²³⁴⁵⁶⁷⁸⁹")
_AXES = ("x", "y", "z")


def sub(n: int | str) -> str:
    """Subscript digits: ``sub(12)`` is ``₁₂``."""
    return str(n).translate(_SUB)


@dataclass(frozen=True)
class Label:
    """A result's name: ``text`` (plain Unicode) and ``latex`` (for typesetting)."""

    text: str
    latex: str


def _transform(upper: int, lower: int) -> Label:
    return Label(f"{str(upper).translate(_SUPER)}A{sub(lower)}", rf"{{}}^{{{upper}}}A_{{{lower}}}")


#: The angular velocity of body 4 and the velocity of E, both relative to R0 (vectors).
OMEGA_4 = Label("ω₄/₀", r"\vec{\omega}_{4/0}")
V_E = Label("V_E/R₀", r"\vec{V}_{E/\mathcal{R}_0}")
_IN_R0 = Label("|R₀", r"\big|_{\mathcal{R}_0}")


def _centre_velocity(i: int) -> Label:
    """The velocity of the centre of mass G_i relative to R0."""
    return Label(f"V_G{sub(i)}/R₀", rf"\vec{{V}}_{{G_{{{i}}}/\mathcal{{R}}_0}}")


def _expressed_in_r0(vector: Label) -> Label:
    return Label(vector.text + _IN_R0.text, vector.latex + _IN_R0.latex)


def _table() -> dict[str, Label]:
    table: dict[str, Label] = {}
    for i in range(1, 5):
        table[f"A{i}"] = _transform(i - 1, i)  # ⁰A₁, ¹A₂, ²A₃, ³A₄
    for i in range(1, 5):
        table[f"A0{i}"] = _transform(0, i)  # ⁰A₁ … ⁰A₄
    table["A04_at_q0"] = Label("⁰A₄|q=0", r"{}^{0}A_{4}\big|_{q=0}")
    table["omega_4"] = _expressed_in_r0(OMEGA_4)
    table["v_E"] = _expressed_in_r0(V_E)
    for i in range(1, 4):
        table[f"V_G{i}"] = _expressed_in_r0(_centre_velocity(i))
    table["J_vector"] = Label("⁰J", r"{}^{0}J")
    table["J_vector_shape"] = Label("dim J", r"\dim \vec{J}")
    table["J_R0"] = Label("⁰J", r"{}^{0}J")
    table["J_R2"] = Label("²J", r"{}^{2}J")
    table["det_J_R0"] = Label("det ⁰J", r"\det({}^{0}J)")
    table["det_J_R2"] = Label("det ²J", r"\det({}^{2}J)")
    table["singular_theta2"] = Label("θ₂", r"\theta_2")
    for i in range(1, 5):
        table[f"2T{i}"] = Label(f"2T{sub(i)}", f"2T_{{{i}}}")
    table["2T"] = Label("2T", "2T")
    for name in ("H", "V", "G", "B", "C"):
        table[name] = Label(name, name)
    table["tau"] = Label("τ", r"\tau")
    for i in range(1, 5):
        table[f"tau{i}"] = Label(f"τ{sub(i)}", rf"\tau_{{{i}}}")
    table["B12"] = Label("B₁₂", "B_{12}")
    table["B21"] = Label("B₂₁", "B_{21}")
    table["C1_12"] = Label("C₁,₁₂", "C_{1,12}")
    return table


#: Every result's label, by the names of ``content/printed_answers.toml`` (``quantity``).
LABELS: dict[str, Label] = _table()


def entry(matrix: str, i: int, j: int = 0) -> Label:
    """Return the label of one entry of a matrix or vector result, from **0-based** indices.

    Parameters
    ----------
    matrix : str
        ``A04`` (i, j), ``H``, ``B`` (i, j), ``C`` (i, k: the product q̇ₐq̇_b with (a, b) =
        :data:`models.derivation.symbols.C_PAIRS` [k]), ``G``, ``omega_4``, ``v_E``
        (component i on x₀, y₀, z₀).
    i, j : int
        The row and the column (0-based).

    Returns
    -------
    Label
        The course's name, 1-based, plain and LaTeX.
    """
    if matrix == "A04":
        return Label(
            f"{LABELS['A04'].text} ({i + 1}, {j + 1})",
            rf"\left({LABELS['A04'].latex}\right)_{{{i + 1}{j + 1}}}",
        )
    if matrix in ("omega_4", "v_E") or matrix.startswith("V_G"):
        vector = {"omega_4": OMEGA_4, "v_E": V_E}.get(matrix) or _centre_velocity(int(matrix[3:]))
        axis = _AXES[i]
        return Label(f"{vector.text} · {axis}₀", rf"{vector.latex} \cdot \vec{{{axis}}}_{{0}}")
    if matrix in ("A1", "A2", "A3", "A4", "A02", "A03", "A04_at_q0", "J_R0", "J_R2"):
        whole = LABELS[matrix]
        return Label(
            f"{whole.text} ({i + 1}, {j + 1})",
            rf"\left({whole.latex}\right)_{{{i + 1}{j + 1}}}",
        )
    if matrix in ("H", "B"):
        return Label(f"{matrix}{sub(i + 1)}{sub(j + 1)}", f"{matrix}_{{{i + 1}{j + 1}}}")
    if matrix == "C":
        a, b = C_PAIRS[j]
        return Label(f"C{sub(i + 1)},{sub(a)}{sub(b)}", f"C_{{{i + 1},{a}{b}}}")
    if matrix == "G":
        return Label(f"G{sub(i + 1)}", f"G_{{{i + 1}}}")
    raise KeyError(f"no entry labels for {matrix!r}")
