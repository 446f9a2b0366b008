"""The exercise's text as panel HTML: parts, statements, printed answers with verdicts.

Text comes from ``content/`` through :mod:`app.html.exercise_text`; maths in it is
typeset by :func:`app.html.typeset.rich_text`. Presentation only.
"""

from __future__ import annotations

from functools import lru_cache
from typing import Any

from app.html.exercise_text import Question, load_erratum, load_exercise, load_remarks
from app.html.figure import arm_figure_svg
from app.html.render import BOX, comparison_html, derived_html, esc
from app.html.style import MUTED, REMARK_MARGIN
from app.html.typeset import rich_text
from app.i18n import table

_WORDS = "text"  # interface strings: content/ui.toml, keys text_*
#: A heading below a question's (level 4) for a screen reader, drawn as the panel's text.
_H5 = 'role="heading" aria-level="5"'


def words(lang: str) -> dict[str, str]:
    """Return the panels' words in ``lang``."""
    return table(_WORDS, lang)


def _p(text: str) -> str:
    return f'<p style="margin:4px 0">{rich_text(text)}</p>'


@lru_cache(maxsize=2)
def question_texts(lang: str) -> dict[str, str]:
    """Return the HTML of each question's statement in ``lang``, by question id.

    Each part's heading comes before its first question.
    """
    exercise = load_exercise(lang)
    w = words(lang)
    out: dict[str, str] = {}
    seen_parts: set[int] = set()
    for q in exercise.questions:
        html = ""
        if q.part not in seen_parts:
            seen_parts.add(q.part)
            part = exercise.part(q.part)
            html += f'<h3 style="margin:8px 0 4px 0">{part.number}. {esc(part.title)}</h3>'
            html += "".join(_p(x) for x in part.intro)
            if q.part == 1:  # the figure the exercise refers to ("présenté ci-dessous")
                html += arm_figure_svg(lang)
            if part.data:
                html += (
                    "<ul style='margin:2px 0 6px 18px;padding:0'>"
                    + "".join(f"<li>{rich_text(x)}</li>" for x in part.data)
                    + "</ul>"
                )
        unit = w["point"] if q.points == 1 else w["points"]
        html += (
            f'<div role="heading" aria-level="4" style="font-weight:600;margin-top:10px" '
            f'data-testid="question-{q.id}">'
            f'{w["question"]} {q.id[0]}({q.id[1]}) <span style="font-weight:400;'
            f'color:{MUTED}">({q.points} {unit})</span></div>'
        )
        html += "".join(_p(x) for x in q.statement_paragraphs)
        out[q.id] = f'<div style="padding-right:14px">{html}</div>'
    return out


def statement_after_html(qid: str, lang: str) -> str:
    """Return the rest of ``qid``'s statement, which the exam prints inside the answer.

    It comes after the answer's first results; "" when the statement is all before it.
    """
    q = load_exercise(lang).question(qid)
    return "".join(_p(x) for x in q.statement_after_paragraphs)


def _dh_table_html(q: Question) -> str:
    table = q.dh_table
    assert table is not None
    head = "".join(f"<th style='padding:2px 8px'>{rich_text(c.label)}</th>" for c in table.columns)
    rows = ""
    for row in table.rows:
        rows += (
            "<tr>"
            + "".join(
                f"<td style='padding:2px 8px;text-align:center'>{rich_text(row.cell(c.key))}</td>"
                for c in table.columns
            )
            + "</tr>"
        )
    return (
        f'<table data-testid="dh-table" style="border-collapse:collapse;margin:4px 0">'
        f"<tr>{head}</tr>{rows}</table>"
    )


def _nb_html(q: Question) -> str:
    nb = q.nb
    assert nb is not None
    items = ""
    for point in nb.points:
        sub = ""
        if point.sub:
            sub = "<ul>" + "".join(f"<li>{rich_text(s)}</li>" for s in point.sub) + "</ul>"
        items += f"<li>{rich_text(point.text)}{sub}</li>"
    return (
        f"<div>{rich_text(nb.intro)}<ul style='margin:2px 0 2px 18px;padding:0'>{items}</ul></div>"
    )


def _explanation(answer_id: str, lang: str) -> str | None:
    try:
        return rich_text(load_erratum(answer_id).text(lang))
    except KeyError:
        return None


def answer_html(qid: str, lang: str, values: dict[str, Any]) -> str:
    """Lay out the printed answer of ``qid`` as printed.

    Parameters
    ----------
    qid : str
        The question.
    lang : str
        The language.
    values : dict
        The comparisons and the derived formulas (:func:`app.values.panels.exercise_comparisons`,
        :func:`app.values.panels.symbolic_formulas`).

    Returns
    -------
    str
        Each result with its verdict, then the app's derivation and the remarks on ``qid``.
    """
    q = load_exercise(lang).question(qid)
    w = words(lang)
    entries = {e["id"]: e for e in values["exercise"]}
    paragraphs = list(q.paragraphs)
    blocks = [f'<div {_H5} style="font-weight:600;margin-top:6px">{esc(w["answer"])}</div>']
    shown: set[str] = set()
    for item in q.layout:
        if item == "text":
            if paragraphs:
                blocks.append(_p(paragraphs.pop(0)))
        elif item == "statement":
            blocks.append(statement_after_html(qid, lang))
            blocks.append(f'<div style="font-weight:600;margin-top:6px">{esc(w["answer"])}</div>')
        elif item == "dh_table":
            blocks.append(_dh_table_html(q))
        elif item == "nb":
            blocks.append(_nb_html(q))
        elif item == "details" and q.details is not None:
            blocks.append(
                f'<div style="{BOX}"><i>{esc(q.details.heading)}</i>{_p(q.details.text)}</div>'
            )
        elif item in entries:
            shown.add(item)
            blocks.append(comparison_html(entries[item], lang, _explanation(item, lang)))
    blocks += [_p(x) for x in paragraphs]
    others = [a for a in q.answers if a not in shown and a in entries]
    if others:
        blocks.append(f'<div {_H5} style="font-weight:600;margin-top:6px">{esc(w["other"])}</div>')
        blocks += [comparison_html(entries[a], lang, _explanation(a, lang)) for a in others]
    derived = derived_html(qid, values, lang)
    if derived:
        blocks.append(
            f'<div {_H5} style="font-weight:600;margin-top:8px">{esc(w["derivation"])}</div>'
            f"{derived}"
        )
    for remark in load_remarks():
        if remark.question == qid:
            blocks.append(
                f'<div style="{BOX};border-left:4px solid {REMARK_MARGIN};font-size:0.9em">'
                f"<b>{esc(w['remark'])}.</b> {rich_text(remark.text(lang))}</div>"
            )
    return '<div style="padding-right:14px">' + "".join(blocks) + "</div>"
