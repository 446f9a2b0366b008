"""The corrected key ("corrigé") as one printable, self-contained HTML page.

``GET /key?lang=fr|en`` serves it and ``scara-lab key --lang fr > corrige.html`` writes it.
Every question 1(a)…3(c) with its points, its text as printed, the printed answer laid out
as printed with each result's verdict (printed, derived and printed − derived for each
erratum, with the explanation), the app's own derivation and the remarks: the very HTML of
the app's exercise panels (:mod:`app.html.texts`, :mod:`app.html.render`), from the same
sources (``content/``, :func:`app.values.panels.symbolic_formulas`,
:func:`app.values.panels.exercise_comparisons`), all maths MathML. Presentation only.

The page holds its styles and, when it is installed here, the Latin Modern Math font
(base64, about 1 MB; GUST Font License, which allows embedding), so it opens offline.
Its print stylesheet is for A4: no controls, a page break before each part, no formula,
table or result (verdict, printed and derived) split across two pages.
"""

from __future__ import annotations

import base64
import html
import os
from functools import lru_cache
from pathlib import Path

from app.html.exercise_text import load_errata, load_exercise
from app.html.style import FOCUS
from app.html.texts import answer_html, question_texts
from app.html.typeset import rich_text
from app.i18n import t
from app.values.panels import exercise_comparisons, symbolic_formulas
from models.answers import dh_texts
from models.answers.dh_table import printed_cells
from models.answers.questions import DH_TABLE_QUESTION

#: Where the Latin Modern Math font is looked for (``$SCARA_LAB_MATH_FONT`` first).
MATH_FONT_PATHS: tuple[str, ...] = (
    "/usr/share/texmf/fonts/opentype/public/lm-math/latinmodern-math.otf",
    "/usr/share/fonts/opentype/lm-math/latinmodern-math.otf",
    "/usr/local/share/fonts/latinmodern-math.otf",
)

_STYLE = """
:root { color-scheme: light; }
/* The same width and size on screen as on A4 paper (210 mm less 2 x 12 mm margins), so
   that the formulas fitted to the screen's width fit the paper's. */
body { font-family: "Latin Modern Roman", "CMU Serif", "Times New Roman", serif;
       width: 186mm; margin: 12px auto; padding: 0; color: #111; line-height: 1.35;
       font-size: 10.5pt; }
math { font-family: "SCARA Lab Math", "Latin Modern Math", "STIX Two Math", math; }
h1 { font-size: 1em; font-weight: 400; margin: 0.2em 0; }
h2.title { font-size: 1.6em; margin: 0.2em 0; }
[tabindex]:focus-visible { outline: 2px solid FOCUS; outline-offset: 2px; }
.subtitle { color: #444; margin: 0 0 0.6em 0; }
.toolbar { position: sticky; top: 0; background: #fff; padding: 6px 0;
           border-bottom: 1px solid #ddd; margin-bottom: 8px; }
.toolbar button { font: inherit; padding: 4px 14px; }
.errata li { margin: 2px 0; }
section.question { border-top: 1px solid #ccc; padding-top: 6px; margin-top: 14px; }
@page { size: A4; margin: 14mm 12mm; }
@media print {
  .toolbar { display: none; }
  body { margin: 0; }
  /* Each part on a new page; its questions follow one another (a page per question
     left most pages half empty, and a page of a few lines where a question spilled). */
  section.question { break-before: auto; }
  section.question.part { break-before: page; border-top: none; margin-top: 0; }
  /* The panels' boxes scroll sideways on screen; on paper everything is shown. */
  div { overflow: visible !important; }
  /* Never split: a formula, a table, a list item. A paragraph, a remark or a result may
     split between its lines or formulas, leaving 3 lines at least; a heading, a result's
     verdict and the label over each of its formulas stay with what follows them. */
  math, math[display="block"], [role="group"], table, li, h3 { break-inside: avoid; }
  p, div { orphans: 3; widows: 3; }
  h2, h3, [role="heading"], div[style*="font-weight:600"] { break-after: avoid; }
  div:has(> div > [data-verdict]) > div:not([role="group"]) { break-after: avoid; }
  math[display="block"] { font-size: 0.92em; }
}
"""


#: Shrinks a displayed formula wider than its box (MathML has no line breaking in
#: browsers), down to 45 % of the text size, on load and before printing.
_FIT_SCRIPT = """
function fitFormulas() {
  for (const m of document.querySelectorAll('math[display="block"]')) {
    m.style.fontSize = '';
    const inner = m.firstElementChild;
    if (!inner) continue;
    const room = m.parentElement.clientWidth - 2;
    let scale = 1;
    // Not quite proportional (some spacing does not scale): a few steps.
    for (let step = 0; step < 6 && scale > 0.45; step++) {
      const width = inner.getBoundingClientRect().width;
      if (width <= room || width === 0) break;
      scale = Math.max(0.45, scale * room / width * 0.99);
      m.style.fontSize = (100 * scale).toFixed(1) + '%';
    }
  }
}
// A formula still wider than its box scrolls sideways: the keyboard must reach it too.
function focusScrolling() {
  for (const box of document.querySelectorAll('div[style*="overflow-x:auto"]')) {
    if (box.scrollWidth > box.clientWidth) box.setAttribute('tabindex', '0');
    else box.removeAttribute('tabindex');
  }
}
window.addEventListener('load', () => { fitFormulas(); focusScrolling(); });
window.addEventListener('resize', focusScrolling);
window.addEventListener('beforeprint', fitFormulas);
"""


