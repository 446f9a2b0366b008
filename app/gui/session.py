"""One browser tab's SCARA Lab: its state, its controls, its panels and its scene.

Each tab gets a :class:`Session` built in ``on_client_connect`` with the tab's own
``client.gui`` and ``client.scene``, so no tab changes another's view. Callbacks
read their handles, update the state, call :func:`app.values.panels.panel_values` and
write the handles: nothing more.

The pieces, each in a module of its own: the control panel's handles
(:mod:`app.gui.controls`), moves merged while a refresh runs (:mod:`app.gui.moves`),
follow-me (:mod:`app.gui.follow_me`), writes that callbacks must ignore
(:mod:`app.gui.quiet`), the exercise's parts (:mod:`app.gui.exercise_panel`) and the scene
(:mod:`app.gui.scene`).

A tab is kept light: only the open part of the exercise is built and written, a handle is
written only when its content changed, the scene sends only the nodes that moved, and moves
that arrive faster than the tab can be refreshed are merged (the latest pose wins; none is
queued).
"""

from __future__ import annotations

import contextlib
import threading
from typing import Any

import viser

from app.check import Checker, check_answer
from app.classroom import Classroom
from app.gui.classroom_panel import ClassroomControls
from app.gui.connection import Facts
from app.gui.controls import (
    EXERCISE_PANEL_WIDTH,
    GROUPS,
    PHONE_CAMERA_DISTANCE,
    PRESETS,
    Controls,
    Extras,
    Layout,
    build_controls,
    shown,
)
from app.gui.dh_table_panel import DHTablePanel
from app.gui.exercise_panel import ExercisePanel
from app.gui.follow_me import FollowMe
from app.gui.guard import clamp
from app.gui.label_layout import CAMERA
from app.gui.motion_panel import MotionControls
from app.gui.moves import MoveCoalescer
from app.gui.panels_first import panels_then_scene
from app.gui.quiet import Quiet
from app.gui.scene import (
    ArmScene,
    SceneGeometry,
    apply_scene,
    build_scene,
    show_frames,
)
from app.gui.scene_cache import scene_of
from app.gui.simulation_panel import SimulationControls
from app.gui.stage import Stage
from app.html import render
from app.i18n import t
from app.values import address
from app.values.panels import panel_values
from app.values.state import Joints, StudentState
from app.values.units import to_display, to_si
from models.numeric.validate import resolve_params

#: When a rebuilt exercise panel is sized again (s after the rebuild).
PANEL_RESIZE_DELAYS_S = (0.5, 1.5, 3.0)


