""" "Run my model" in question 3(c): the student's τ₁…τ₄ (each τ checked above fills its
field), or their B and C as whole matrices (each entry ``B[i,j]``/``C[i,k]`` checked above
fills its place), a button, the verdict on the energy and the plot of T + V of the student's model
beside the true one.

The run is the checker's (:mod:`app.check.run_model`: a worker of the pool, the check's
CPU limit, the student's share), asked through the tab's checker like a check, never
waited for in viser's callback thread. Its sentences are escaped there.
"""

from __future__ import annotations

import contextlib
import re
import threading
from collections.abc import Callable
from typing import TYPE_CHECKING, Any, cast

import numpy as np

from app.check import TIMEOUT_S, AnswerToCheck
from app.check.run_model import QUANTITY, QUESTION
from app.check.texts import status_message
from app.gui.plots import time_plot
from app.html.render import BOX, esc
from app.html.style import BAD, GOOD, MUTED, TAU_COLOUR, WARNING
from app.i18n import table
from models.answers.notation_errors import NotationError
from models.answers.notation_matrix import split_matrix
from models.answers.student_coefficients import COEFFICIENTS
from models.answers.student_model import DURATION_S, TAUS

#: A catalogue id of an entry of B or C (0-based row and column).
_ENTRY = re.compile(r"([BC])\[(\d),(\d)\]")

if TYPE_CHECKING:
    import viser

    from app.gui.tab import Tab


def run_html(result: dict[str, Any]) -> str:
    """The run's answer as HTML (its sentences are escaped by the checker)."""
    status = str(result.get("status", "error"))
    if status == "ran":
        colour = GOOD if result.get("conserves") else BAD
        verdict = "conserves" if result.get("conserves") else "drifts"
    else:
        colour, verdict = WARNING, status
    parts = [
        f'<div data-testid="run-model-verdict" data-verdict="{esc(verdict)}" '
        f'style="color:{colour};font-weight:600">{result.get("message", "")}</div>'
    ]
    drift = result.get("drift") or {}
    if status == "ran":
        parts.append(
            f'<div data-testid="run-model-drift" data-student="{drift.get("student")}" '
            f'data-true="{drift.get("true")}" style="display:none"></div>'
        )
    for note in result.get("notes") or []:
        parts.append(
            f'<div data-testid="run-model-note" style="font-size:0.85em;color:{MUTED}">'
            f"{note['text']}</div>"
        )
    return f'<div style="{BOX}">' + "".join(parts) + "</div>"


