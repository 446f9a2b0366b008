"""One browser tab's SCARA Lab: its state, its controls, its panels and its scene.

Each tab gets a :class:`Session` built in ``on_client_connect`` with the tab's own
``client.gui`` and ``client.scene``, so no tab changes another's view. Callbacks
read their handles, update the state, call :func:`app.values.panels.panel_values` and
write the handles: nothing more.

A tab is kept light: only the open part of the exercise is built and written
(:mod:`app.gui.exercise_panel`), a handle is written only when its content changed,
the scene sends only the nodes that moved, and moves that arrive faster than the tab
can be refreshed are merged (the latest pose wins; none is queued). A student who
follows the instructor sees the classroom's one shared arm (:mod:`app.gui.stage`),
drawn once for the whole class, and only their readout and sliders are written.
"""

from __future__ import annotations

import contextlib
import math
import sys
import threading
import time
import warnings
from dataclasses import dataclass, field
from functools import lru_cache
from typing import Any

import viser

from app.check import Checker, check_answer
from app.classroom import Classroom
from app.gui.classroom_panel import ClassroomControls
from app.gui.exercise_panel import ExercisePanel
from app.gui.guard import clamp, drop_misfit_values
from app.gui.motion_panel import MotionControls
from app.gui.panels_first import panels_then_scene
from app.gui.scene import (
    ArmScene,
    SceneGeometry,
    apply_scene,
    build_scene,
    scene_geometry,
    show_frames,
)
from app.gui.simulation_panel import SimulationControls
from app.gui.stage import Stage
from app.html import render
from app.i18n import t
from app.instructor.key_page import key_link_html
from app.server.relay import Facts, close_connection, facts_of
from app.values import address
from app.values.panels import NEAR_SINGULAR_INDEX, panel_values
from app.values.state import StudentState
from models.derivation.robot import JOINTS, PARAMETERS
from models.numeric.evaluate import resolve_params

#: Width (px) of the browser's canvas at connection below which the exercise goes into the
#: one control panel (phones, tablets), instead of a wide panel of its own on the right.
WIDE_LAYOUT_MIN_WIDTH = 1280
#: Below this width (px) the page is a phone's: viser's own bottom sheet holds both panels.
PHONE_LAYOUT_MAX_WIDTH = 700
EXERCISE_PANEL_WIDTH = 640
CONTROL_PANEL_WIDTH = 330
#: The label of the hidden text input by which the page tells its address (address.js).
ADDRESS_CHANNEL = "scara-lab-address"
#: The label of the hidden text input by which the page names a number field left with text
#: that is not a number (number_guard.js).
INVALID_CHANNEL = "scara-lab-invalid"

#: Named poses (SI), by the content/ui.toml key of their button: the exercise's check,
#: the reachable singularity, a typical pick.
PRESETS: dict[str, tuple[float, float, float, float]] = {
    "preset_zero": (0.0, 0.0, 0.0, 0.0),
    "preset_singular": (math.radians(30), 0.0, 0.100, 0.0),
    "preset_pick": (math.radians(-35), math.radians(80), 0.150, math.radians(40)),
}

_JOINT_LABELS = ("θ1 (°)", "θ2 (°)", "d3 (mm)", "θ4 (°)")
_SPEED_LABELS = ("θ̇1 (°/s)", "θ̇2 (°/s)", "ḋ3 (mm/s)", "θ̇4 (°/s)")
_ACC_LABELS = ("θ̈1 (°/s²)", "θ̈2 (°/s²)", "d̈3 (mm/s²)", "θ̈4 (°/s²)")
# Parameters as people type them: lengths in mm, the rest SI.
_PARAM_DISPLAY: dict[str, tuple[str, float]] = {
    "m1": ("m1 (kg)", 1.0),
    "m2": ("m2 (kg)", 1.0),
    "m3": ("m3 (kg)", 1.0),
    # ℓ, not l: in the panel's sans-serif font "lG1" reads as "IG1".
    "lG1": ("ℓG1 (mm)", 1000.0),
    "lG2": ("ℓG2 (mm)", 1000.0),
    "I4": ("I4 (kg·m²)", 1.0),
    "g": ("g (m/s²)", 1.0),
}

_to_display = address.to_display
_to_si = address.to_si


