"""The corrected key printed by Chromium to PDF (A4), in both languages: every question is
there, in order, each part starting a page, no page nearly blank, no raw TeX is left in the
text, and every formula is a rendered MathML ``math`` element, none shrunk. The PDFs are
kept in tests/artefacts/ to look at."""

from __future__ import annotations

import io
import re
from typing import Any

import pytest
from pypdf import PdfReader

from app.instructor.key_page import key_html
from tests.browser.conftest import ARTEFACTS

QUESTIONS = ["1(a)", "1(b)", "2(a)", "2(b)", "2(c)", "3(a)", "3(b)", "3(c)"]
PARTS = ["1(a)", "2(a)", "3(a)"]
#: A page whose text covers less than this fraction of its height is nearly blank (a
#: question's last lines spilled onto it, or a box too tall for what was left of a page).
NEARLY_BLANK = 0.2
#: What raw LaTeX would leave in a text: a command, a sub/superscript group, a dollar.
RAW_TEX = re.compile(r"\\[a-zA-Z]+|[_^]\{|\$")

_MATH_REPORT = """() => {
  const maths = [...document.querySelectorAll('math')];
  const unrendered = maths.filter(m => {
    const r = m.getBoundingClientRect();
    return !(r.width > 0 && r.height > 0);
  }).length;
  const walker = document.createTreeWalker(document.body, NodeFilter.SHOW_TEXT);
  const texts = [];
  while (walker.nextNode()) {
    const node = walker.currentNode;
    if (!node.parentElement.closest('math, style, script')) texts.push(node.textContent);
  }
  const wide = [...document.querySelectorAll('math[display="block"]')].filter(m => {
    const inner = m.firstElementChild;
    return inner && inner.getBoundingClientRect().width > m.parentElement.clientWidth + 1;
  }).map(m => m.textContent.slice(0, 60));
  const scales = [...document.querySelectorAll('math[display="block"]')]
    .map(m => parseFloat(m.style.fontSize || '100'));
  return {count: maths.length, unrendered, errors: document.querySelectorAll('merror').length,
          text: texts.join(' '), wide, smallest: Math.min(...scales)};
}"""


@pytest.fixture(scope="module")
def printed(browser: Any) -> dict[str, tuple[dict[str, Any], bytes]]:
    out = {}
    for lang in ("fr", "en"):
        page = browser.new_page()
        page.set_content(key_html(lang), wait_until="load")
        page.evaluate("document.fonts.ready")
        page.emulate_media(media="print")
        page.evaluate("fitFormulas()")
        report = page.evaluate(_MATH_REPORT)
        pdf = page.pdf(format="A4", print_background=True, prefer_css_page_size=True)
        page.close()
        ARTEFACTS.mkdir(exist_ok=True)
        (ARTEFACTS / f"key-{lang}.pdf").write_bytes(pdf)
        out[lang] = (report, pdf)
    return out


@pytest.mark.parametrize("lang", ["fr", "en"])
def test_every_formula_of_the_key_is_rendered_mathml(printed: dict[str, Any], lang: str) -> None:
    report, _ = printed[lang]
    assert report["count"] > 250  # statements, printed answers, derivations, remarks
    assert report["unrendered"] == 0 and report["errors"] == 0
    assert report["wide"] == []  # every displayed formula fits the width of the paper
    assert not RAW_TEX.search(report["text"]), RAW_TEX.search(report["text"])


def text_extent(page: Any) -> float:
    """The fraction of a page's height between its highest and lowest line of text."""
    heights: list[float] = []

    def visit(text: str, cm: list[float], tm: list[float], *_: Any) -> None:
        if text.strip():
            heights.append(tm[5] * cm[3] + cm[5])

    page.extract_text(visitor_text=visit)
    if not heights:
        return 0.0
    return (max(heights) - min(heights)) / float(page.mediabox.height)


@pytest.mark.parametrize("lang", ["fr", "en"])
def test_the_pdf_has_every_question_in_order_each_part_on_a_new_page_and_no_raw_tex(
    printed: dict[str, Any], lang: str
) -> None:
    _, pdf = printed[lang]
    pages = [p.extract_text() for p in PdfReader(io.BytesIO(pdf)).pages]
    assert len(pages) > len(PARTS)
    first_pages = []
    for q in QUESTIONS:
        found = [k for k, text in enumerate(pages) if f"Question {q}" in text]
        assert len(found) == 1, (q, found)
        first_pages.append(found[0])
    assert first_pages == sorted(first_pages)
    part_pages = [first_pages[QUESTIONS.index(q)] for q in PARTS]
    assert len(set(part_pages)) == len(PARTS)
    for q, k in zip(PARTS, part_pages, strict=True):  # a part's title opens its page
        assert pages[k].lstrip().startswith(f"{q[0]}. "), (q, pages[k][:80])
    assert first_pages[0] >= 1  # the title, the introduction and the errata come first
    whole = "\n".join(pages)
    assert not RAW_TEX.search(whole), RAW_TEX.search(whole)
    assert ("Erratum" in whole) and (whole.count("Erratum") >= 5)


@pytest.mark.parametrize("lang", ["fr", "en"])
def test_no_page_of_the_pdf_is_nearly_blank(printed: dict[str, Any], lang: str) -> None:
    """A page of three lines, otherwise blank, was printed where a question spilled over."""
    _, pdf = printed[lang]
    extents = [round(text_extent(p), 2) for p in PdfReader(io.BytesIO(pdf)).pages]
    assert min(extents) >= NEARLY_BLANK, extents


@pytest.mark.parametrize("lang", ["fr", "en"])
def test_no_formula_is_shrunk_in_print(printed: dict[str, Any], lang: str) -> None:
    """Long formulas (derived τ1, 2T) are broken over lines, not shrunk to fit the paper."""
    report, _ = printed[lang]
    assert report["smallest"] == 100.0
