"""The live numbers of each question, at the tab's pose, typeset in named blocks.

Each question's blocks are built by a small function of its own (:data:`_LIVE_BLOCKS`);
each block is named for a screen reader ("A04 at the current pose").
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from typing import Any

from app.html.render import BOX, bars_html, esc, math_block, number_row
from app.i18n import t
from models.derivation.labels import LABELS

__all__ = ["live_html"]


def _live_name(label: str, lang: str) -> str:
    return f"{label} {t('a11y_at_pose', lang)}"


@dataclass(frozen=True)
class _Live:
    """The live values of a tab, and how one of them is typeset in a named block."""

    values: dict[str, Any]

    @property
    def lang(self) -> str:
        return str(self.values["lang"])

    def block(self, key: str, testid: str, label: str | None = None, k: int | None = None) -> str:
        """The live value ``key`` (its ``k``-th for a list), named ``label`` (by default the
        result's label) for a screen reader."""
        mathml = self.values["live"][key] if k is None else self.values["live"][key][k]
        name = LABELS[key].text if label is None else label
        return math_block(mathml, testid, _live_name(name, self.lang))

    def each(self, key: str, testid: str, label: str) -> list[str]:
        """A block for each of the list ``key``, named ``label`` with 1-based k."""
        return [
            self.block(key, testid.format(k=i + 1), LABELS[label.format(k=i + 1)].text, i)
            for i in range(len(self.values["live"][key]))
        ]


def _live_1a(v: _Live) -> list[str]:
    return [
        v.block("A", "live-1a-A3", LABELS["A3"].text, 2),
        v.block("A", "live-1a-A4", LABELS["A4"].text, 3),
        v.block("A04", "live-1a-A04"),
    ]


def _live_1b(v: _Live) -> list[str]:
    return [v.block("A04", "live-A04"), *v.each("A", "live-A{k}", "A{k}")]


def _live_2a(v: _Live) -> list[str]:
    return [v.block("omega_4", "live-omega"), v.block("v_E", "live-vE")]


def _live_2b(v: _Live) -> list[str]:
    caption = esc(t("statics_radial", v.lang))
    return [
        v.block("J_R0", "live-J_R0"),
        f'<div style="font-size:0.85em;margin-top:4px">{caption}</div>'
        + v.block("tau_radial", "live-tau-radial", "⁰Jᵀ F_ρ"),
    ]


def _live_2c(v: _Live) -> list[str]:
    return [
        v.block("J_R2", "live-J_R2"),
        v.block("det_J_R2", "live-det_J_R2"),
        v.block("det_J_R0", "live-det_J_R0"),
    ]


def _live_3a(v: _Live) -> list[str]:
    row = [*v.each("T_bodies", "live-2T{k}", "2T{k}"), v.block("T", "live-2T", LABELS["2T"].text)]
    return [number_row(row, column_em=7.0), v.block("H", "live-H")]


def _live_3b(v: _Live) -> list[str]:
    return [v.block("V", "live-V"), v.block("G", "live-G")]


def _live_3c(v: _Live) -> list[str]:
    terms = [
        math_block(m, f"live-tau-{k}", _live_name(f"τ, {t(f'term_{k}', v.lang)}", v.lang))
        for k, m in v.values["live"]["tau_terms"].items()
    ]
    return [
        v.block("B", "live-B"),
        v.block("C", "live-C"),
        v.block("tau", "live-tau"),
        number_row(terms, column_em=8.5),
        bars_html(v.values),
    ]


#: The live numbers each question shows.
_LIVE_BLOCKS: dict[str, Callable[[_Live], list[str]]] = {
    "1a": _live_1a,
    "1b": _live_1b,
    "2a": _live_2a,
    "2b": _live_2b,
    "2c": _live_2c,
    "3a": _live_3a,
    "3b": _live_3b,
    "3c": _live_3c,
}


def live_html(question: str, values: dict[str, Any]) -> str:
    """Typeset the live numbers of one question.

    Parameters
    ----------
    question : str
        A question id (:data:`models.answers.questions.QUESTION_IDS`).
    values : dict
        The tab's values: ``lang``, ``live`` (MathML by result) and the torques' bars.

    Returns
    -------
    str
        The question's blocks in a box, each named for a screen reader ("" for none).
    """
    build = _LIVE_BLOCKS.get(question)
    if build is None:
        return ""
    blocks = build(_Live(values))
    return f'<div style="{BOX}" data-testid="live-{esc(question)}">' + "".join(blocks) + "</div>"