def slider_step(which: str, i: int, top: float) -> float:
    """The step of slider ``i`` of ``which`` (q, qd, qdd) whose range reaches ``top``: half a
    degree for an angle of q, a tenth of a millimetre for d3 (the readout's precision: a
    pose reached by the gizmo reads the same in the slider); for q̇ and q̈ a round number
    near 1/200 of the range (1, 2 or 5 times a power of ten)."""
    if which == "q":
        return 0.1 if JOINTS[i].kind == "prismatic" else 0.5
    rough = top / 200
    power = 10 ** math.floor(math.log10(rough))
    return next(m * power for m in (1, 2, 5, 10) if m * power >= rough * 0.7)


def shown(value: float, step: float) -> float:
    """``value`` as a slider of that step shows it: rounded to the step's decimals (no
    "30.0000000", no "−0")."""
    text = f"{step:g}"
    decimals = len(text.split(".")[1]) if "." in text else 0
    return round(float(value), decimals) + 0.0


@lru_cache(maxsize=256)
def _geometry(state: StudentState) -> SceneGeometry:
    """The scene of a state, computed once for every tab that shows it."""
    values = panel_values(state)
    return scene_geometry(
        values["numbers"], values["status"], state.theta3, state.q, NEAR_SINGULAR_INDEX, state.lang
    )


