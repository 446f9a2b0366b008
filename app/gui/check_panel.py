""" "Check my answer" in a question's section: the student picks a result, types a
formula, and sees the verdict, the hint and what the app understood (typeset).

The checker is the tab's ``checker``: :func:`app.check.check_answer` (safe reading, 1 s
limit in a worker process, a fair share per tab), the same one behind ``POST /api/check``.
Everything echoed is escaped there; this module only lays out its answer.
"""

from __future__ import annotations

from typing import TYPE_CHECKING, Any

from app.check import quantities
from app.check.answer import FACTORS, OWN_WHOLES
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
    if result.get("grid"):
        parts.append(grid_html(result["grid"]))
    echo = result.get("echo") or {}
    if echo.get("mathml"):
        parts.append(
            f'<div style="font-size:0.85em;color:{MUTED}">{esc(w["understood"])}</div>'
            f'<div data-testid="check-echo" style="overflow-x:auto">{echo["mathml"]}</div>'
        )
    return f'<div style="{BOX}">' + "".join(parts) + "</div>"


def grid_html(grid: list[list[dict[str, Any]]]) -> str:
    """A whole matrix or vector's verdicts, entry by entry: each cell its answer as
    understood, coloured by its verdict, the hint of a wrong entry under it."""
    rows = []
    for row in grid:
        cells = []
        for cell in row:
            verdict = cell.get("verdict") or cell.get("status") or "error"
            colour = {"right": GOOD, "wrong": BAD}.get(str(verdict), WARNING)
            shown = (cell.get("echo") or {}).get("mathml") or esc("?")
            hint = "".join(
                f'<div style="font-size:0.75em">{h["html"]}</div>'
                for h in (cell.get("hints") or [])[:1]
                if verdict != "right"
            )
            cells.append(
                f'<td data-testid="check-cell" data-quantity="{esc(cell.get("quantity", ""))}" '
                f'data-verdict="{esc(verdict)}" style="border:2px solid {colour};'
                f'padding:2px 4px;vertical-align:top">{shown}{hint}</td>'
            )
        rows.append("<tr>" + "".join(cells) + "</tr>")
    return (
        '<table data-testid="check-grid" style="border-collapse:separate;border-spacing:2px;'
        'margin-top:4px;font-size:0.85em">' + "".join(rows) + "</table>"
    )


#: The entries shown in the result menu, besides the quantities checked whole (the other
#: entries are checked in the whole, or one by one through the API).
LISTED_ENTRIES_OF = ("A04", "omega_4", "v_E")


class CheckControls:
    """The "check my answer" widgets of each question that has checkable results."""

    def __init__(self, session: Tab) -> None:
        self.session = session
        #: This tab's last answers to the factors of ⁰A₂, ⁰A₃, ⁰A₄ checked in this section
        #: (for the carried-forward hint: "consistent with your ⁰A₁ and ¹A₂").
        self.own: dict[str, str] = {}

    def build(self, gui: viser.GuiApi, question: str) -> None:
        lang = self.session.state.lang
        listing = quantities(lang)
        catalogue = {q["id"]: q["quantities"] for q in listing["questions"]}
        # The DH table of 1(a) has its own editor (app.gui.dh_table_panel).
        items = [it for it in catalogue.get(question, []) if it["id"] != "dh_table"]
        if not items:
            return
        w = words(lang)
        labels = {
            f"{it['label']['text']}": it["id"]
            for it in items
            if it.get("part_of") is None or it.get("part_of") in LISTED_ENTRIES_OF
        }
        client = f"tab:{self.session.client.client_id}"
        own = self.own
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
            quantity, text = labels[str(choice.value)], str(answer.value)
            given = {k: v for k, v in own.items() if k in FACTORS.get(quantity, ())}
            kwargs = {"own": given} if given else {}
            result = self.session.checker(question, quantity, text, lang, client=client, **kwargs)
            if quantity in OWN_WHOLES and result.get("status") == "checked":
                own[quantity] = text
            out.content = result_html(result, lang)

        button.on_click(run)