def math_font_path() -> Path | None:
    """The Latin Modern Math font file, if it is installed here."""
    candidates = [os.environ.get("SCARA_LAB_MATH_FONT", ""), *MATH_FONT_PATHS]
    for candidate in candidates:
        if candidate and Path(candidate).is_file():
            return Path(candidate)
    return None


@lru_cache(maxsize=1)
def _font_face() -> str:
    path = math_font_path()
    if path is None:
        return ""
    data = base64.b64encode(path.read_bytes()).decode("ascii")
    return (
        '@font-face { font-family: "SCARA Lab Math"; '
        f'src: url("data:font/otf;base64,{data}") format("opentype"); }}\n'
    )


def _errata_list(lang: str) -> str:
    labels = {e["id"]: e for e in exercise_comparisons()}
    items = []
    for erratum in load_errata():
        entry = labels[erratum.id]
        question = f"{entry['question'][0]}({entry['question'][1]})"
        items.append(
            f"<li><b>{html.escape(entry['label'])}</b> — "
            f"{html.escape(t('key_errata_question', lang, question=question))}</li>"
        )
    heading = t("key_errata", lang, count=len(items))
    return f'<h2>{html.escape(heading)}</h2><ul class="errata">{"".join(items)}</ul>'


def _dh_choices(lang: str) -> str:
    """Question 1(a)'s printed table as typed in the app, and the DH convention's free
    choices the table's check accepts (``content/dh_table.toml``)."""
    key = dh_texts.texts()["key"][lang]
    cells = printed_cells()
    rows = "".join(
        "<tr>" + "".join(f"<td><code>{html.escape(c)}</code></td>" for c in row) + "</tr>"
        for row in cells
    )
    head = "".join(f"<th>{h}</th>" for h in ("α", "a (mm)", "θ", "d (mm)"))
    items = "".join(f"<li>{html.escape(c)}</li>" for c in key["choices"])
    return (
        f'<div class="dh-choices" data-testid="key-dh-choices">'
        f"<h3>{html.escape(key['title'])}</h3>"
        f"<p>{html.escape(key['typed'])}</p>"
        f'<table class="dh-typed"><tr>{head}</tr>{rows}</table>'
        f"<p>{html.escape(key['choices_title'])}</p><ul>{items}</ul>"
        f"<p>{html.escape(key['other'])}</p></div>"
    )


@lru_cache(maxsize=2)
def key_html(lang: str) -> str:
    """Return the whole corrected key in ``lang`` ("fr" or "en"), one self-contained HTML page."""
    t("key_title", lang)  # validates the language
    exercise = load_exercise(lang)
    values = {"exercise": exercise_comparisons(), "formulas": symbolic_formulas("0")}
    statements = question_texts(lang)
    title = f"{exercise.number} {exercise.title} — {t('key_title', lang)}"
    intro = "".join(f"<p>{rich_text(p)}</p>" for p in exercise.introduction)
    parts = [q.id[0] for q in exercise.questions]
    sections = "".join(
        f'<section class="question{" part" if k == 0 or parts[k - 1] != parts[k] else ""}" '
        f'data-question="{q.id}">'
        f"{statements[q.id]}{answer_html(q.id, lang, values)}"
        f"{_dh_choices(lang) if q.id == DH_TABLE_QUESTION else ''}</section>"
        for k, q in enumerate(exercise.questions)
    )
    brand, _, robot = (html.escape(x) for x in t("a11y_title", lang).partition(" — "))
    font_note = "" if math_font_path() else f"<!-- {html.escape(t('key_font_missing', lang))} -->"
    return (
        f'<!DOCTYPE html>\n<html lang="{lang}"><head><meta charset="utf-8">'
        f"<title>{html.escape(title)}</title>"
        '<meta name="viewport" content="width=device-width, initial-scale=1">'
        f"<style>{_font_face()}{_STYLE.replace('FOCUS', FOCUS)}</style>"
        f"<script>{_FIT_SCRIPT}</script>"
        f"{font_note}</head><body>"
        f'<div class="toolbar"><button type="button" onclick="window.print()">'
        f"{html.escape(t('key_print', lang))}</button></div>"
        f"<main>"
        f'<section class="intro"><h1><b>{brand}</b> — {robot}</h1>'
        f'<h2 class="title">{html.escape(title)}</h2>'
        f'<p class="subtitle">{html.escape(t("key_subtitle", lang))}</p>'
        f"<p><i>{html.escape(t('key_how', lang))}</i></p>{intro}{_errata_list(lang)}</section>"
        f"{sections}</main></body></html>\n"
    )


def key_link_html(lang: str) -> str:
    """Return the "print" link of the app's Options: the key in ``lang``, in a new tab."""
    label = html.escape(t("key_print_link", lang))
    return (
        f'<a href="/key?lang={html.escape(lang)}" target="_blank" rel="noopener" '
        f'data-testid="key-link">{label}</a>'
    )
