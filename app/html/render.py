"""HTML of the panels, from the panel values (presentation only: no algebra, no numbers
computed). Every piece of text is escaped; MathML comes from :mod:`app.html.typeset`."""

from __future__ import annotations

import html
import json
from typing import Any

from app.html.style import (
    BAD,
    BAR_TRACK,
    BOX_BACKGROUND,
    BOX_BORDER,
    GOOD,
    MUTED,
    STOP_COLOUR,
    TAU_COLOUR,
    TERM_COLOURS,
    WARNING,
    ZERO_LINE,
)
from app.i18n import t
from app.values.address import TABS
from app.values.units import TAU_UNITS
from models.derivation.labels import LABELS
from models.numeric.evaluate import TAU_TERMS

BOX = (
    "margin:6px 0;padding:6px 8px;border-radius:6px;"
    f"background:{BOX_BACKGROUND};border:1px solid {BOX_BORDER};overflow-x:auto"
)
#: A formula's box scrolls sideways only: the ink of some glyphs passes its bottom by a few
#: pixels, which would make it a (useless) vertical scrolling area too.
MATH = "overflow-x:auto;overflow-y:hidden;font-size:0.92em;margin:3px 0"


def esc(value: object) -> str:
    """Escape ``value``'s text for HTML, quotes included."""
    return html.escape(str(value), quote=True)


def math_block(mathml: str, testid: str | None = None, name: str | None = None) -> str:
    """Put a displayed formula in a box that scrolls sideways.

    Parameters
    ----------
    mathml : str
        The formula.
    testid : str or None
        Its ``data-testid``.
    name : str or None
        What a screen reader says of the box ("⁰A₄ at the current pose"); the page makes
        it focusable when it scrolls (``app/static/a11y.js``).

    Returns
    -------
    str
        The box.
    """
    attr = f' data-testid="{esc(testid)}"' if testid else ""
    if name:
        attr += f' role="group" aria-label="{esc(name)}"'
    return f'<div style="{MATH}"{attr}>{mathml}</div>'


#: The units in the labels of the controls, and the words a screen reader says for each
#: (content/ui.toml, keys a11y_unit_*).
UNIT_WORDS: dict[str, str] = {
    "°": "deg",
    "mm": "mm",
    "°/s": "deg_s",
    "mm/s": "mm_s",
    "°/s²": "deg_s2",
    "mm/s²": "mm_s2",
    "m/s²": "m_s2",
    "kg": "kg",
    "kg·m²": "kg_m2",
    "s": "s",
    "Hz": "hz",
    "N": "n",
    "N·m": "n_m",
}
_A11Y_WORDS = ("formula", "scene", "settings", "close")


def title_html(lang: str) -> str:
    """Return the page's level-1 heading, "SCARA Lab — Adept Cobra i600".

    It carries the words the page script says in ``lang`` (``data-scara-a11y``: JSON,
    escaped as an attribute).
    """
    words: dict[str, Any] = {key: t(f"a11y_{key}", lang) for key in _A11Y_WORDS}
    words["lang"] = lang
    words["title"] = t("a11y_title", lang)
    words["units"] = {unit: t(f"a11y_unit_{key}", lang) for unit, key in UNIT_WORDS.items()}
    words["axes"] = ["x", "y", "z"]
    words["parts"] = {t(f"part_{part}", lang): part for part in TABS}
    words["singularity"] = {
        level: t(f"a11y_singularity_{level}", lang) for level in ("ok", "near", "singular")
    }
    brand, _, robot = t("a11y_title", lang).partition(" — ")
    return (
        f'<h1 data-testid="app-title" data-scara-a11y="{esc(json.dumps(words))}" '
        'style="font-size:1em;font-weight:400;margin:0">'
        f"<b>{esc(brand)}</b> — {esc(robot)}</h1>"
    )


#: A row of small live blocks (2T₁…2T, the terms of τ): a grid of equal columns, whose
#: number depends on the panel's width only, so that the digits of a pose never change
#: how the row wraps (a flex row would: its items are as wide as their numbers).
ROW = "display:grid;grid-template-columns:repeat(auto-fill,minmax({}em,1fr));gap:4px 14px"


def number_row(blocks: list[str], column_em: float) -> str:
    """Lay ``blocks`` out in a row of columns at least ``column_em`` wide.

    Parameters
    ----------
    blocks : list of str
        The blocks.
    column_em : float
        The width of a block with its widest numbers (em).

    Returns
    -------
    str
        A grid that wraps as the panel's width requires.
    """
    return f'<div style="{ROW.format(column_em)}">' + "".join(blocks) + "</div>"


def heading(text: str) -> str:
    """Return a level-5 heading of ``text`` (escaped), for the panels."""
    return (
        f'<div role="heading" aria-level="5" style="font-weight:600;margin:8px 0 2px 0">'
        f"{esc(text)}</div>"
    )