class RunModelControls:
    """The "run my model" widgets of 3(c), in one tab."""

    def __init__(
        self, session: Tab, client: Callable[[], str], submit: Callable[..., None]
    ) -> None:
        """``client()``: whose share a run uses (as a check's); ``submit(checker, request,
        done)``: how the tab asks its checker without waiting
        (:func:`app.gui.check_panel.submit`)."""
        self.session = session
        self.share = client
        self.submit = submit
        self.fields: list[viser.GuiTextHandle] = []
        self.matrices: dict[str, viser.GuiTextHandle] = {}
        self.plot: Any = None
        self.folder: Any = None
        self.out: Any = None

    def build(self, gui: viser.GuiApi) -> None:
        lang = self.session.state.lang
        w = table("run_model", lang)
        self.gui = gui
        with gui.add_folder(f"{w['title']} — {QUESTION}", expand_by_default=False) as folder:
            self.folder = folder
            gui.add_html(
                f'<div data-testid="run-model-help" style="font-size:0.85em;color:{MUTED}">'
                f"{esc(w['help'].format(seconds=f'{DURATION_S:g}'))}</div>"
            )
            forms = {w["form_tau"]: "tau", w["form_coefficients"]: "coefficients"}
            form = gui.add_dropdown(w["form"], list(forms))
            self.fields = [gui.add_text(f"τ{i + 1}", "") for i in range(4)]
            coefficients_help = gui.add_html(
                f'<div data-testid="run-model-help-coefficients" style="font-size:0.85em;'
                f'color:{MUTED}">{esc(w["help_coefficients"])}</div>',
                visible=False,
            )
            self.matrices = {
                name: gui.add_text(name, "", multiline=True, visible=False) for name in COEFFICIENTS
            }
            # Not filled by the checks: an H with entries left at 0 would be singular.
            optional_h = gui.add_text(w["optional_h"], "", multiline=True, visible=False)
            button = gui.add_button(w["button"])
            self.out = gui.add_html("")
        running = threading.Lock()

        def switch(_: Any) -> None:
            by_coefficients = forms.get(str(form.value)) == "coefficients"
            for handle in self.fields:
                handle.visible = not by_coefficients
            coefficients_help.visible = by_coefficients
            for handle in (*self.matrices.values(), optional_h):
                handle.visible = by_coefficients

        form.on_update(switch)

        def done(result: dict[str, Any]) -> None:
            running.release()
            with contextlib.suppress(Exception):  # the tab may have closed meanwhile
                self.show(result, lang)

        def run(_: Any) -> None:
            matrices = {name: str(f.value).strip() for name, f in self.matrices.items()}
            by_coefficients = forms.get(str(form.value)) == "coefficients"
            if by_coefficients and not all(matrices.values()):
                self.out.content = run_html({"status": "invalid", "message": esc(w["missing"])})
                return
            if not running.acquire(blocking=False):
                self.out.content = _status_html(status_message("busy_client", lang, TIMEOUT_S))
                return
            self.out.content = _status_html(esc(w["running"]))
            state = self.session.state
            answer: dict[str, Any] = {"q": list(state.q), "qd": list(state.qd)}
            if by_coefficients:
                answer.update(matrices)
                answer["H"] = str(optional_h.value)
            else:
                answer["tau"] = [str(f.value) for f in self.fields]
            try:
                request = AnswerToCheck(QUESTION, QUANTITY, answer, lang, self.share())
                self.submit(self.session.checker, request, done)
            except Exception:
                running.release()
                raise

        button.on_click(run)

    def fill(self, quantity: str, answer: Any) -> None:
        """Fill the field of a checked quantity: ``tau1`` … ``tau4``, or an entry of B or
        C (``B[0,1]``) typed as one text."""
        if not isinstance(answer, str):
            return
        if quantity in TAUS:
            self.set_tau(TAUS.index(quantity), answer)
            return
        entry = _ENTRY.fullmatch(quantity)
        if entry is not None:
            self.set_entry(entry[1], int(entry[2]), int(entry[3]), answer)

    def set_tau(self, row: int, text: str) -> None:
        """Fill τ_{row+1}'s field with a τ the student checked."""
        if 0 <= row < len(self.fields):
            cast(Any, self.fields[row]).value = text  # viser's stub declares no setter

    def set_entry(self, matrix: str, row: int, col: int, text: str) -> None:
        """Put an entry of B or C the student checked in its place of the matrix's field
        (the field as it is, when it is a matrix of the right size; else zeros)."""
        field = self.matrices.get(matrix)
        if field is None:
            return
        rows, cols = COEFFICIENTS[matrix]
        if not (0 <= row < rows and 0 <= col < cols):
            return
        try:
            grid = split_matrix(str(field.value))
        except NotationError:
            grid = []
        if len(grid) != rows or any(len(r) != cols for r in grid):
            grid = [["0"] * cols for _ in range(rows)]
        grid[row][col] = text
        cast(Any, field).value = "\n".join(" & ".join(r) for r in grid)

    def show(self, result: dict[str, Any], lang: str) -> None:
        """Write the verdict and draw (or redraw) the plot of T + V."""
        self.out.content = run_html(result)
        if self.plot is not None:
            self.plot.remove()
            self.plot = None
        energy = result.get("energy")
        t = result.get("t")
        if result.get("status") != "ran" or not energy or not t or len(t) < 2:
            return
        w = table("run_model", lang)

        def array(values: list[float | None]) -> Any:
            return np.array([np.nan if v is None else v for v in values], dtype=float)

        curves = [
            (w["series_student"], BAD, array(energy["student"])),
            (w["series_true"], TAU_COLOUR, array(energy["true"])),
        ]
        with self.folder:
            self.plot = time_plot(self.gui, array(t), w["plot"], curves)


def _status_html(message: str) -> str:
    return (
        f'<div style="{BOX}"><div data-testid="run-model-verdict" data-verdict="running" '
        f'style="color:{WARNING}">{message}</div></div>'
    )
