"""Panel values: one pure function from a student's state to everything a panel shows.

The GUI, the JSON API and the CLI all call :func:`panel_values` (or
:func:`numbers`, its numeric part); nothing else computes a panel value. No
algebra here: numbers come from :func:`models.evaluate`, formulas from
:func:`models.derive`, the printed-vs-derived verdicts from
:mod:`models.answers.printed_answers`; this module only selects, formats and typesets.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Iterator, Mapping
from functools import lru_cache
from typing import Any

import numpy as np
import sympy as sp

from app.html import typeset
from app.i18n import t
from app.values.cache import cached
from app.values.state import THETA3_CHOICES, StudentState
from app.values.units import joint_text
from models import derive, evaluate
from models.answers.printed_answers import compare_all, display_form
from models.derivation.derive import Derivation
from models.derivation.labels import LABELS
from models.derivation.robot import JOINTS, PARAMETERS
from models.derivation.symbols import C_PAIRS
from models.errors import FieldError
from models.numeric.evaluate import UNITS_OF_FIELDS, Evaluation
from models.simulation.scenarios import statics

#: |sin θ2| below which the GUI warns that the arm is close to its singularity.
NEAR_SINGULAR_INDEX = 0.10

#: How the course writes each part of τ = H q̈ + B [q̇_j²] + C [q̇_i q̇_j] + G.
TERM_SYMBOLS: dict[str, str] = {
    "inertial": r"H\,\ddot{q}",
    "centrifugal": r"B\,[\dot{q}_j^2]",
    "coriolis": r"C\,[\dot{q}_i\dot{q}_j]",
    "gravity": "G",
}

#: Units of every numeric field (SI).
UNITS: dict[str, str] = {
    **UNITS_OF_FIELDS,
    "tau_terms": "N·m (revolute joints), N (d3)",
    "singular": "bool",
    "outside_limits": "joint names",
    "over_speed_limits": "joint names",
}

#: The left-hand side written before each derived result shown beside a printed one (the
#: one table of labels, :mod:`models.derivation.labels`).
DERIVED_LHS: dict[str, str] = {
    name: LABELS[name].latex
    for name in (
        *("A1", "A2", "A3", "A4", "A02", "A03", "A04", "A04_at_q0", "omega_4", "v_E"),
        *("J_vector", "J_vector_shape", "J_R2", "det_J_R2", "singular_theta2"),
        *("2T1", "2T2", "2T3", "2T4", "2T", "H", "V", "G"),
        *("tau1", "tau2", "tau3", "tau4", "B12", "B21", "C1_12"),
    )
}

#: The left-hand side of every result, in LaTeX (the live numbers are labelled with these).
_LHS: dict[str, str] = {name: label.latex for name, label in LABELS.items()}
_LHS_A = tuple(LABELS[f"A{i}"].latex for i in range(1, 5))
_LHS_A0 = tuple(LABELS[f"A0{i}"].latex for i in range(1, 5))


def _theta3_value(choice: str) -> sp.Expr:
    if choice not in THETA3_CHOICES:
        raise FieldError(
            "theta3", f"theta3: expected one of {', '.join(THETA3_CHOICES)}, got {choice!r}"
        )
    return sp.S.Zero if choice == "0" else sp.pi / 2


def _jsonable(value: Any) -> Any:
    if isinstance(value, np.ndarray):
        return value.tolist()
    if isinstance(value, dict):
        return {k: _jsonable(v) for k, v in value.items()}
    if isinstance(value, np.bool_):
        return bool(value)
    if isinstance(value, np.floating):
        return float(value)
    return value


def numbers_of(result: Evaluation) -> dict[str, Any]:
    """The fields of :func:`models.evaluate`, unchanged, as JSON-ready lists, plus units."""
    out = {name: _jsonable(result[name]) for name in result}
    out["units"] = UNITS
    out["C_pairs"] = [list(p) for p in C_PAIRS]
    return out


def numbers(state: StudentState) -> dict[str, Any]:
    """The numeric panel values (what ``POST /api/panels`` returns)."""
    return numbers_of(evaluate(state.q, state.qd, state.qdd, state.overrides()))


@lru_cache(maxsize=2)
def symbolic_formulas(theta3: str = "0") -> dict[str, Any]:
    """Every derived formula, typeset (LaTeX and MathML), for one θ3 choice (disk-cached)."""
    value = _theta3_value(theta3)
    return cached(
        f"formulas-theta3-{'0' if value == 0 else 'half-pi'}",
        lambda: typeset_formulas(theta3),
        valid=_typeset_dict,
    )


def _typeset_dict(value: object) -> bool:
    """The shape of :func:`typeset_formulas`: a dict of formulas or lists of formulas."""

    def formula(f: object) -> bool:
        return (
            isinstance(f, dict)
            and isinstance(f.get("latex"), str)
            and isinstance(f.get("mathml"), str)
        )

    return (
        isinstance(value, dict)
        and "tau" in value
        and all(
            formula(v) or (isinstance(v, list) and bool(v) and all(formula(x) for x in v))
            for v in value.values()
        )
    )


def _comparisons(value: object) -> bool:
    """The shape of :func:`typeset_comparisons`: a non-empty list of comparisons."""
    return (
        isinstance(value, list)
        and bool(value)
        and all(isinstance(c, dict) and {"id", "question", "matches"} <= set(c) for c in value)
    )


def typeset_formulas(theta3: str = "0") -> dict[str, Any]:
    """Every derived formula, typeset afresh (LaTeX and MathML), for one θ3 choice."""
    d: Derivation = derive(_theta3_value(theta3))
    f = typeset.formula

    def labelled(*names: str) -> dict[str, Any]:
        # The fields of the derivation whose label (LABELS) has the field's name.
        return {name: f(getattr(d, name), LABELS[name].latex) for name in names}

    course_form = r"\tau = H\,\ddot{q} + B\,[\dot{q}_j^2] + C\,[\dot{q}_i\dot{q}_j] + G"
    return {
        "A": [f(a, lhs) for a, lhs in zip(d.A, _LHS_A, strict=True)],
        "A0": [f(a, lhs) for a, lhs in zip(d.A0, _LHS_A0, strict=True)],
        "A04": f(d.A04, _LHS_A0[3]),
        **labelled("omega_4", "v_E", "J_R0", "J_R2", "det_J_R0", "det_J_R2"),
        "singular_theta2": f(d.singular_theta2, LABELS["singular_theta2"].latex, relation=r"\in"),
        "twice_T_bodies": [
            f(e, LABELS[f"2T{i + 1}"].latex) for i, e in enumerate(d.twice_T_bodies)
        ],
        "twice_T": f(d.twice_T, LABELS["2T"].latex),
        **labelled("H", "V", "G", "B", "C"),
        "tau": [f(e, LABELS[f"tau{i + 1}"].latex) for i, e in enumerate(d.tau)],
        "tau_course_form": {"latex": course_form, "mathml": typeset.mathml(course_form)},
    }


@lru_cache(maxsize=1)
def exercise_comparisons() -> list[dict[str, Any]]:
    """Each printed answer next to the derived result, with the verdict (disk-cached)."""
    return cached("exercise", typeset_comparisons, valid=_comparisons)


def typeset_comparisons() -> list[dict[str, Any]]:
    """Each printed answer next to the derived result, with the verdict, typeset afresh."""
    out = []
    d = derive()
    for c in compare_all():
        a = c.answer
        derived = display_form(d, a.quantity)
        derived_tex = (
            r"\left(" + ", ".join(str(x) for x in derived) + r"\right)"
            if isinstance(derived, tuple)
            else typeset.latex(derived)
        )
        lhs = DERIVED_LHS.get(a.quantity)
        if lhs:
            relation = r"\in" if a.kind == "zeros" else "="
            derived_tex = f"{lhs} {relation} {derived_tex}"
        entry: dict[str, Any] = {
            "id": a.id,
            "question": a.question,
            "quantity": a.quantity,
            "label": a.label,
            "kind": a.kind,
            "printed": {"latex": a.latex, "mathml": typeset.mathml(a.latex)},
            "derived": {"latex": derived_tex, "mathml": typeset.mathml(derived_tex)},
            "matches": c.matches,
            "difference": None,
            "mismatched_entries": [list(e) for e in c.mismatched_entries],
        }
        if not c.matches and c.difference is not None:
            tex = typeset.latex(c.difference)
            entry["difference"] = {"latex": tex, "mathml": typeset.mathml(tex)}
        out.append(entry)
    return out


def _status(result: Evaluation, lang: str) -> dict[str, Any]:
    index = float(result["singularity_index"])
    if result["singular"]:
        level = "singular"
    elif index < NEAR_SINGULAR_INDEX:
        level = "near"
    else:
        level = "ok"
    messages = []
    if level == "singular":
        messages.append({"level": "error", "text": t("singular", lang)})
    elif level == "near":
        messages.append(
            {"level": "warning", "text": t("near_singular", lang, index=f"{index:.3f}")}
        )
    if result["outside_limits"]:
        joints = ", ".join(result["outside_limits"])
        messages.append({"level": "warning", "text": t("outside_limits", lang, joints=joints)})
    if result["over_speed_limits"]:
        joints = ", ".join(result["over_speed_limits"])
        messages.append({"level": "warning", "text": t("over_speed", lang, joints=joints)})
    return {
        "singular": bool(result["singular"]),
        "singularity_index": index,
        "singularity_level": level,
        "outside_limits": list(result["outside_limits"]),
        "over_speed_limits": list(result["over_speed_limits"]),
        "messages": messages,
    }


def _readout(result: Evaluation, q: tuple[float, ...]) -> dict[str, str]:
    """Values a person reads: degrees and millimetres, labelled."""
    a04 = result["A04"]

    def one(x: float) -> str:
        """One decimal, and never "−0.0" (adding 0.0 turns −0.0 into 0.0)."""
        return f"{round(float(x), 1) + 0.0:.1f}"

    out = {}
    for i, (joint, value) in enumerate(zip(JOINTS, q, strict=True)):
        out[joint.name] = joint_text(i, value)
    out["E"] = (
        f"x = {one(a04[0, 3] * 1000)} mm, y = {one(a04[1, 3] * 1000)} mm, "
        f"z = {one(a04[2, 3] * 1000)} mm"
    )
    out["phi"] = f"{round(math.degrees(math.atan2(a04[1, 0], a04[0, 0])), 1) + 0.0:.1f}°"
    return out


class LiveMathML(Mapping[str, Any]):
    """The live numbers of each panel, typeset when first read (then kept).

    A slider move writes only the open part's blocks (5 of 27 for part 1), so typesetting
    all of them at each pose was mostly wasted. Reading a key gives the same MathML as
    typesetting it at once; the keys and their order are fixed. A pickled copy is a plain
    dict of every key.
    """

    def __init__(self, builders: dict[str, Callable[[], Any]]) -> None:
        self._builders = builders
        self._done: dict[str, Any] = {}

    def __getitem__(self, key: str) -> Any:
        try:
            return self._done[key]
        except KeyError:
            pass
        value = self._builders[key]()  # KeyError for an unknown key, as a dict
        # setdefault: two threads reading one key at once keep one (equal) value.
        return self._done.setdefault(key, value)

    def __iter__(self) -> Iterator[str]:
        return iter(self._builders)

    def __len__(self) -> int:
        return len(self._builders)

    def __repr__(self) -> str:
        return f"LiveMathML({list(self._builders)})"

    def __reduce__(self) -> tuple[Any, ...]:
        return (dict, (dict(self.items()),))


def _live_mathml(
    result: Evaluation, theta3: str, q: tuple[float, ...], params: dict[str, float] | None
) -> LiveMathML:
    """The live numbers of each panel, typeset when read (:class:`LiveMathML`)."""
    num = typeset.numeric
    terms = result["tau_terms"]

    def elementary() -> list[str]:
        matrices = result["A"] if theta3 == "0" else result["A_theta3_half_pi"]
        return [num(a, lhs) for a, lhs in zip(matrices, _LHS_A, strict=True)]

    def tau_radial() -> str:
        # Statics beside question 2's Jacobian: τ = ⁰Jᵀ F for a 1 N radial force at E (zero
        # at θ2 = 0, where E cannot move radially).
        radial = statics(q, params=params)["tau_radial"]
        return num(radial, r"{}^{0}J^{T}\,F_{\rho}")

    return LiveMathML(
        {
            "A04": lambda: num(result["A04"], _LHS_A0[3]),
            "A": elementary,
            "J_R0": lambda: num(result["J_R0"], _LHS["J_R0"]),
            "J_R2": lambda: num(result["J_R2"], _LHS["J_R2"]),
            "det_J_R0": lambda: num(result["det_J_R0"], _LHS["det_J_R0"], digits=5, unit="m²"),
            "det_J_R2": lambda: num(result["det_J_R2"], _LHS["det_J_R2"], digits=5, unit="m²"),
            "v_E": lambda: num(result["v_E"], _LHS["v_E"], unit="m/s"),
            "omega_4": lambda: num(result["omega_4"], _LHS["omega_4"], unit="rad/s"),
            "T_bodies": lambda: [
                num(2 * x, _LHS[f"2T{i + 1}"], digits=4, unit="J")
                for i, x in enumerate(result["T_bodies"])
            ],
            "T": lambda: num(2 * result["T"], _LHS["2T"], digits=4, unit="J"),
            "H": lambda: num(result["H"], _LHS["H"]),
            "V": lambda: num(result["V"], _LHS["V"], unit="J"),
            "G": lambda: num(result["G"], _LHS["G"]),
            "B": lambda: num(result["B"], _LHS["B"]),
            "C": lambda: num(result["C"], _LHS["C"]),
            "tau": lambda: num(result["tau"], _LHS["tau"]),
            "tau_terms": lambda: {name: num(v, TERM_SYMBOLS[name]) for name, v in terms.items()},
            "tau_radial": tau_radial,
        }
    )


def panel_values(state: StudentState) -> dict[str, Any]:
    """Everything the panels show for one student's state (see :func:`compute_panel_values`).

    Equal states share one cached result (an instructor's pose broadcast to a class
    is computed once); the result must not be modified.
    """
    return _cached_panel_values(state)


@lru_cache(maxsize=256)
def _cached_panel_values(state: StudentState) -> dict[str, Any]:
    return compute_panel_values(state)


def compute_panel_values(state: StudentState) -> dict[str, Any]:
    """Everything the panels show for one student's state, as plain data.

    Keys: ``numbers`` (the JSON API's fields), ``status`` (singularity, limits,
    localized messages), ``readout`` (degrees and millimetres), ``live`` (the
    numbers typeset as MathML when first read, :class:`LiveMathML`), ``formulas`` (the
    derivation typeset, for the state's θ3), ``exercise`` (printed vs derived, with
    verdicts), ``lang``, ``theta3``, ``illustrative`` (the notice and the parameter
    names it covers).

    Raises ValueError (naming the field) for a bad state.
    """
    t("match", state.lang)  # validates the language
    _theta3_value(state.theta3)
    params = state.overrides()
    result = evaluate(state.q, state.qd, state.qdd, params)
    live = _live_mathml(result, state.theta3, state.q, params)
    return {
        "numbers": numbers_of(result),
        "status": _status(result, state.lang),
        "readout": _readout(result, state.q),
        "live": live,
        "formulas": symbolic_formulas(state.theta3),
        "exercise": exercise_comparisons(),
        "lang": state.lang,
        "theta3": state.theta3,
        "illustrative": {
            "notice": t("illustrative", state.lang),
            "parameters": [p.name for p in PARAMETERS.values() if p.illustrative],
        },
    }