def status_html(values: dict[str, Any], address: str = "", session: str = "") -> str:
    """Write the readout of the pose (degrees, millimetres) and the status messages.

    Parameters
    ----------
    values : dict
        The tab's panel values.
    address : str
        The page's address for this state (:func:`app.values.address.write`).
    session : str
        The tab's session, for the page's address script.

    Returns
    -------
    str
        The readout, with ``address`` and ``session`` in data attributes.
    """
    r = values["readout"]
    status = values["status"]
    colour = {"ok": GOOD, "near": WARNING, "singular": BAD}[status["singularity_level"]]
    rows = (
        f'<div data-testid="readout-q" data-scara-url="{esc(address)}" '
        f'data-scara-session="{esc(session)}">θ1 = {esc(r["theta1"])} · θ2 = {esc(r["theta2"])} · '
        f"d3 = {esc(r['d3'])} · θ4 = {esc(r['theta4'])}</div>"
        f'<div data-testid="readout-E">E: {esc(r["E"])} · φ = {esc(r["phi"])}</div>'
        f'<div data-testid="singularity" data-level="{esc(status["singularity_level"])}" '
        f'style="color:{colour};font-weight:600">|sin θ2| = '
        f"{status['singularity_index']:.4f}</div>"
    )
    for m in status["messages"]:
        c = BAD if m["level"] == "error" else WARNING
        rows += f'<div data-testid="status-message" style="color:{c}">{esc(m["text"])}</div>'
    return f'<div style="{BOX};font-size:0.85em">{rows}</div>'


def bars_html(values: dict[str, Any]) -> str:
    """Draw τ_i and its four terms as horizontal bars (signed), with the numbers.

    Parameters
    ----------
    values : dict
        The panel values; with ``numbers["tau_stop"]`` (the stops' reaction λ of a
        simulation), a fifth bar "stop −λ", so that the bars add up to τ also where a joint
        rests on its stop.

    Returns
    -------
    str
        A box of four rows, one per joint.
    """
    terms = dict(values["numbers"]["tau_terms"])
    tau = values["numbers"]["tau"]
    names: tuple[str, ...] = tuple(TAU_TERMS)
    colours = dict(TERM_COLOURS)
    if values["numbers"].get("tau_stop") is not None:
        terms["stop"] = [-x for x in values["numbers"]["tau_stop"]]
        colours["stop"] = STOP_COLOUR
        names = (*names, "stop")
    scale = max([abs(x) for n in names for x in terms[n]] + [abs(x) for x in tau] + [1e-9])
    units = TAU_UNITS
    rows = []
    for i in range(4):
        cells = []
        for n in (*names, "tau"):
            value = tau[i] if n == "tau" else terms[n][i]
            width = 50 * abs(value) / scale
            left = 50 if value >= 0 else 50 - width
            colour = TAU_COLOUR if n == "tau" else colours[n]
            label = f"τ{i + 1}" if n == "tau" else t(f"term_{n}", values["lang"])
            value = 0.0 if abs(value) < 5e-4 else value
            cells.append(
                f'<div data-term="{n}" data-value="{value:.6g}" '
                f'style="display:flex;align-items:center;height:13px;font-size:0.75em">'
                f'<span style="width:78px">{esc(label)}</span>'
                f'<span style="position:relative;flex:1;height:9px;background:{BAR_TRACK}">'
                f'<span style="position:absolute;left:50%;top:-2px;height:13px;width:1px;'
                f'background:{ZERO_LINE}"></span>'
                f'<span style="position:absolute;left:{left:.2f}%;width:{width:.2f}%;height:9px;'
                f'background:{colour}"></span></span>'
                f'<span style="width:92px;text-align:right">{value:+.3f} {units[i]}</span></div>'
            )
        rows.append(
            f'<div style="margin:4px 0" data-testid="tau-bars-{i + 1}">' + "".join(cells) + "</div>"
        )
    return f'<div style="{BOX}">' + "".join(rows) + "</div>"


#: The derived formulas shown with each question, by key of ``values["formulas"]``.
DERIVED: dict[str, tuple[str, ...]] = {
    "1a": (),
    "1b": ("A", "A0"),
    "2a": ("omega_4", "v_E"),
    "2b": ("J_R0",),
    "2c": ("J_R2", "det_J_R2", "det_J_R0", "singular_theta2"),
    "3a": ("twice_T_bodies", "twice_T", "H"),
    "3b": ("V", "G"),
    "3c": ("tau_course_form", "B", "C", "tau"),
}


#: The label of each derived formula (the k-th of a list), for a screen reader.
_DERIVED_LABELS: dict[str, str] = {
    "A": "A{k}",
    "A0": "A0{k}",
    "twice_T_bodies": "2T{k}",
    "twice_T": "2T",
    "tau": "tau{k}",
}


