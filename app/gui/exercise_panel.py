"""The exercise beside the scene, part by part: only the open part is built and written.

A row of buttons opens a part (1 · MGD, 2 · MCD, 3 · Dynamics, the cycle, the simulation). A part's
widgets are built the first time it is opened, and on every move only the open
part's panels are written, and only those whose HTML changed: a move costs the tab
the few kilobytes of what the student is looking at, not the whole exercise. A part
that was closed while the pose changed is brought up to date when it is opened.
"""

from __future__ import annotations

from collections.abc import Callable, Mapping
from dataclasses import dataclass, field
from typing import Any, Protocol

import viser

from app.gui.check_panel import CheckControls
from app.gui.guard import one_of
from app.html import render
from app.html.live import live_html
from app.html.texts import answer_html, question_texts, statement_after_html, words
from app.i18n import t
from app.values.address import TABS
from app.values.state import THETA3_LABELS
from models.answers.questions import DH_TABLE_QUESTION, PARTS

#: The θ3 dropdown's labels back to the state's choices.
_THETA3_BY_LABEL: dict[str, str] = {label: c for c, label in THETA3_LABELS.items()}


class Tab(Protocol):
    """What the exercise panel needs of its browser tab."""

    client: viser.ClientHandle
    student_mode: bool

    @property
    def lang(self) -> str: ...

    @property
    def revealed(self) -> frozenset[str]: ...

    def values(self) -> dict[str, Any]: ...

    def reveal_here(self, question: str) -> None: ...

    def set_theta3(self, theta3: str) -> None: ...

    def part_opened(self, part: str) -> None: ...


@dataclass
class _Question:
    live: viser.GuiHtmlHandle
    answer: viser.GuiHtmlHandle
    reveal: viser.GuiButtonHandle


@dataclass
class _Part:
    folder: viser.GuiFolderHandle
    built: bool = False
    questions: dict[str, _Question] = field(default_factory=dict)
    #: The live panels or the answers changed while the part was closed.
    stale_live: bool = True
    stale_answers: bool = True


class ExercisePanel:
    """The exercise's parts of one tab (see the module's docstring)."""

    def __init__(
        self,
        tab: Tab,
        builders: Mapping[str, Callable[[viser.GuiApi], None]],
        theta3: str,
    ) -> None:
        self.tab = tab
        #: How the parts that are not questions are built ("cycle", "sim"), and the DH
        #: table editor of 1(a) ("dh_table").
        self.builders = builders
        self.theta3 = theta3
        self.open = "1"
        self.parts: dict[str, _Part] = {}
        #: 1(a)'s θ3 dropdown (once part 1 is built) and the part buttons.
        self.theta3_choice: Any = None  # viser.GuiDropdownHandle (its value is set)
        self.buttons: viser.GuiButtonGroupHandle | None = None
        self._labels: dict[str, str] = {}
        #: The last HTML written into each handle (by id), so that a write of the same
        #: HTML sends nothing.
        self._sent: dict[int, str] = {}

    # ---- building -------------------------------------------------------------------------
    def build(self, gui: viser.GuiApi, open_part: str) -> None:
        """The part buttons and one (empty) folder per part; then the open part."""
        lang = self.tab.lang
        labels = {part: t(f"part_{part}", lang) for part in TABS}
        self._by_label = {label: part for part, label in labels.items()}
        self._labels = labels
        buttons = gui.add_button_group(t("parts", lang), tuple(labels.values()))
        buttons.on_click(lambda event: self.show(self._part_of(event.target.value)))
        self.buttons = buttons
        for part in TABS:
            folder = gui.add_folder(labels[part], visible=False)
            self.parts[part] = _Part(folder)
        self.show(open_part, notify=False)

    def _part_of(self, label: object) -> str:
        return self._by_label.get(one_of(label, tuple(self._by_label), ""), self.open)

    def _build_part(self, part: str) -> None:
        p = self.parts[part]
        gui = self.tab.client.gui
        with p.folder:
            if part in self.builders:
                self.builders[part](gui)
            else:
                for qid in PARTS[part]:
                    p.questions[qid] = self._build_question(gui, qid)
        p.built = True

    def _build_question(self, gui: viser.GuiApi, qid: str) -> _Question:
        lang = self.tab.lang
        gui.add_html(question_texts(lang).get(qid, render.heading(qid)))
        live = gui.add_html("")
        if qid == DH_TABLE_QUESTION and "dh_table" in self.builders:
            self.builders["dh_table"](gui)  # the student's own DH table
        if qid == DH_TABLE_QUESTION:
            theta3 = gui.add_dropdown(
                "θ3 (NB)",
                tuple(THETA3_LABELS.values()),
                initial_value=THETA3_LABELS[self.theta3],
            )
            theta3.on_update(lambda _: self.tab.set_theta3(_THETA3_BY_LABEL.get(theta3.value, "0")))
            self.theta3_choice = theta3
        reveal = gui.add_button(t("show_answer", lang, question=qid), visible=False)
        reveal.on_click(lambda _: self.tab.reveal_here(qid))
        CheckControls(self.tab).build(gui, qid)  # type: ignore[arg-type]
        answer = gui.add_html("")
        return _Question(live, answer, reveal)

    # ---- showing ----------------------------------------------------------------------------
    def show(self, part: str, notify: bool = True) -> None:
        """Open ``part`` (built the first time), close the others, and bring it up to date."""
        part = part if part in self.parts else "1"
        self.open = part
        for name, p in self.parts.items():
            if name != part:
                p.folder.visible = False
        p = self.parts[part]
        if not p.built:
            self._build_part(part)
        p.folder.visible = True
        if self.buttons is not None and part in self._labels:  # which part is open
            self.buttons.label = t("parts_open", self.tab.lang, part=self._labels[part])
        if p.stale_live or p.stale_answers:
            self.write(self.tab.values(), live=True, answers=True)
        if notify:
            self.tab.part_opened(part)

    def show_theta3(self) -> None:
        """The θ3 dropdown shows :attr:`theta3` (an address read after it was built)."""
        shown = THETA3_LABELS[self.theta3]
        if self.theta3_choice is not None and self.theta3_choice.value != shown:
            self.theta3_choice.value = shown

    # ---- writing ----------------------------------------------------------------------------
    def _write(self, handle: viser.GuiHtmlHandle, content: str) -> None:
        key = id(handle)
        if self._sent.get(key) != content:
            self._sent[key] = content
            handle.content = content

    def write(self, values: dict[str, Any], live: bool, answers: bool) -> None:
        """Write the open part's live panels (``live``) and answers (``answers``); the other
        parts are only marked out of date."""
        for name, p in self.parts.items():
            if name != self.open:
                p.stale_live = p.stale_live or live
                p.stale_answers = p.stale_answers or answers
        p = self.parts[self.open]
        if not p.built:
            return
        lang = values["lang"]
        if live:
            title = render.heading(words(lang)["live"])
            for qid, q in p.questions.items():
                block = live_html(qid, values)
                self._write(q.live, title + block if block else "")
            p.stale_live = False
        if answers:
            revealed = self.tab.revealed
            for qid, q in p.questions.items():
                hidden = self.tab.student_mode and qid not in revealed
                q.reveal.visible = hidden
                # A hidden answer still shows the rest of the question it holds.
                shown = (
                    statement_after_html(qid, lang) if hidden else answer_html(qid, lang, values)
                )
                self._write(q.answer, shown)
            p.stale_answers = False

    def mark_stale(self) -> None:
        for p in self.parts.values():
            p.stale_live = p.stale_answers = True
