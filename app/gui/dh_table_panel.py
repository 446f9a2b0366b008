"""Question 1(a)'s DH table editor: the student types their table, sees their frames R1′…R4′
drawn over the arm, and checks it.

Sixteen cells (4 rows × α, a, θ, d; lengths in mm) in the course's notation. On each edit
the table is read by :mod:`models.answers.dh_cells` (the safe reader, never ``eval``) and
its frames at the tab's current pose are drawn as ghost frames
(:mod:`app.gui.ghost_frames`); the table is also judged by the tab's checker (in a worker
of the check pool, time-bounded, a fair share per tab) so that the axis breaking a rule is
coloured while the student types. "Check my table" shows the verdict: right, right in
another convention, or wrong with the first broken rule of each row. Every text shown comes
escaped from the checker, or is escaped here.
"""

from __future__ import annotations

import threading
from typing import TYPE_CHECKING, Any, Protocol, cast

import numpy as np
import viser

from app.check import Checker
from app.gui.ghost_frames import GhostFrames, broken_axes
from app.html.render import BOX, esc
from app.html.style import BAD, GOOD, MUTED, WARNING
from app.i18n import t
from app.threads import start_daemon
from models.answers import dh_texts
from models.answers.dh_cells import COLUMNS, MAX_CELL_LENGTH, DHCellError, StudentTable, read_table
from models.answers.dh_table import student_frames
from models.answers.questions import DH_TABLE_QUESTION

if TYPE_CHECKING:
    from app.values.state import StudentState

#: The cells' labels: column symbol and unit.
_LABELS = {"alpha": ("α", "rad"), "a": ("a", "mm"), "theta": ("θ", "rad"), "d": ("d", "mm")}


class DHTab(Protocol):
    """What the editor needs of its tab."""

    client: viser.ClientHandle
    #: "Check my answer" (:data:`app.check.Checker`).
    checker: Checker

    @property
    def state(self) -> StudentState: ...

    def dh_changed(self) -> None:
        """The table changed: the address follows."""


def cell_label(row: int, column: str) -> str:
    """The label of a cell's input: ``α₂ (rad)``, ``a₂ (mm)``… (subscripts: the pose's
    slider ``d3 (mm)`` is another control)."""
    symbol, unit = _LABELS[column]
    return f"{symbol}{'₀₁₂₃₄'[row]} ({unit})"


def result_html(result: dict[str, Any], lang: str) -> str:
    """The checker's answer about a table, as HTML (its texts come escaped)."""
    verdict = result.get("verdict")
    convention = result.get("convention")
    colour = {"right": GOOD, "wrong": BAD}.get(str(verdict), WARNING)
    if verdict == "right" and convention == "other":
        colour = WARNING
    parts = [
        f'<div data-testid="dh-verdict" data-verdict="{esc(verdict or result.get("status"))}" '
        f'data-convention="{esc(convention or "")}" style="color:{colour};font-weight:600">'
        f"{result.get('message', '')}</div>"
    ]
    for p in result.get("problems") or []:
        parts.append(
            f'<div data-testid="dh-problem" data-row="{esc(p["row"])}" '
            f'data-column="{esc(p["column"] or "")}" data-rule="{esc(p["rule"])}" '
            f'style="font-size:0.9em">{p["message"]}</div>'
        )
    for c in result.get("choices") or []:
        parts.append(
            f'<div data-testid="dh-choice" data-code="{esc(c["code"])}" '
            f'style="font-size:0.9em;color:{MUTED}">{c["message"]}</div>'
        )
    if result.get("status") not in ("checked", None):
        for hint in result.get("hints") or []:
            parts.append(f'<div style="font-size:0.9em">{hint["html"]}</div>')
    return f'<div style="{BOX}">' + "".join(parts) + "</div>"


