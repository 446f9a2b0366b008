""" "Check my answer" in a question's section: the student picks a result, types a
formula, and sees the verdict, the hint and what the app understood (typeset).

The checker is the tab's ``checker``: :func:`app.check.check_answer` (safe reading, 1 s
limit in a worker process, a fair share per tab), the same one behind ``POST /api/check``.
Everything echoed is escaped there; this module only lays out its answer.
"""

from __future__ import annotations

from typing import TYPE_CHECKING, Any

from app.check import quantities
from app.check.texts import words
from app.html.render import BOX, esc
from app.html.style import BAD, GOOD, MUTED, WARNING

if TYPE_CHECKING:
    import viser

    from app.gui.tab import Tab


def result_html(result: dict[str, Any], lang: str) -> str:
    """The checker's answer as HTML (its texts are escaped, its maths generated)."""
    w = words(lang)
    verdict = result.get("verdict")
    colour = {"right": GOOD, "wrong": BAD}.get(str(verdict), WARNING)
    parts = [
        f'<div data-testid="check-verdict" data-verdict="{esc(verdict or result["status"])}" '
        f'style="color:{colour};font-weight:600">{esc(result.get("message", ""))}</div>'
    ]
    for hint in result.get("hints") or []:
        parts.append(f'<div data-testid="check-hint" style="font-size:0.9em">{hint["html"]}</div>')
    echo = result.get("echo") or {}
    if echo.get("mathml"):
        parts.append(
            f'<div style="font-size:0.85em;color:{MUTED}">{esc(w["understood"])}</div>'
            f'<div data-testid="check-echo" style="overflow-x:auto">{echo["mathml"]}</div>'
        )
    return f'<div style="{BOX}">' + "".join(parts) + "</div>"


class CheckControls:
    """The "check my answer" widgets of each question that has checkable results."""

    def __init__(self, session: Tab) -> None:
        self.session = session

    def build(self, gui: viser.GuiApi, question: str) -> None:
        lang = self.session.state.lang
        listing = quantities(lang)
        catalogue = {q["id"]: q["quantities"] for q in listing["questions"]}
        # The DH table of 1(a) has its own editor (app.gui.dh_table_panel).
        items = [it for it in catalogue.get(question, []) if it["id"] != "dh_table"]
        if not items:
            return
        w = words(lang)
        labels = {f"{it['label']['text']}": it["id"] for it in items}
        client = f"tab:{self.session.client.client_id}"
        with gui.add_folder(f"{w['title']} — {question}", expand_by_default=False):
            choice = gui.add_dropdown(w["result"], tuple(labels))
            answer = gui.add_text(w["answer"], "")
            button = gui.add_button(w["check"])
            out = gui.add_html("")
            gui.add_html(
                f'<div data-testid="check-notation" style="font-size:0.8em;color:{MUTED}">'
                f"{esc(listing['notation'])}</div>"
            )

        def run(_: Any) -> None:
            result = self.session.checker(
                question, labels[str(choice.value)], str(answer.value), lang, client=client
            )
            out.content = result_html(result, lang)

        button.on_click(run)