def _derived_label(key: str, k: int) -> str:
    if key == "tau_course_form":
        return "τ = H q̈ + B [q̇²] + C [q̇ᵢq̇ⱼ] + G"
    return LABELS[_DERIVED_LABELS.get(key, key).format(k=k + 1)].text


def derived_html(question: str, values: dict[str, Any], lang: str) -> str:
    """Return the app's own derivation for one question (sympy, typeset), each formula named."""
    formulas = values["formulas"]
    derived = t("derived", lang)
    blocks = []
    for key in DERIVED[question]:
        item = formulas[key]
        items = item if isinstance(item, list) else [item]
        for k, f in enumerate(items):
            name = f"{_derived_label(key, k)}, {derived}"
            blocks.append(math_block(f["mathml"], f"derived-{key}-{k}", name))
    return "".join(blocks)


def comparison_html(entry: dict[str, Any], lang: str, explanation: str | None) -> str:
    """Set one printed answer beside the derived result, with the verdict.

    Parameters
    ----------
    entry : dict
        The comparison (:func:`app.values.panels.exercise_comparisons`).
    lang : str
        The language of the verdict.
    explanation : str or None
        The erratum's explanation, when the printed answer is wrong.

    Returns
    -------
    str
        The comparison.
    """
    testid = f"verdict-{entry['id']}"
    label = entry["label"]
    if entry["matches"]:
        verdict = (
            f'<span data-testid="{esc(testid)}" data-verdict="match" '
            f'style="color:{GOOD};font-weight:600">{esc(t("match", lang))}</span>'
        )
        body = math_block(entry["printed"]["mathml"], name=f"{label}, {t('printed', lang)}")
    else:
        verdict = (
            f'<span data-testid="{esc(testid)}" data-verdict="erratum" '
            f'style="color:{BAD};font-weight:600">{esc(t("erratum", lang))}</span>'
        )
        body = (
            f'<div style="font-size:0.8em;color:{MUTED}">{esc(t("printed", lang))}</div>'
            + math_block(entry["printed"]["mathml"], name=f"{label}, {t('printed', lang)}")
            + f'<div style="font-size:0.8em;color:{MUTED}">{esc(t("derived", lang))}</div>'
            + math_block(entry["derived"]["mathml"], name=f"{label}, {t('derived', lang)}")
        )
        if entry["difference"]:
            body += (
                f'<div style="font-size:0.8em;color:{MUTED}">{esc(t("difference", lang))}'
                "</div>"
                + math_block(
                    entry["difference"]["mathml"], name=f"{label}, {t('difference', lang)}"
                )
            )
        if explanation:
            body += f'<div style="font-size:0.85em;margin-top:4px">{explanation}</div>'
    border = GOOD if entry["matches"] else BAD
    return (
        f'<div style="{BOX};border-left:4px solid {border}">'
        f'<div style="font-size:0.85em">{esc(entry["label"])} — {verdict}</div>{body}</div>'
    )


def legend_html(lang: str) -> str:
    """Return the scene's legend in ``lang``.

    The arrows V_E and ω, the manipulability ellipse, the workspace's colours and the
    statics force, in the colours of :mod:`app.html.style`.
    """
    from app.html.style import ELLIPSE_RGB, FORCE_RGB, OMEGA_RGB, VELOCITY_RGB, WORKSPACE_RGB

    def bar(rgb: tuple[int, int, int]) -> str:
        return (
            '<span style="display:inline-block;width:18px;height:5px;margin-right:6px;'
            f'vertical-align:middle;border-radius:2px;background:rgb{rgb}"></span>'
        )

    ring = (
        '<span style="display:inline-block;width:14px;height:8px;margin:0 8px 0 2px;'
        f'vertical-align:middle;border-radius:50%;border:2px solid rgb{ELLIPSE_RGB}"></span>'
    )
    ramp = ",".join(f"rgb{c}" for c in WORKSPACE_RGB)
    gradient = (
        '<span style="display:inline-block;width:18px;height:8px;margin-right:6px;'
        f'vertical-align:middle;background:linear-gradient(90deg,{ramp})"></span>'
    )
    rows = [
        (bar(VELOCITY_RGB), t("legend_velocity", lang)),
        (bar(OMEGA_RGB), t("legend_omega", lang)),
        (ring, t("legend_ellipse", lang)),
        (gradient, t("legend_workspace", lang)),
        (bar(FORCE_RGB), t("legend_force", lang)),
    ]
    body = "".join(f'<div style="margin:2px 0">{mark}{esc(text)}</div>' for mark, text in rows)
    return f'<div data-testid="scene-legend" style="font-size:0.8em">{body}</div>'