class DHTablePanel:
    """The DH table of one tab: its cells, its editor, its ghost frames."""

    def __init__(self, tab: DHTab) -> None:
        self.tab = tab
        self.cells: list[str] = [""] * 16
        self.inputs: list[viser.GuiTextHandle] = []
        self.notice: viser.GuiHtmlHandle | None = None
        self.out: viser.GuiHtmlHandle | None = None
        self.table: StudentTable | None = None
        self.broken: list[str | None] = [None] * 4
        self.ghosts = GhostFrames(tab.client.scene).build()
        self._quiet = False
        self._judge_lock = threading.Lock()
        self._draw_lock = threading.Lock()
        self._judge_wanted = False
        self._judging = False

    # ---- building -------------------------------------------------------------------------
    def build(self, gui: viser.GuiApi) -> None:
        """The editor, in question 1(a)'s section."""
        lang = self.tab.state.lang
        self.inputs = []
        with gui.add_folder(t("dh_title", lang), expand_by_default=True):
            gui.add_html(
                f'<div data-testid="dh-help" style="font-size:0.85em;color:{MUTED}">'
                f"{esc(t('dh_help', lang))}</div>"
            )
            for row in range(1, 5):
                with gui.add_folder(t("dh_row", lang, row=row), expand_by_default=True):
                    for k, column in enumerate(COLUMNS):
                        index = 4 * (row - 1) + k
                        handle = gui.add_text(cell_label(row, column), self.cells[index])
                        handle.on_update(self._edit_callback(index, handle))
                        self.inputs.append(handle)
            self.notice = gui.add_html("")
            button = gui.add_button(t("dh_check", lang))
            button.on_click(lambda _: self.check())
            self.out = gui.add_html("")
        self._reread()

    def _edit_callback(self, index: int, handle: viser.GuiTextHandle) -> Any:
        def callback(_: Any) -> None:
            if self._quiet:
                return
            value = handle.value if isinstance(handle.value, str) else ""
            self.cells[index] = value[: MAX_CELL_LENGTH * 4]  # the reader refuses it beyond
            self._reread()
            self._judge_quietly()
            self.tab.dh_changed()

        return callback

    # ---- the table ------------------------------------------------------------------------
    def rows(self) -> list[list[str]]:
        return [self.cells[4 * r : 4 * r + 4] for r in range(4)]

    def load(self, cells: tuple[str, ...] | None) -> None:
        """Cells from the address (already cut to size); the inputs and the ghosts follow."""
        if cells is None:
            return
        self.cells = [str(c) for c in (list(cells) + [""] * 16)[:16]]
        self._quiet = True
        try:
            for handle, cell in zip(self.inputs, self.cells, strict=False):
                cast(Any, handle).value = cell  # viser's stub declares no setter
        finally:
            self._quiet = False
        self._reread()
        self._judge_quietly()

    def clear(self) -> None:
        self.cells = [""] * 16
        self.table = None
        self.broken = [None] * 4
        self.ghosts.show(None, self.broken)

    def _reread(self) -> None:
        """Read the cells; say what cannot be read (once the student has typed something)."""
        lang = self.tab.state.lang
        notice = ""
        try:
            self.table = read_table(self.rows())
        except DHCellError as exc:
            self.table = None
            self.broken = [None] * 4
            if any(c.strip() for c in self.cells) and exc.kind != "empty":
                notice = (
                    f'<div data-testid="dh-notice" style="color:{WARNING};font-size:0.9em">'
                    f"{esc(dh_texts.error_text(exc, lang))}</div>"
                )
        if self.notice is not None and self.notice.content != notice:
            self.notice.content = notice
        self.pose_changed()

    def pose_changed(self) -> None:
        """Draw the ghost frames at the tab's pose (after a move, an edit, or a check)."""
        with self._draw_lock:  # a move and the judging thread may both draw
            table = self.table
            frames = None if table is None else student_frames(table, self.tab.state.q)
            if frames is not None and not np.isfinite(frames).all():
                frames = None
            self.ghosts.show(None if frames is None else list(frames), self.broken)

    # ---- checking -------------------------------------------------------------------------
    def _ask(self) -> dict[str, Any]:
        return self._ask_about(self.rows())

    def _ask_about(self, rows: list[list[str]]) -> dict[str, Any]:
        client = f"tab:{self.tab.client.client_id}"
        return self.tab.checker(
            DH_TABLE_QUESTION, "dh_table", rows, self.tab.state.lang, client=client
        )

    def _judge_quietly(self) -> None:
        """While typing: colour the axis that breaks a rule (no verdict shown).

        The check runs in a thread of this tab's own, one at a time, on the latest cells
        (edits made meanwhile are merged): a viser callback never waits for the check
        pool, whose callback threads every tab shares."""
        if self.table is None:
            return
        with self._judge_lock:
            self._judge_wanted = True
            if self._judging:
                return
            self._judging = True
        start_daemon(self._judge_loop, "scara-dh-judge")

    def _judge_loop(self) -> None:
        while True:
            with self._judge_lock:
                if not self._judge_wanted or self.table is None:
                    self._judging = False
                    return
                self._judge_wanted = False
                rows = self.rows()
            try:
                result = self._ask_about(rows)
            except (ValueError, RuntimeError):  # the checker refused: nothing to colour
                continue
            with self._judge_lock:
                if rows == self.rows() and result.get("status") == "checked":
                    self.broken = broken_axes(result.get("problems") or [])
                    self.pose_changed()

    def check(self) -> None:
        """ "Check my table": the verdict, the problems and the free choices."""
        lang = self.tab.state.lang
        result = self._ask()
        if result.get("status") == "checked":
            self.broken = broken_axes(result.get("problems") or [])
            self.pose_changed()
        if self.out is not None:
            self.out.content = result_html(result, lang)