@dataclass
class Handles:
    """The GUI handles of one tab's control panel."""

    status: viser.GuiHtmlHandle | None = None
    q: list[viser.GuiSliderHandle[float]] = field(default_factory=list)
    qd: list[viser.GuiSliderHandle[float]] = field(default_factory=list)
    qdd: list[viser.GuiSliderHandle[float]] = field(default_factory=list)
    params: dict[str, viser.GuiNumberHandle[float]] = field(default_factory=dict)
    frames: list[viser.GuiCheckboxHandle] = field(default_factory=list)
    student_mode: viser.GuiCheckboxHandle | None = None
    panel: viser.PanelHandle | None = None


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
        #: The tab closed: nothing is written to it any more (see :func:`install`).
        self.closed = False
        self.state = StudentState()
        self.student_mode = False
        self.frames_visible = [True] * 5
        #: Folders the student worked in: still open when the GUI is built again (a change
        #: of language), since the browser does not tell which folders are open.
        self.open_folders: set[str] = set()
        self.lock = threading.RLock()
        self.ranges = address.display_ranges()
        self._quiet = False
        self._live_stale = False
        #: A pose received while following that the readout and sliders do not show yet.
        self._follow_stale = False
        #: The value last written into each slider, by (q|qd|qdd, index): a slider that
        #: still shows it was not moved by the student.
        self._written: dict[tuple[str, int], float] = {}
        # Moves merged while a refresh runs (the latest wins): see _schedule.
        self._merge_lock = threading.Lock()
        self._refreshing = False
        self._dirty: set[str] = set()
        width = int(client.camera.image_width or 0)
        self.wide = width >= WIDE_LAYOUT_MIN_WIDTH
        self.phone = 0 < width < PHONE_LAYOUT_MAX_WIDTH
        self.handles = Handles()
        self.arm: ArmScene | None = build_scene(client.scene)
        self.on_stage = False
        self.motion = MotionControls(self)
        self.simulation = SimulationControls(self)
        self.exercise = self._new_exercise_panel()
        client.camera.position = (0.55, -1.05, 0.45)
        client.camera.look_at = (0.3, 0.0, -0.12)
        client.camera.up_direction = (0.0, 0.0, 1.0)
        # Built under the tab's lock: a control moved while the GUI is still being built
        # runs its callback once the build is over, on the complete handles.
        with self.lock:
            self.build_gui()
            self.refresh(static=True)

    # ---- what the exercise panel reads (app.gui.exercise_panel.Tab) ----------------------
    @property
    def lang(self) -> str:
        return self.state.lang

    @property
    def revealed(self) -> frozenset[str]:
        return self.state.revealed

    def values(self) -> dict[str, Any]:
        """The panel values of the current state."""
        return panel_values(self.state)

    # ---- building -------------------------------------------------------------------------
    def _new_exercise_panel(self) -> ExercisePanel:
        builders = {"cycle": self.motion.build_plots, "sim": self.simulation.build}
        return ExercisePanel(self, builders, self.state.theta3)

    def build_gui(self) -> None:
        gui = self.client.gui
        lang = self.state.lang
        h = Handles()
        gui.configure_theme(
            show_share_button=False, control_width="medium", brand_color=(38, 110, 190)
        )
        if not self.phone:  # a phone keeps viser's own layout: a bottom sheet
            gui.main_panel.dock_left()
            gui.main_panel.set_width(CONTROL_PANEL_WIDTH)
        gui.add_markdown("**SCARA Lab** — Adept Cobra i600")
        if self.classroom_controls is not None:
            self.classroom_controls.build()
        language = gui.add_dropdown(
            "Langue / Language",
            ("Français", "English"),
            initial_value="Français" if lang == "fr" else "English",
        )
        language.on_update(
            lambda _: self.set_language("fr" if language.value == "Français" else "en")
        )
        h.status = gui.add_html("")
        with gui.add_folder("q  (θ1, θ2, d3, θ4)"):
            for i, label in enumerate(_JOINT_LABELS):
                lo, hi = self.ranges["q"][i]
                step = slider_step("q", i, hi)
                value = shown(_to_display(i, self.state.q[i]), step)
                s = gui.add_slider(label, min=lo, max=hi, step=step, initial_value=value)
                s.on_update(self._joint_callback("q"))
                h.q.append(s)
        h.qd = self._rate_sliders(gui, "q̇", "qd", _SPEED_LABELS, expand=True)
        h.qdd = self._rate_sliders(gui, "q̈", "qdd", _ACC_LABELS, expand=False)
        self.motion.build_controls(gui)
        preset_keys = {t(key, lang): key for key in PRESETS}
        presets = gui.add_button_group("Poses", tuple(preset_keys))
        presets.on_click(lambda event: self._preset(preset_keys.get(event.target.value)))
        reset = gui.add_button(t("reset", lang))
        reset.on_click(lambda _: self.reset_own())
        with gui.add_folder("Options", expand_by_default="options" in self.open_folders):
            student_mode = gui.add_checkbox(
                t("student_mode", lang), self.student_mode, hint=t("student_mode_hint", lang)
            )
            student_mode.on_update(lambda _: self._options_used(student_mode.value))
            h.student_mode = student_mode
            gui.add_html(key_link_html(lang))  # the printable corrected key
            for i in range(5):
                cb = gui.add_checkbox(f"R{i}", self.frames_visible[i])
                cb.on_update(self._frame_callback(i, cb))
                h.frames.append(cb)
        with gui.add_folder(t("legend_folder", lang), expand_by_default=False):
            gui.add_html(render.legend_html(lang))
        with gui.add_folder(
            t("masses_folder", lang), expand_by_default="masses" in self.open_folders
        ):
            gui.add_markdown(t("illustrative", lang))
            resolved = resolve_params(dict(self.state.params) or None)
            for name, (label, factor) in _PARAM_DISPLAY.items():
                spec = PARAMETERS[name]
                num = gui.add_number(
                    label,
                    initial_value=round(resolved[name] * factor, 6),
                    min=spec.minimum * factor,
                    max=spec.maximum * factor,
                    step=0.001,
                    hint=spec.description,
                )
                num.on_update(self._param_callback(name, factor, num))
                h.params[name] = num
        channel = gui.add_text(ADDRESS_CHANNEL, "")
        channel.on_update(lambda _: self._address_told(channel.value))
        invalid = gui.add_text(INVALID_CHANNEL, "")
        invalid.on_update(lambda _: self._not_a_number(invalid.value))
        # The exercise, part by part, in a panel of its own: on a wide screen a wide column
        # on the right; on a tablet below the controls in the one left column (the scene
        # keeps most of the screen); a phone shows both as sections of its bottom sheet.
        h.panel = gui.add_panel()
        with h.panel.add_tab(t("exercise_panel", lang)):
            self.exercise.build(gui, self.exercise.open)
        if self.wide:
            h.panel.dock_right()
            h.panel.set_width(EXERCISE_PANEL_WIDTH)
        elif not self.phone:
            h.panel.dock_below(gui.main_panel)
        else:
            h.panel.expand()  # its section of the bottom sheet, open
        self.handles = h
        self._written = {
            (name, i): handle.value
            for name in ("q", "qd", "qdd")
            for i, handle in enumerate(getattr(h, name))
        }

    def _rate_sliders(
        self,
        gui: viser.GuiApi,
        title: str,
        which: str,
        labels: tuple[str, ...],
        expand: bool,
    ) -> list[viser.GuiSliderHandle[float]]:
        """A folder of four symmetric sliders (display units) for q̇ or q̈."""
        handles = []
        with gui.add_folder(title, expand_by_default=expand):
            for i, label in enumerate(labels):
                lo, hi = self.ranges[which][i]
                step = slider_step(which, i, hi)
                s = gui.add_slider(
                    label,
                    min=lo,
                    max=hi,
                    step=step,
                    initial_value=shown(_to_display(i, getattr(self.state, which)[i]), step),
                )
                s.on_update(self._joint_callback(which))
                handles.append(s)
        return handles

    # ---- callbacks: read handles, update state, refresh -----------------------------------
    def _joint_callback(self, which: str) -> Any:
        def callback(_: Any) -> None:
            if not self._quiet:
                self._schedule(which)

        return callback

    def _schedule(self, which: str) -> None:
        """A slider of ``which`` moved. One thread at a time refreshes this tab; a move that
        arrives meanwhile is merged into the next refresh (the sliders' latest values), so
        moves never queue up behind a slow refresh."""
        with self._merge_lock:
            self._dirty.add(which)
            if self._refreshing:
                return
            self._refreshing = True
        room = self.classroom
        try:
            while True:
                with self._merge_lock:
                    dirty, self._dirty = self._dirty, set()
                    if not dirty:
                        self._refreshing = False
                        return
                with room.exploring() if room is not None else contextlib.nullcontext(), self.lock:
                    changes = {name: self._read_sliders(name) for name in sorted(dirty)}
                    changed = {k: v for k, v in changes.items() if v != getattr(self.state, k)}
                    if not changed:
                        continue
                    self.state = self.state.with_(**changed)
                    self._catch_up_sliders()
                    self.refresh(panels_first=True)
                    self._moved_by_user()
        except BaseException:
            with self._merge_lock:
                self._refreshing = False
            raise

    def _read_sliders(self, which: str) -> tuple[float, ...]:
        """The four sliders of ``which`` (q, qd or qdd) in SI, each checked against its
        range; a bad value is put back in the slider and the tab is told."""
        handles = getattr(self.handles, which)
        current = getattr(self.state, which)
        values = []
        for k, handle in enumerate(handles):
            if self._follow_stale and handle.value == self._written.get((which, k)):
                # Not moved by the student, and behind the pose received since: that pose
                # (and the slider is brought up to it, see _catch_up_sliders).
                values.append(current[k])
                continue
            lower, upper = self.ranges[which][k]
            checked = clamp(handle.value, lower, upper, _to_display(k, current[k]))
            if checked.changed:
                self._quiet = True
                try:
                    handle.value = checked.value
                finally:
                    self._quiet = False
                self._notify_clamped(str(handle.label), lower, upper, checked.value)
            values.append(_to_si(k, checked.value))
        return tuple(values)

    def _catch_up_sliders(self) -> None:
        """The student moved while following: the sliders they did not touch, still at an
        earlier pose of the instructor, are put at the pose they now start from."""
        if not self._follow_stale:
            return
        s = self.state
        self._quiet = True
        try:
            for which in ("q", "qd", "qdd"):
                values = getattr(s, which)
                for k, handle in enumerate(getattr(self.handles, which)):
                    if handle.value == self._written.get((which, k)):
                        value = shown(_to_display(k, values[k]), handle.step)
                        handle.value = value
                        self._written[(which, k)] = value
        finally:
            self._quiet = False
        self._follow_stale = False

    def _not_a_number(self, text: object) -> None:
        """The page says a field of this tab was left with text that is not a number (it
        put the field's value back): the guard's notice. Only this tab's own fields are
        named; anything else is ignored."""
        if not isinstance(text, str):
            return
        label = text.split("#", 1)[0][:80]
        h = self.handles
        fields = [*h.q, *h.qd, *h.qdd, *h.params.values()]
        if label not in {str(f.label) for f in fields}:
            return
        lang = self.state.lang
        self.client.add_notification(
            t("value_refused", lang),
            t("value_not_a_number", lang, control=label),
            color="yellow",
            auto_close_seconds=5.0,
        )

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

    def _options_used(self, student_mode: object) -> None:
        self.open_folders.add("options")
        self.set_student_mode(bool(student_mode))

    def _param_callback(self, name: str, factor: float, handle: Any) -> Any:
        def callback(_: Any) -> None:
            if self._quiet:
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
                    previous = resolve_params(dict(self.state.params) or None)[name]
                    self._quiet = True
                    handle.value = round(previous * factor, 6)
                    self._quiet = False
                    return
                self.state = self.state.with_(params=params)
                self.refresh()

        return callback

    def _frame_callback(self, i: int, handle: viser.GuiCheckboxHandle) -> Any:
        def callback(_: Any) -> None:
            self.open_folders.add("options")
            self.frames_visible[i] = bool(handle.value)
            if self.arm is not None:
                show_frames(self.arm, self.frames_visible)

        return callback

    def _preset(self, name: object) -> None:
        pose = PRESETS.get(name) if isinstance(name, str) else None
        if pose is not None:
            self.set_pose(pose)

    def _address_told(self, text: object) -> None:
        """The page told its address (a reload, a bookmark, a reconnection): start there."""
        if not isinstance(text, str) or not text:
            return
        with self.lock:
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
            self.refresh(static=True)

    # ---- actions ----------------------------------------------------------------------------
    def set_pose(
        self,
        q: tuple[float, ...],
        qd: tuple[float, ...] | None = None,
        qdd: tuple[float, ...] | None = None,
    ) -> None:
        """Move to a pose chosen in this tab (a preset, the gizmo, the cycle)."""
        self._apply_pose(q, qd, qdd)
        self._moved_by_user()

    def _write_sliders(
        self,
        q: tuple[float, ...],
        qd: tuple[float, ...] | None = None,
        qdd: tuple[float, ...] | None = None,
    ) -> dict[str, tuple[float, ...]]:
        """Write the sliders that differ (without their callbacks); the changes, by name."""
        changes: dict[str, tuple[float, ...]] = {}
        self._quiet = True
        try:
            for name, values in (("q", q), ("qd", qd), ("qdd", qdd)):
                if values is None:
                    continue
                for i, handle in enumerate(getattr(self.handles, name)):
                    value = shown(_to_display(i, values[i]), handle.step)
                    if handle.value != value:
                        handle.value = value
                    self._written[(name, i)] = value
                changes[name] = tuple(values)
        finally:
            self._quiet = False
        return changes

    def _apply_pose(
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

    # ---- classroom --------------------------------------------------------------------------
    def _moved_by_user(self) -> None:
        """The user moved: the instructor broadcasts; a following student leaves."""
        if self.classroom is None:
            return
        if self.classroom.is_instructor(self):
            s = self.state
            self.classroom.instructor_moved(self, s.q, s.qd, s.qdd)
        elif self.classroom.follow and self.following:
            self.classroom.set_following(self, False)

    def broadcast_pose(self) -> None:
        """Send this (instructor's) tab's pose to the followers now (follow-me just began)."""
        if self.classroom is not None and self.classroom.is_instructor(self):
            s = self.state
            self.classroom.instructor_moved(self, s.q, s.qd, s.qdd)

    def receive_pose(
        self,
        q: tuple[float, ...],
        qd: tuple[float, ...],
        qdd: tuple[float, ...],
        readout: bool = True,
        live: bool = True,
    ) -> None:
        """The instructor's pose, for a following student. The arm is the class's shared
        one; the classroom says whether this pose is also written into the sliders and the
        readout (``readout``) and the live matrices (``live``): in a large class, each
        follower's are written every few poses, in turn (:mod:`app.classroom`). What is not
        written is kept, and written when the instructor pauses (:meth:`flush`)."""
        with self.lock:
            if self.closed:
                return
            if not readout:
                self.state = self.state.with_(q=tuple(q), qd=tuple(qd), qdd=tuple(qdd))
                self._follow_stale = True
                return
            self._apply_pose(q, qd, qdd, live=live)
            self._follow_stale = False

    def flush(self) -> None:
        """Write what the last poses left behind: the sliders, the readout, the live
        panels."""
        with self.lock:
            if self.closed:
                return
            if self._follow_stale:
                s = self.state
                self._apply_pose(s.q, s.qd, s.qdd)
                self._follow_stale = False
            elif self._live_stale:
                self.refresh()

    def reveal(self, question: str) -> None:
        self.reveal_here(question)

    def classroom_changed(self) -> None:
        with self.lock:
            if self.closed:
                return
            if self.classroom_controls is not None:
                self.classroom_controls.update()
            on_stage = self._should_use_stage()
            if not on_stage and self._follow_stale:  # no longer following: show the last pose
                self.flush()
            self._use_stage(on_stage)

    def _should_use_stage(self) -> bool:
        room = self.classroom
        return (
            self.stage is not None
            and room is not None
            and room.follow
            and self.following
            and not room.is_instructor(self)
        )

    def _use_stage(self, on: bool) -> None:
        """Show the class's shared arm (following) or this tab's own (exploring)."""
        if on == self.on_stage:
            return
        self.on_stage = on
        if on:
            if self.arm is not None:  # this tab's variant goes: the shared one shows through
                self.arm.frames[0].remove()
                for node in (
                    self.arm.velocity,
                    self.arm.omega,
                    self.arm.ellipse,
                    self.arm.singular_label,
                ):
                    node.remove()
                self.arm = None
        else:
            self.arm = build_scene(self.client.scene)
            show_frames(self.arm, self.frames_visible)
            apply_scene(self.arm, _geometry(self.state))

    def reset_own(self) -> None:
        """This tab's Reset button: everything back to the start, student mode too."""
        with self.lock:
            self.state = StudentState(lang=self.state.lang)
            self.student_mode = False
            self.rebuild()
        self._moved_by_user()

    def reset(self) -> None:
        """The instructor's "reset everyone": this tab back to q = 0, its student mode kept.
        A follower stops following, so that its arm (its own again), its numbers and its
        status all say q = 0, on its own; it can rejoin the instructor."""
        with self.lock:
            self.state = StudentState(lang=self.state.lang)
            self._follow_stale = False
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
        # column's width: size it again once the browser has docked it.
        panel = self.handles.panel
        if panel is not None and self.wide:
            timer = threading.Timer(
                0.5, lambda: None if self.closed else panel.set_width(EXERCISE_PANEL_WIDTH)
            )
            timer.daemon = True
            timer.start()

    # ---- the one place the panels are written -------------------------------------------
    def _write_status(self, values: dict[str, Any]) -> None:
        status = self.handles.status
        if status is not None:
            status.content = render.status_html(
                values,
                address=address.write(self.state, self.exercise.open),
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
            self._live_stale = not write_live
            self.exercise.write(values, live=write_live, answers=static)

        def scene() -> None:
            self.motion.snap_gizmo()
            self.motion.update_workspace()
            if self.arm is not None:
                apply_scene(self.arm, _geometry(self.state))

        if panels_first:
            panels_then_scene(self.client, panels, scene)
        else:
            with self.client.atomic():
                panels()
                scene()


_DROPPED: set[str] = set()


def _dropped_once(label: str) -> None:
    """Log the first value dropped for each control (a hostile tab sends many)."""
    if label not in _DROPPED and len(_DROPPED) < 64:
        _DROPPED.add(label)
        print(f"scara-lab: dropped a GUI value that does not fit {label[:40]!r}", file=sys.stderr)


def install(
    server: viser.ViserServer,
    classroom: Classroom | None = None,
    relay_secret: str | None = None,
    checker: Checker = check_answer,
) -> dict[int, Session]:
    """Give every browser tab that connects its own :class:`Session` (in ``classroom``).

    With ``relay_secret``, a connection that did not come through the relay (someone on
    this machine talking to viser's private port) is closed, and a tab whose handshake
    carried the private instructor link's cookie is the instructor at once.

    viser runs the connect and disconnect callbacks as separate jobs, so a tab that
    closes while its session is being built may be "disconnected" before it has joined:
    it is remembered as gone and never joins."""
    sessions: dict[int, Session] = {}
    gone: set[int] = set()
    # A callback of a tab that is running as the tab closes may still write once (a slider
    # move, a classroom round already under way): viser drops that write and warns. The
    # writes that can be stopped are (Session.closed); the rest are harmless.
    warnings.filterwarnings("ignore", message=r"Queued a \w+ on a closed connection")
    lock = threading.Lock()
    server.gui.configure_theme(show_share_button=False)
    loop = server._event_loop  # type: ignore[attr-defined]
    stage = Stage(server.scene, _geometry, loop) if classroom is not None else None
    if classroom is not None and stage is not None:
        classroom.stage = stage
    boot_id = f"{time.time_ns():x}"

    @server.on_client_connect
    def _(client: viser.ClientHandle) -> None:
        facts = facts_of(server, client.client_id, relay_secret)
        if not facts.relayed:
            close_connection(server, client.client_id)
            return
        # A value that cannot be its control's (a string for a slider) never reaches viser.
        drop_misfit_values(client.gui, _dropped_once)
        session = Session(client, classroom, facts, stage, boot_id, checker)
        with lock:
            if client.client_id in gone:
                gone.discard(client.client_id)
                return
            sessions[client.client_id] = session
            if classroom is not None:
                classroom.join(session)
                if facts.instructor:
                    classroom.grant(session)

    @server.on_client_disconnect
    def _(client: viser.ClientHandle) -> None:
        with lock:
            session = sessions.pop(client.client_id, None)
            if session is None:
                gone.add(client.client_id)
            else:
                session.closed = True  # its refreshes, timers and the class stop writing
            if classroom is not None:
                classroom.leave(client.client_id)

    return sessions
