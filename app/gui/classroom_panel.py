"""The classroom controls of one tab: instructor login and actions, follow / leave."""

from __future__ import annotations

from typing import TYPE_CHECKING, Any

from app.classroom import Classroom, NotInstructor
from app.gui.guard import one_of
from app.html.render import esc
from app.i18n import table
from models.answers.questions import QUESTION_IDS

if TYPE_CHECKING:
    from app.gui.tab import ClassroomTab

_WORDS = "classroom"  # interface strings: content/ui.toml, keys classroom_*


class ClassroomControls:
    """Builds and updates the "Classroom" folder of a tab; every action goes through
    :class:`Classroom`, which checks the role on the server."""

    def __init__(self, session: ClassroomTab, classroom: Classroom) -> None:
        self.session = session
        self.classroom = classroom
        self.h: dict[str, Any] = {}

    def build(self) -> None:
        gui = self.session.client.gui
        w = table(_WORDS, self.session.state.lang)
        h: dict[str, Any] = {}
        with gui.add_folder(w["folder"]):
            h["status"] = gui.add_html("")
            h["key"] = gui.add_text(w["key"], "")
            h["login"] = gui.add_button(w["login"])
            h["login"].on_click(lambda _: self.login())
            h["follow"] = gui.add_checkbox(w["follow"], self.classroom.follow)
            h["follow"].on_update(lambda _: self.action(self._follow_changed))
            h["question"] = gui.add_dropdown(w["question"], QUESTION_IDS, initial_value="1b")
            h["reveal"] = gui.add_button(w["reveal"])
            h["reveal"].on_click(
                lambda _: self.action(
                    lambda: self.classroom.reveal_all(
                        self.session, one_of(h["question"].value, QUESTION_IDS, "1b")
                    )
                )
            )
            h["reset"] = gui.add_button(w["reset"], color="red")
            h["reset"].on_click(
                lambda _: self.action(lambda: self.classroom.reset_all(self.session))
            )
            h["logout"] = gui.add_button(w["logout"])
            h["logout"].on_click(lambda _: self.classroom.logout(self.session))
            h["leave"] = gui.add_button(w["leave"])
            h["leave"].on_click(lambda _: self.classroom.set_following(self.session, False))
            h["rejoin"] = gui.add_button(w["rejoin"])
            h["rejoin"].on_click(lambda _: self.classroom.set_following(self.session, True))
        self.h = h
        self.update()

    def _follow_changed(self) -> None:
        on = bool(self.h["follow"].value)
        self.classroom.set_follow(self.session, on)
        if on:
            self.session.broadcast_pose()  # the followers are put where the instructor is

    def login(self) -> None:
        result = self.classroom.login(self.session, str(self.h["key"].value))
        self.h["key"].value = ""
        if not result.ok:
            w = table(_WORDS, self.session.state.lang)
            message = w[f"refused_{result.kind}"].format(seconds=result.wait_s)
            self.session.client.add_notification(
                w["refused"], message, color="red", auto_close_seconds=5.0
            )

    def action(self, run: Any) -> None:
        try:
            run()
        except NotInstructor:
            w = table(_WORDS, self.session.state.lang)
            self.session.client.add_notification(
                w["forbidden"], w["forbidden"], color="red", auto_close_seconds=5.0
            )

    def update(self) -> None:
        """Show the controls of this tab's role and the classroom's status."""
        if not self.h:
            return
        w = table(_WORDS, self.session.state.lang)
        instructor = self.classroom.is_instructor(self.session)
        for name in ("follow", "question", "reveal", "reset", "logout"):
            self.h[name].visible = instructor
        for name in ("key", "login"):
            self.h[name].visible = not instructor
        follow = self.classroom.follow
        following = self.session.following
        self.h["leave"].visible = not instructor and follow and following
        self.h["rejoin"].visible = not instructor and follow and not following
        if instructor:
            text = w["instructor"].format(n=self.classroom.student_count())
            self.h["follow"].value = follow
        elif follow:
            text = w["following"] if following else w["alone"]
        else:
            text = w["waiting"]
        role = "instructor" if instructor else ("following" if follow and following else "student")
        self.h["status"].content = (
            f'<div data-testid="classroom-status" data-role="{role}" '
            f'style="font-size:0.85em">{esc(text)}</div>'
        )
