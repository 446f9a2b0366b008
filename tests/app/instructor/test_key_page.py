"""The corrected key: ``GET /key`` and ``scara-lab key`` give one self-contained page with
every question, every verdict, the five errata explained, the derivation and the remarks.
(Chromium's PDF of it: tests/browser/test_key_pdf.py.)"""

from __future__ import annotations

import html
import re

import pytest
from fastapi.testclient import TestClient

from app.api.main import create_app
from app.cli import main
from app.html.exercise_text import load_errata, load_exercise, load_remarks
from app.instructor.key_page import key_html, key_link_html, math_font_path
from models.answers.printed_answers import compare_all, errata


@pytest.fixture(scope="module")
def client() -> TestClient:
    return TestClient(create_app())


@pytest.mark.parametrize("lang", ["fr", "en"])
def test_key_page_has_every_question_verdict_erratum_and_remark(
    client: TestClient, lang: str
) -> None:
    r = client.get("/key", params={"lang": lang})
    assert r.status_code == 200 and r.headers["content-type"].startswith("text/html")
    page = r.text
    assert page == key_html(lang)
    for q in load_exercise(lang).questions:
        assert page.count(f'data-testid="question-{q.id}"') == 1, q.id
        assert f'data-question="{q.id}"' in page
    verdicts = re.findall(r'data-verdict="(match|erratum)"', page)
    assert len(verdicts) == len(compare_all())
    assert verdicts.count("erratum") == len(errata()) == 5
    # printed, derived and printed − derived for each erratum, and its explanation
    assert page.count("derived-") > 0
    for erratum in load_errata():
        words = re.sub(r"\$[^$]*\$", " ", erratum.text(lang)).split()
        assert " ".join(words[:3]) in html.unescape(re.sub(r"<[^>]+>", " ", page)), erratum.id
    assert page.count("Remar") >= len(load_remarks())
    assert "$" not in re.sub(r"<[^>]+>", "", page.split("<body>", 1)[1])  # no raw TeX


def test_key_page_refuses_an_unknown_language(client: TestClient) -> None:
    r = client.get("/key", params={"lang": "de"})
    assert r.status_code == 422 and r.json()["detail"][0]["loc"] == ["query", "lang"]


def test_cli_writes_the_same_page_self_contained(
    capsysbinary: pytest.CaptureFixture[bytes],
) -> None:
    assert main(["key", "--lang", "en"]) == 0
    out = capsysbinary.readouterr().out.decode("utf-8")
    assert out == key_html("en")
    # Nothing to fetch: no external script, style, font or image.
    assert not re.search(r"""(src|href)\s*=\s*["']?(https?:)?//""", out)
    assert "url(http" not in out and "@import" not in out
    if math_font_path() is not None:
        assert '@font-face { font-family: "SCARA Lab Math"; src: url("data:font/otf;base64,' in out
        assert len(out.encode()) < 2_000_000  # the font, base64: about 1 MB
    else:
        assert "Latin Modern Math not found" in out


def test_options_link_opens_the_key_in_the_tab_language() -> None:
    link = key_link_html("en")
    assert 'href="/key?lang=en"' in link and 'target="_blank"' in link
    assert "Printable key" in link and "Corrigé imprimable" in key_link_html("fr")


@pytest.mark.parametrize("lang", ["fr", "en"])
def test_key_page_shows_the_printed_table_as_typed_and_every_free_choice(lang: str) -> None:
    from models.answers import dh_texts
    from models.answers.dh_table import check, printed_cells

    page = key_html(lang)
    block = page.split('data-testid="key-dh-choices"', 1)[1].split("</div>", 1)[0]
    typed = re.findall(r"<code>([^<]*)</code>", block)
    table = [[html.unescape(c) for c in typed[4 * r : 4 * r + 4]] for r in range(4)]
    assert table == printed_cells() and check(table).convention == "figure"
    # one item per free choice the check can name
    assert block.count("<li>") == len(dh_texts.texts()["choice"]) == 7


@pytest.mark.parametrize("lang", ["fr", "en"])
def test_no_latex_shows_through_in_the_key(lang: str) -> None:
    """Every formula of the key is typeset (an ``aligned`` block too): its text has no ``&=``
    and no backslash."""
    import html.parser

    from app.instructor.key_page import key_html

    class Text(html.parser.HTMLParser):
        def __init__(self) -> None:
            super().__init__()
            self.parts: list[str] = []
            self.skip = 0

        def handle_starttag(self, tag: str, attrs: object) -> None:
            self.skip += tag in ("style", "script")

        def handle_endtag(self, tag: str) -> None:
            self.skip -= tag in ("style", "script")

        def handle_data(self, data: str) -> None:
            if not self.skip:
                self.parts.append(data)

    parser = Text()
    parser.feed(key_html(lang))
    text = "".join(parser.parts)  # as the page shows it: MathML's tokens side by side
    assert "&=" not in text and "\\" not in text
    assert "Vérifier le calcul" in text or "Check the result" in text


def test_the_print_stylesheet_keeps_formulas_whole_and_breaks_only_before_parts() -> None:
    """What Chromium's pagination relies on (tests/browser/test_key_pdf.py prints it)."""
    page = key_html("fr")
    style = page[page.index("@media print") :]
    assert re.search(
        r"math\[display=\"block\"\], \[role=\"group\"\][^{]*\{ break-inside: avoid;", style
    )
    assert "section.question { break-before: auto; }" in style
    assert "section.question.part { break-before: page;" in style
    parts = re.findall(r'<section class="question( part)?" data-question="(\w+)"', page)
    assert [q for part, q in parts if part] == ["1a", "2a", "3a"]
