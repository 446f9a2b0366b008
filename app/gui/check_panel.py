""" "Check my answer" in a question's section: the student picks a result, types a
formula, and sees the verdict, the hint and what the app understood (typeset).

The checker is the tab's ``checker``: :func:`app.check.check_answer` (safe reading, a 1 s
CPU limit in a worker process, a fair share per student), the same one behind
``POST /api/check``. Everything echoed is escaped there; this module only lays out its
answer.

A click never waits for the check in viser's callback thread (the callback threads are
shared by every tab: a check waiting there would hold up other students' slider moves).
The check is submitted (the checker's ``submit``, or a thread of its own) and its answer
written when it comes; a click while the tab's check runs is answered "busy" at once.
The share is the student's: their address (every tab of one machine), or "instructor".
"""

from __future__ import annotations

import contextlib
import threading
from collections.abc import Callable
from typing import TYPE_CHECKING, Any

from app.check import (
    TIMEOUT_S,
    AnswerToCheck,
    Checker,
    check_answer,
    quantities,
    submit_check,
)
from app.check.answer import FACTORS, OWN_WHOLES
from app.check.texts import status_message, words
from app.gui.entry_grid import EntryGrid
from app.gui.run_model_panel import RunModelControls
from app.gui.scene_links import SceneLinks
from app.html.render import BOX, esc
from app.html.style import BAD, GOOD, MUTED, WARNING
from app.threads import start_daemon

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
        self.own: dict[str, Any] = {}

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
        own = self.own
        shapes = {
            it["id"]: (it["shape"][0], it["shape"][1])
            for it in items
            if it.get("shape") and it.get("kind") in ("matrix", "vector")
        }
        with gui.add_folder(f"{w['title']} — {question}", expand_by_default=False):
            choice = gui.add_dropdown(w["result"], tuple(labels))
            answer = gui.add_text(w["answer"], "")
            grid = EntryGrid(gui, shapes, lang)
            grid.show(labels[str(choice.value)])
            choice.on_update(lambda _: grid.show(labels.get(str(choice.value))))
            button = gui.add_button(w["check"])
            out = gui.add_html("")
            links = SceneLinks(gui, self.session, lang)
            gui.add_html(
                f'<div data-testid="check-notation" style="font-size:0.8em;color:{MUTED}">'
                f"{esc(listing['notation'])}</div>"
            )

        # 3(c): the τ, B and C entries checked here fill "run my model"'s fields.
        runner: RunModelControls | None = None
        if question == "3c":
            runner = RunModelControls(self.session, self.client, submit)
            runner.build(gui)

        running = threading.Lock()  # one check of this question's panel at a time

        def show(result: dict[str, Any]) -> None:
            with contextlib.suppress(Exception):  # the tab may have closed meanwhile
                out.content = result_html(result, lang)

        def done(result: dict[str, Any]) -> None:
            running.release()
            show(result)

        def run(_: Any) -> None:
            if not running.acquire(blocking=False):
                show(_status("busy_client", lang))
                return
            show(_status("checking", lang))
            quantity = labels[str(choice.value)]
            entries = grid.answer() if quantity in shapes else None
            text: Any = entries if entries is not None else str(answer.value)
            given = {k: v for k, v in own.items() if k in FACTORS.get(quantity, ())}

            def checked(result: dict[str, Any]) -> None:
                if quantity in OWN_WHOLES and result.get("status") == "checked":
                    own[quantity] = text
                links.show(quantity if result.get("status") == "checked" else None)
                if runner is not None and result.get("status") == "checked":
                    with contextlib.suppress(Exception):  # the tab may have closed
                        runner.fill(quantity, text)
                done(result)

            # given: the tab's own answers to the product's factors (the carried-forward hint)
            request = AnswerToCheck(question, quantity, text, lang, self.client(), given or None)
            try:
                submit(self.session.checker, request, checked)
            except Exception:
                running.release()
                raise

        button.on_click(run)

    def client(self) -> str:
        """Whose share the check uses: the instructor's, or the student's address."""
        session = self.session
        room = getattr(session, "classroom", None)
        if room is not None and room.is_instructor(session):
            return "instructor"
        peer = getattr(session, "peer", "")
        return f"addr:{peer}" if peer else f"tab:{session.client.client_id}"


def _status(key: str, lang: str) -> dict[str, Any]:
    return {"status": key, "verdict": None, "message": status_message(key, lang, TIMEOUT_S)}


def submit(
    checker: Checker, request: AnswerToCheck, done: Callable[[dict[str, Any]], None]
) -> None:
    """Ask ``checker`` without waiting: its ``submit`` when it has one (the GUI process's
    :class:`~app.server.gui_process.RemoteChecker`), else in a thread of its own."""
    asynchronous = getattr(checker, "submit", None)
    if asynchronous is not None:
        asynchronous(request, done)
        return
    if checker is check_answer:
        submit_check(request, done)
        return
    start_daemon(lambda: done(request.ask(checker)), "scara-lab-check")
