"""Follow-me in one tab: the instructor's moves broadcast, a student's tab following them.

A following student sees the class's one shared arm (:mod:`app.gui.stage`), drawn once for
the whole class; only their readout and sliders are written, and in a large class only
every few poses, in turn (:mod:`app.classroom`). What a pose did not write is kept
(:attr:`FollowMe.stale`) and written when the instructor pauses. A student who moves while
they are behind starts from the instructor's latest pose: the sliders they did not touch
(still showing what the server last wrote in them, :attr:`FollowMe.written`) are brought up
to it.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

from app.gui.controls import shown
from app.gui.scene import apply_scene, build_scene, show_frames
from app.values.state import Joints
from app.values.units import to_display

if TYPE_CHECKING:
    from app.gui.session import Session


class FollowMe:
    """The follow-me side of a :class:`~app.gui.session.Session`."""

    def __init__(self, tab: Session) -> None:
        self.tab = tab
        #: A pose received while following that the readout and sliders do not show yet.
        self.stale = False
        #: The value last written into each slider, by (group, index): a slider that still
        #: shows it was not moved by the student.
        self.written: dict[tuple[str, int], float] = {}

    # ---- the sliders the server wrote --------------------------------------------------------
    def remember_sliders(self) -> None:
        """Every slider's current value is the server's (the panel was just built)."""
        controls = self.tab.controls
        self.written = {
            (group, i): handle.value
            for group in ("q", "qd", "qdd")
            for i, handle in enumerate(controls.sliders(group))
        }

    def untouched_while_behind(self, group: str, index: int, value: float) -> bool:
        """True if the slider still shows what the server wrote while a newer pose waits."""
        return self.stale and value == self.written.get((group, index))

    def catch_up_sliders(self) -> None:
        """The student moved while following: the sliders they did not touch, still at an
        earlier pose of the instructor, are put at the pose they now start from."""
        if not self.stale:
            return
        tab = self.tab
        with tab.quiet():
            for group in ("q", "qd", "qdd"):
                values = getattr(tab.state, group)
                for k, handle in enumerate(tab.controls.sliders(group)):
                    if handle.value == self.written.get((group, k)):
                        value = shown(to_display(k, values[k]), handle.step)
                        handle.value = value
                        self.written[(group, k)] = value
        self.stale = False

    # ---- the instructor's side ---------------------------------------------------------------
    def moved_by_user(self) -> None:
        """The user moved: the instructor broadcasts; a following student leaves."""
        tab, room = self.tab, self.tab.classroom
        if room is None:
            return
        if room.is_instructor(tab):
            s = tab.state
            room.instructor_moved(tab, s.q, s.qd, s.qdd)
        elif room.follow and tab.following:
            room.set_following(tab, False)

    def broadcast_pose(self) -> None:
        """Send this (instructor's) tab's pose to the followers now (follow-me just began)."""
        tab, room = self.tab, self.tab.classroom
        if room is not None and room.is_instructor(tab):
            s = tab.state
            room.instructor_moved(tab, s.q, s.qd, s.qdd)

    # ---- the student's side -----------------------------------------------------------------
    def receive_pose(
        self, q: Joints, qd: Joints, qdd: Joints, readout: bool = True, live: bool = True
    ) -> None:
        """The instructor's pose. The classroom says whether it is also written into the
        sliders and the readout (``readout``) and the live matrices (``live``)."""
        tab = self.tab
        with tab.lock:
            if tab.closed:
                return
            if not readout:
                tab.state = tab.state.with_(q=tuple(q), qd=tuple(qd), qdd=tuple(qdd))
                self.stale = True
                return
            tab.apply_pose(q, qd, qdd, live=live)
            self.stale = False

    def flush(self) -> None:
        """Write what the last poses left behind: the sliders, the readout, the live
        panels."""
        tab = self.tab
        with tab.lock:
            if tab.closed:
                return
            if self.stale:
                s = tab.state
                tab.apply_pose(s.q, s.qd, s.qdd)
                self.stale = False
            elif tab.live_stale:
                tab.refresh()

    def classroom_changed(self) -> None:
        tab = self.tab
        with tab.lock:
            if tab.closed:
                return
            if tab.classroom_controls is not None:
                tab.classroom_controls.update()
            on_stage = self._should_use_stage()
            if not on_stage and self.stale:  # no longer following: show the last pose
                self.flush()
            self._use_stage(on_stage)

    def _should_use_stage(self) -> bool:
        tab, room = self.tab, self.tab.classroom
        return (
            tab.stage is not None
            and room is not None
            and room.follow
            and tab.following
            and not room.is_instructor(tab)
        )

    def _use_stage(self, on: bool) -> None:
        """Show the class's shared arm (following) or this tab's own (exploring)."""
        tab = self.tab
        if on == tab.on_stage:
            return
        tab.on_stage = on
        if on:
            if tab.arm is not None:  # this tab's variant goes: the shared one shows through
                tab.arm.frames[0].remove()
                for node in tab.arm.world_nodes():
                    node.remove()
                tab.arm = None
        else:
            tab.arm = build_scene(tab.client.scene)
            show_frames(tab.arm, tab.frames_visible)
            apply_scene(tab.arm, tab.geometry())