class Session:
    """The SCARA Lab of one browser tab."""

    def __init__(
        self,
        client: viser.ClientHandle,
        classroom: Classroom | None = None,
        facts: Facts | None = None,
        stage: Stage | None = None,
        boot_id: str = "",
        checker: Checker = check_answer,
    ) -> None:
        self.client = client
        #: "Check my answer" (in the GUI process: asked of the main process's checker pool).
        self.checker = checker
        self.client_id = client.client_id
        self.peer = facts.peer if facts is not None else ""
        self.classroom = classroom
        self.stage = stage
        self.session_id = f"{boot_id}-{client.client_id}"
        self.classroom_controls = ClassroomControls(self, classroom) if classroom else None
        self.following = True
        #: The tab closed: nothing is written to it any more (see :func:`app.gui.tabs.install`).
        self.closed = False
        self.state = StudentState()
        self.student_mode = False
        #: The page prefers reduced motion (its address says so): nothing plays by itself.
        self.reduced_motion = False
        self.frames_visible = [True] * 5
        #: Folders the student worked in: still open when the GUI is built again (a change
        #: of language), since the browser does not tell which folders are open.
        self.open_folders: set[str] = set()
        #: The last address the page told and this tab applied. viser runs each callback in a
        #: thread of its pool, so a callback queued for an earlier address can run after a
        #: later one, and it reads the channel's current text: that text, applied again after
        #: the student moved on, would undo the move.
        self.address_applied: str | None = None
        self.lock = threading.RLock()
        self.ranges = address.display_ranges()
        self.quiet = Quiet()
        #: The live matrices were not written with the last pose (a follower's, between
        #: its turns): :meth:`FollowMe.flush` writes them.
        self.live_stale = False
        self.follow_me = FollowMe(self)
        self.moves = MoveCoalescer(self._apply_moves)
        self.layout = Layout.for_width(int(client.camera.image_width or 0))
        self.controls = Controls()
        self.arm: ArmScene | None = build_scene(client.scene)
        self.on_stage = False
        self.motion = MotionControls(self)
        self.simulation = SimulationControls(self)
        self.dh_table = DHTablePanel(self)
        self.exercise = self._new_exercise_panel()
        # The camera the labels are laid out for (app.gui.label_layout.CAMERA). A phone's
        # scene is a short strip (the top 40 % of the screen): closer, the arm fills it as
        # it fills a desktop's tall column.
        look_at = CAMERA.look_at
        closer = PHONE_CAMERA_DISTANCE if self.layout.phone else 1.0
        x, y, z = (a + closer * (p - a) for a, p in zip(look_at, CAMERA.position, strict=True))
        client.camera.position = (x, y, z)
        client.camera.look_at = look_at
        client.camera.up_direction = CAMERA.up
        # Built under the tab's lock: a control moved while the GUI is still being built
        # runs its callback once the build is over, on the complete handles.
        with self.lock:
            self.build_gui()
            self.refresh(static=True)

    # ---- what the panels read (app.gui.tab.Tab) -------------------------------------------
    @property
    def lang(self) -> str:
        return self.state.lang

    @property
    def revealed(self) -> frozenset[str]:
        return self.state.revealed

    @property
    def wide(self) -> bool:
        return self.layout.wide

    @property
    def phone(self) -> bool:
        return self.layout.phone

    def values(self) -> dict[str, Any]:
        """The panel values of the current state."""
        return panel_values(self.state)

    def geometry(self) -> SceneGeometry:
        """The scene of the current state."""
        return scene_of(self.state)

    # ---- building -------------------------------------------------------------------------
    def _new_exercise_panel(self) -> ExercisePanel:
        builders = {
            "cycle": self.motion.build_plots,
            "sim": self.simulation.build,
            "dh_table": self.dh_table.build,
        }
        return ExercisePanel(self, builders, self.state.theta3)

    def build_gui(self) -> None:
        extras = Extras(
            classroom=self.classroom_controls.build if self.classroom_controls else None,
            motion=self.motion.build_controls,
            exercise=lambda gui: self.exercise.build(gui, self.exercise.open),
        )
        self.controls = build_controls(
            self.client.gui,
            self.state,
            self,
            self.ranges,
            self.layout,
            student_mode=self.student_mode,
            frames_visible=self.frames_visible,
            open_folders=self.open_folders,
            extras=extras,
        )
        self.follow_me.remember_sliders()

    # ---- callbacks: read handles, update state, refresh (app.gui.controls.ControlEvents) --
    def slider_moved(self, group: str) -> None:
        """A slider of ``group`` moved (merged with the moves that arrive meanwhile)."""
        if not self.quiet:
            self.moves.moved(group)

    def _apply_moves(self, groups: set[str]) -> None:
        room = self.classroom
        with room.exploring() if room is not None else contextlib.nullcontext(), self.lock:
            changes = {group: self._read_sliders(group) for group in sorted(groups)}
            changed = {k: v for k, v in changes.items() if v != getattr(self.state, k)}
            if not changed:
                return
            self.state = self.state.with_(**changed)
            self.follow_me.catch_up_sliders()
            self.refresh(panels_first=True)
            self.follow_me.moved_by_user()

    def _read_sliders(self, group: str) -> tuple[float, ...]:
        """The four sliders of ``group`` (q, qd or qdd) in SI, each checked against its
        range; a bad value is put back in the slider and the tab is told."""
        current = getattr(self.state, group)
        values = []
        for k, handle in enumerate(self.controls.sliders(group)):
            if self.follow_me.untouched_while_behind(group, k, handle.value):
                # Not moved by the student, and behind the pose received since: that pose
                # (and the slider is brought up to it, see FollowMe.catch_up_sliders).
                values.append(current[k])
                continue
            lower, upper = self.ranges[group][k]
            checked = clamp(handle.value, lower, upper, to_display(k, current[k]))
            if checked.changed:
                with self.quiet():
                    handle.value = checked.value
                self._notify_clamped(str(handle.label), lower, upper, checked.value)
            values.append(to_si(k, checked.value))
        return tuple(values)

    def _notify_clamped(self, control: str, lower: float, upper: float, value: float) -> None:
        lang = self.state.lang
        self.client.add_notification(
            t("value_clamped_title", lang),
            t(
                "value_clamped",
                lang,
                control=control,
                lower=f"{lower:g}",
                upper=f"{upper:g}",
                value=f"{value:g}",
            ),
            color="yellow",
            auto_close_seconds=5.0,
        )

    def not_a_number(self, text: object) -> None:
        """The page says a field of this tab was left with text that is not a number (it
        put the field's value back): the guard's notice. Only this tab's own fields are
        named; anything else is ignored."""
        if not isinstance(text, str):
            return
        label = text.split("#", 1)[0][:80]
        c = self.controls
        fields = [*c.q, *c.qd, *c.qdd, *c.params.values()]
        if label not in {str(f.label) for f in fields}:
            return
        lang = self.state.lang
        self.client.add_notification(
            t("value_refused", lang),
            t("value_not_a_number", lang, control=label),
            color="yellow",
            auto_close_seconds=5.0,
        )

    def options_used(self, student_mode: object) -> None:
        self.open_folders.add("options")
        self.set_student_mode(bool(student_mode))

    def param_changed(self, name: str, factor: float, handle: Any) -> None:
        if self.quiet:
            return
        self.open_folders.add("masses")
        with self.lock:
            params = dict(self.state.params)
            params[name] = float(handle.value) / factor
            try:
                resolve_params(params)
            except ValueError as exc:
                self.client.add_notification(
                    t("value_refused", self.state.lang),
                    str(exc),
                    color="red",
                    auto_close_seconds=6.0,
                )
                previous = resolve_params(self.state.overrides())[name]
                with self.quiet():
                    handle.value = round(previous * factor, 6)
                return
            self.state = self.state.with_(params=params)
            self.refresh()

    def frame_toggled(self, index: int, visible: bool) -> None:
        self.open_folders.add("options")
        self.frames_visible[index] = visible
        if self.arm is not None:
            show_frames(self.arm, self.frames_visible)

    def preset(self, name: object) -> None:
        pose = PRESETS.get(name) if isinstance(name, str) else None
        if pose is not None:
            self.set_pose(pose)

    def address_told(self, text: object) -> None:
        """The page told its address (a reload, a bookmark, a reconnection): start there."""
        if not isinstance(text, str) or not text:
            return
        with self.lock:
            if text == self.address_applied:
                return
            self.address_applied = text
            read = address.read(text, self.state)
            if read.corrections:
                lang = read.state.lang
                self.client.add_notification(
                    t("address_corrected_title", lang),
                    t("address_corrected", lang, details="; ".join(read.corrections[:6])),
                    color="yellow",
                    auto_close_seconds=8.0,
                )
            language_changed = read.state.lang != self.state.lang
            self.reduced_motion = read.reduced_motion
            self.state = read.state
            self.exercise.open = read.tab
            self.exercise.theta3 = self.state.theta3
            self.exercise.show_theta3()
            if language_changed:
                self.rebuild()
                return
            self._write_sliders(self.state.q, self.state.qd, self.state.qdd)
            self.exercise.mark_stale()
            self.exercise.show(read.tab, notify=False)
            self.dh_table.load(read.dh)
            self.refresh(static=True)

    # ---- actions ----------------------------------------------------------------------------
    def set_pose(
        self,
        q: tuple[float, ...],
        qd: tuple[float, ...] | None = None,
        qdd: tuple[float, ...] | None = None,
    ) -> None:
        """Move to a pose chosen in this tab (a preset, the gizmo, the cycle)."""
        self.apply_pose(q, qd, qdd)
        self.follow_me.moved_by_user()

    def _write_sliders(
        self,
        q: tuple[float, ...],
        qd: tuple[float, ...] | None = None,
        qdd: tuple[float, ...] | None = None,
    ) -> dict[str, tuple[float, ...]]:
        """Write the sliders that differ (without their callbacks); the changes, by name."""
        changes: dict[str, tuple[float, ...]] = {}
        with self.quiet():
            for group, values in zip(GROUPS, (q, qd, qdd), strict=True):
                if values is None:
                    continue
                for i, handle in enumerate(self.controls.sliders(group)):
                    value = shown(to_display(i, values[i]), handle.step)
                    if handle.value != value:
                        handle.value = value
                    self.follow_me.written[(group, i)] = value
                changes[group] = tuple(values)
        return changes

    def apply_pose(
        self,
        q: tuple[float, ...],
        qd: tuple[float, ...] | None = None,
        qdd: tuple[float, ...] | None = None,
        live: bool = True,
    ) -> None:
        """Write the sliders, the state, and refresh once (one batch of messages: the
        sliders and the panels reach the browser together)."""
        with self.lock, self.client.atomic():
            changes = self._write_sliders(q, qd, qdd)
            self.state = self.state.with_(**changes)
            self.refresh(live=live)

    def reveal_here(self, question: str) -> None:
        with self.lock:
            self.state = self.state.with_(revealed=self.state.revealed | {question})
            self.refresh(static=True)

    def part_opened(self, part: str) -> None:
        """The student opened another part: the address says so."""
        with self.lock:
            self._write_status(self.values())

    # ---- classroom (app.classroom.Member), by follow-me ---------------------------------------
    def broadcast_pose(self) -> None:
        self.follow_me.broadcast_pose()

    def receive_pose(
        self, q: Joints, qd: Joints, qdd: Joints, readout: bool = True, live: bool = True
    ) -> None:
        self.follow_me.receive_pose(q, qd, qdd, readout=readout, live=live)

    def flush(self) -> None:
        self.follow_me.flush()

    def reveal(self, question: str) -> None:
        self.reveal_here(question)

    def classroom_changed(self) -> None:
        self.follow_me.classroom_changed()

    def reset_own(self) -> None:
        """This tab's Reset button: everything back to the start, student mode too."""
        with self.lock:
            self.state = StudentState(lang=self.state.lang)
            self.student_mode = False
            self.dh_table.clear()
            self.rebuild()
        self.follow_me.moved_by_user()

    def reset(self) -> None:
        """The instructor's "reset everyone": this tab back to q = 0, its student mode kept.
        A follower stops following, so that its arm (its own again), its numbers and its
        status all say q = 0, on its own; it can rejoin the instructor."""
        with self.lock:
            self.state = StudentState(lang=self.state.lang)
            self.follow_me.stale = False
            self.dh_table.clear()
            self.rebuild()
            room = self.classroom
            if room is not None and self.following and not room.is_instructor(self):
                room.set_following(self, False)  # the tab's own arm, at q = 0

    def set_language(self, lang: str) -> None:
        with self.lock:
            if lang == self.state.lang:
                return
            self.state = self.state.with_(lang=lang)
            self.rebuild()

    def dh_changed(self) -> None:
        """The DH table changed: the address follows."""
        with self.lock:
            self._write_status(self.values())

    def set_theta3(self, theta3: str) -> None:
        with self.lock:
            if theta3 == self.state.theta3 and theta3 == self.exercise.theta3:
                return  # the dropdown brought up to the state: nothing changed
            self.state = self.state.with_(theta3=theta3)
            self.exercise.theta3 = theta3
            self.refresh(static=True)

    def set_student_mode(self, on: bool) -> None:
        with self.lock:
            self.student_mode = on
            self.state = self.state.with_(revealed=frozenset())
            self.refresh(static=True)

    def rebuild(self) -> None:
        """Build the whole GUI again (after a change of language or a reset)."""
        self.client.gui.reset()
        open_part = self.exercise.open
        self.exercise = self._new_exercise_panel()
        self.exercise.open = open_part
        self.build_gui()
        if self.arm is not None:
            show_frames(self.arm, self.frames_visible)
        self.refresh(static=True)
        # The browser docks the new panel in the removed one's place and keeps that
        # column's width: size it again once the browser has docked it. A tab that opens
        # at an address in the other language rebuilds while the page is still mounting,
        # and docks later than half a second: size it again then too.
        panel = self.controls.panel
        if panel is not None and self.wide:
            for delay in PANEL_RESIZE_DELAYS_S:
                timer = threading.Timer(
                    delay, lambda: None if self.closed else panel.set_width(EXERCISE_PANEL_WIDTH)
                )
                timer.daemon = True
                timer.start()

    # ---- the one place the panels are written -------------------------------------------
    def _write_status(self, values: dict[str, Any]) -> None:
        status = self.controls.status
        if status is not None:
            status.content = render.status_html(
                values,
                address=address.write(self.state, self.exercise.open, tuple(self.dh_table.cells)),
                session=self.session_id,
            )

    def refresh(self, static: bool = False, live: bool = True, panels_first: bool = False) -> None:
        """Write the panels and the scene from the panel values of the state.

        Only the open part of the exercise is written, and only what changed. With
        ``live`` False the live matrices are not written (a follower's, between its turns:
        ``flush`` writes them later). With ``panels_first`` (a tab's own slider move) the
        panels leave in a websocket frame of their own, before the scene
        (:mod:`app.gui.panels_first`); otherwise both go in one batch."""
        if self.closed:
            return
        values = panel_values(self.state)
        write_live = static or live

        def panels() -> None:
            self._write_status(values)
            self.live_stale = not write_live
            self.exercise.write(values, live=write_live, answers=static)

        def scene() -> None:
            self.motion.snap_gizmo()
            self.motion.update_workspace()
            if self.arm is not None:
                apply_scene(self.arm, scene_of(self.state))
            self.dh_table.pose_changed()

        if panels_first:
            panels_then_scene(self.client, panels, scene)
        else:
            with self.client.atomic():
                panels()
                scene()
