"""One browser tab's SCARA Lab: its state, its controls, its panels and its scene.

Each tab gets a :class:`Session` built in ``on_client_connect`` with the tab's own
``client.gui`` and ``client.scene``, so no tab changes another's view. Callbacks
read their handles, update the state, call :func:`app.panels.panel_values` and
write the handles: nothing more.
"""

from __future__ import annotations

import math
import threading
import time
from dataclasses import dataclass, field
from functools import lru_cache
from typing import Any

import viser

from app.gui import render
from app.gui.check_panel import CheckControls
from app.gui.classroom import Classroom
from app.gui.classroom_panel import ClassroomControls
from app.gui.motion_panel import MotionControls
from app.gui.scene import (
    ArmScene,
    SceneGeometry,
    apply_scene,
    build_scene,
    scene_geometry,
    show_frames,
)
from app.gui.simulation_panel import SimulationControls
from app.gui.texts import answer_html, question_texts, words
from app.i18n import t
from app.panels import NEAR_SINGULAR_INDEX, panel_values
from app.state import StudentState
from models.evaluate import resolve_params
from models.robot import JOINTS, PARAMETERS

#: Shortest interval (s) between two writes of a follower's live matrices during follow-me.
FOLLOWER_PANEL_PERIOD = 0.25

#: Named poses (SI): the exercise's check, the reachable singularity, a typical pick.
PRESETS: dict[str, tuple[float, float, float, float]] = {
    "q = 0": (0.0, 0.0, 0.0, 0.0),
    "θ2 = 0 (singular)": (math.radians(30), 0.0, 0.100, 0.0),
    "pick": (math.radians(-35), math.radians(80), 0.150, math.radians(40)),
}

_QUESTION_TABS = {"1": "1 · MGD", "2": "2 · MCD", "3": "3 · Dynamique"}
_QUESTION_TABS_EN = {"1": "1 · Geometry", "2": "2 · Kinematics", "3": "3 · Dynamics"}


@lru_cache(maxsize=256)
def _geometry(state: StudentState) -> SceneGeometry:
    """The scene of a state, computed once for every tab that shows it (follow-me)."""
    values = panel_values(state)
    return scene_geometry(
        values["numbers"], values["status"], state.theta3, state.q, NEAR_SINGULAR_INDEX
    )


def _to_display(joint_index: int, value_si: float) -> float:
    """SI (rad, m) to what a person reads (degrees, millimetres)."""
    return value_si * 1000 if JOINTS[joint_index].kind == "prismatic" else math.degrees(value_si)


def _to_si(joint_index: int, value: float) -> float:
    return value / 1000 if JOINTS[joint_index].kind == "prismatic" else math.radians(value)


_JOINT_LABELS = ("θ1 (°)", "θ2 (°)", "d3 (mm)", "θ4 (°)")
_SPEED_LABELS = ("θ̇1 (°/s)", "θ̇2 (°/s)", "ḋ3 (mm/s)", "θ̇4 (°/s)")
_ACC_LABELS = ("θ̈1 (°/s²)", "θ̈2 (°/s²)", "d̈3 (mm/s²)", "θ̈4 (°/s²)")
_ACC_RANGE = (3000.0, 3000.0, 10000.0, 6000.0)  # in the display units above
# Parameters as people type them: lengths in mm, the rest SI.
_PARAM_DISPLAY: dict[str, tuple[str, float]] = {
    "m1": ("m1 (kg)", 1.0),
    "m2": ("m2 (kg)", 1.0),
    "m3": ("m3 (kg)", 1.0),
    "lG1": ("lG1 (mm)", 1000.0),
    "lG2": ("lG2 (mm)", 1000.0),
    "I4": ("I4 (kg·m²)", 1.0),
    "g": ("g (m/s²)", 1.0),
}


@dataclass
class Handles:
    """The GUI handles of one tab."""

    status: Any = None
    q: list[Any] = field(default_factory=list)
    qd: list[Any] = field(default_factory=list)
    qdd: list[Any] = field(default_factory=list)
    params: dict[str, Any] = field(default_factory=dict)
    frames: list[Any] = field(default_factory=list)
    live: dict[str, Any] = field(default_factory=dict)
    answer: dict[str, Any] = field(default_factory=dict)
    reveal: dict[str, Any] = field(default_factory=dict)
    student_mode: Any = None
    panel: Any = None


class Session:
    """The SCARA Lab of one browser tab."""

    def __init__(self, client: viser.ClientHandle, classroom: Classroom | None = None) -> None:
        self.client = client
        self.client_id = client.client_id
        self.classroom = classroom
        self.classroom_controls = ClassroomControls(self, classroom) if classroom else None
        self.following = True
        self.state = StudentState()
        self.student_mode = False
        self.frames_visible = [True] * 5
        self.lock = threading.RLock()
        self._quiet = False
        self._last_live = 0.0
        self._live_stale = False
        self.handles = Handles()
        self.arm: ArmScene = build_scene(client.scene)
        self.motion = MotionControls(self)
        self.simulation = SimulationControls(self)
        self._values: dict[str, Any] | None = None
        client.camera.position = (0.55, -1.05, 0.45)
        client.camera.look_at = (0.3, 0.0, -0.12)
        client.camera.up_direction = (0.0, 0.0, 1.0)
        self.build_gui()
        self.refresh(static=True)

    # ---- building -------------------------------------------------------------------------
    def build_gui(self) -> None:
        gui = self.client.gui
        lang = self.state.lang
        h = Handles()
        gui.configure_theme(
            show_share_button=False, control_width="medium", brand_color=(38, 110, 190)
        )
        gui.main_panel.dock_left()
        gui.main_panel.set_width(330)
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
            for i, (joint, label) in enumerate(zip(JOINTS, _JOINT_LABELS, strict=True)):
                lo, hi = _to_display(i, joint.lower), _to_display(i, joint.upper)
                step = 1.0 if joint.kind == "prismatic" else 0.5
                s = gui.add_slider(
                    label, min=lo, max=hi, step=step, initial_value=_to_display(i, self.state.q[i])
                )
                s.on_update(self._joint_callback("q", i))
                h.q.append(s)
        speeds = tuple(_to_display(i, j.max_speed) for i, j in enumerate(JOINTS))
        h.qd = self._rate_sliders(gui, "q̇", "qd", _SPEED_LABELS, speeds, expand=True)
        h.qdd = self._rate_sliders(gui, "q̈", "qdd", _ACC_LABELS, _ACC_RANGE, expand=False)
        self.motion.build_controls(gui)
        presets = gui.add_button_group("Poses", tuple(PRESETS))
        presets.on_click(lambda event: self.set_pose(PRESETS[event.target.value]))
        reset = gui.add_button("Reset" if lang == "en" else "Réinitialiser")
        reset.on_click(lambda _: self.reset())
        with gui.add_folder("Options", expand_by_default=False):
            h.student_mode = gui.add_checkbox(
                "Student mode" if lang == "en" else "Mode étudiant",
                self.student_mode,
                hint="Hide the answers until you ask for them"
                if lang == "en"
                else "Cacher les réponses jusqu'à ce que vous les demandiez",
            )
            h.student_mode.on_update(lambda _: self.set_student_mode(h.student_mode.value))
            for i in range(5):
                cb = gui.add_checkbox(f"R{i}", self.frames_visible[i])
                cb.on_update(self._frame_callback(i, cb))
                h.frames.append(cb)
        with gui.add_folder(
            t("illustrative", lang)[:40] + "…"
            if False
            else ("Masses (illustratives)" if lang == "fr" else "Masses (illustrative)"),
            expand_by_default=False,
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
        # The exercise, question by question, in a wide panel on the right.
        h.panel = gui.add_panel()
        texts = question_texts(lang)
        tabs = _QUESTION_TABS if lang == "fr" else _QUESTION_TABS_EN
        for part, questions in render.PARTS.items():
            with h.panel.add_tab(tabs[part]):
                for qid in questions:
                    gui.add_html(texts.get(qid, render.heading(qid)))
                    h.live[qid] = gui.add_html("")
                    if qid == "1a":
                        theta3 = gui.add_dropdown(
                            "θ3 (NB)",
                            ("0", "π/2"),
                            initial_value="0" if self.state.theta3 == "0" else "π/2",
                        )
                        theta3.on_update(self._theta3_callback(theta3))
                    h.reveal[qid] = gui.add_button(
                        ("Afficher la réponse " if lang == "fr" else "Show the answer ") + qid,
                        visible=False,
                    )
                    h.reveal[qid].on_click(self._reveal_callback(qid))
                    CheckControls(self).build(gui, qid)
                    h.answer[qid] = gui.add_html("")
        self.motion.build_plots(h.panel)
        self.simulation.build(h.panel)
        h.panel.dock_right()
        h.panel.set_width(640)
        self.handles = h

    def _rate_sliders(
        self,
        gui: viser.GuiApi,
        title: str,
        which: str,
        labels: tuple[str, ...],
        tops: tuple[float, ...],
        expand: bool,
    ) -> list[Any]:
        """A folder of four symmetric sliders (±top, display units) for q̇ or q̈."""
        handles = []
        with gui.add_folder(title, expand_by_default=expand):
            for i, (label, top) in enumerate(zip(labels, tops, strict=True)):
                s = gui.add_slider(
                    label,
                    min=-top,
                    max=top,
                    step=top / 200,
                    initial_value=_to_display(i, getattr(self.state, which)[i]),
                )
                s.on_update(self._joint_callback(which, i))
                handles.append(s)
        return handles

    # ---- callbacks: read handles, update state, refresh -----------------------------------
    def _joint_callback(self, which: str, i: int) -> Any:
        def callback(_: Any) -> None:
            if self._quiet:
                return
            with self.lock:
                handles = getattr(self.handles, which)
                values = tuple(_to_si(k, float(handles[k].value)) for k in range(4))
                self.state = self.state.with_(**{which: values})
                self.refresh()
                self._moved_by_user()

        return callback

    def _param_callback(self, name: str, factor: float, handle: Any) -> Any:
        def callback(_: Any) -> None:
            if self._quiet:
                return
            with self.lock:
                params = dict(self.state.params)
                params[name] = float(handle.value) / factor
                try:
                    resolve_params(params)
                except ValueError as exc:
                    self.client.add_notification(
                        "Valeur refusée" if self.state.lang == "fr" else "Value refused",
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

    def _frame_callback(self, i: int, handle: Any) -> Any:
        def callback(_: Any) -> None:
            self.frames_visible[i] = bool(handle.value)
            show_frames(self.arm, self.frames_visible)

        return callback

    def _theta3_callback(self, handle: Any) -> Any:
        def callback(_: Any) -> None:
            self.set_theta3("0" if handle.value == "0" else "pi/2")

        return callback

    def _reveal_callback(self, qid: str) -> Any:
        def callback(_: Any) -> None:
            with self.lock:
                self.state = self.state.with_(revealed=self.state.revealed | {qid})
                self.refresh(static=True)

        return callback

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

    def _apply_pose(
        self,
        q: tuple[float, ...],
        qd: tuple[float, ...] | None = None,
        qdd: tuple[float, ...] | None = None,
        throttle: float = 0.0,
    ) -> None:
        """Write the sliders (without their callbacks), the state, and refresh once."""
        with self.lock:
            changes: dict[str, tuple[float, ...]] = {}
            self._quiet = True
            try:
                for name, values in (("q", q), ("qd", qd), ("qdd", qdd)):
                    if values is None:
                        continue
                    for i, handle in enumerate(getattr(self.handles, name)):
                        shown = round(_to_display(i, values[i]), 6)
                        if handle.value != shown:
                            handle.value = shown
                    changes[name] = tuple(values)
            finally:
                self._quiet = False
            self.state = self.state.with_(**changes)
            self.refresh(throttle=throttle)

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

    def receive_pose(
        self, q: tuple[float, ...], qd: tuple[float, ...], qdd: tuple[float, ...]
    ) -> None:
        """The instructor's pose, for a following student: the scene, sliders and readout
        at once, the live matrices at most every :data:`FOLLOWER_PANEL_PERIOD` s (the
        classroom flushes the last pose when the instructor pauses)."""
        self._apply_pose(q, qd, qdd, throttle=FOLLOWER_PANEL_PERIOD)

    def flush(self) -> None:
        """Write the live panels if a throttled refresh left them behind."""
        with self.lock:
            if self._live_stale:
                self.refresh()

    def reveal(self, question: str) -> None:
        with self.lock:
            self.state = self.state.with_(revealed=self.state.revealed | {question})
            self.refresh(static=True)

    def classroom_changed(self) -> None:
        with self.lock:
            if self.classroom_controls is not None:
                self.classroom_controls.update()

    def reset(self) -> None:
        with self.lock:
            lang = self.state.lang
            self.state = StudentState(lang=lang)
            self.student_mode = False
            self.rebuild()

    def set_language(self, lang: str) -> None:
        with self.lock:
            if lang == self.state.lang:
                return
            self.state = self.state.with_(lang=lang)
            self.rebuild()

    def set_theta3(self, theta3: str) -> None:
        with self.lock:
            self.state = self.state.with_(theta3=theta3)
            self.refresh(static=True)

    def set_student_mode(self, on: bool) -> None:
        with self.lock:
            self.student_mode = on
            self.state = self.state.with_(revealed=frozenset())
            self.refresh(static=True)

    def rebuild(self) -> None:
        """Build the whole GUI again (after a change of language or a reset)."""
        self.client.gui.reset()
        self.build_gui()
        show_frames(self.arm, self.frames_visible)
        self.refresh(static=True)
        # The browser docks the new panel in the removed one's place and keeps that
        # column's width: size it again once the browser has docked it.
        panel = self.handles.panel
        timer = threading.Timer(0.5, lambda: panel.set_width(640))
        timer.daemon = True
        timer.start()

    # ---- the one place the panels are written -------------------------------------------
    def values(self) -> dict[str, Any]:
        """The panel values of the current state."""
        return panel_values(self.state)

    def refresh(self, static: bool = False, throttle: float = 0.0) -> None:
        """Write every panel and the scene from the panel values of the state.

        With ``throttle`` > 0 the live matrices are written only if that long has passed
        since they last were (``flush`` writes them later)."""
        values = panel_values(self.state)
        h = self.handles
        now = time.monotonic()
        write_live = static or throttle <= 0 or now - self._last_live >= throttle
        with self.client.atomic():
            h.status.content = render.status_html(values)
            if write_live:
                self._last_live = now
                self._live_stale = False
                live_title = words(self.state.lang)["live"]
                for qid, handle in h.live.items():
                    block = render.live_html(qid, values)
                    handle.content = render.heading(live_title) + block if block else ""
            else:
                self._live_stale = True
            if static:
                self._write_answers(values)
            self.motion.snap_gizmo()
            self.motion.update_workspace()
            apply_scene(self.arm, _geometry(self.state))

    def _write_answers(self, values: dict[str, Any]) -> None:
        lang = self.state.lang
        for qid, handle in self.handles.answer.items():
            hidden = self.student_mode and qid not in self.state.revealed
            self.handles.reveal[qid].visible = hidden
            if hidden:
                handle.content = ""
                continue
            handle.content = answer_html(qid, lang, values)


def install(server: viser.ViserServer, classroom: Classroom | None = None) -> dict[int, Session]:
    """Give every browser tab that connects its own :class:`Session` (in ``classroom``).

    viser runs the connect and disconnect callbacks as separate jobs, so a tab that
    closes while its session is being built may be "disconnected" before it has joined:
    it is remembered as gone and never joins."""
    sessions: dict[int, Session] = {}
    gone: set[int] = set()
    lock = threading.Lock()
    server.gui.configure_theme(show_share_button=False)

    @server.on_client_connect
    def _(client: viser.ClientHandle) -> None:
        session = Session(client, classroom)
        with lock:
            if client.client_id in gone:
                gone.discard(client.client_id)
                return
            sessions[client.client_id] = session
            if classroom is not None:
                classroom.join(session)

    @server.on_client_disconnect
    def _(client: viser.ClientHandle) -> None:
        with lock:
            if sessions.pop(client.client_id, None) is None:
                gone.add(client.client_id)
            if classroom is not None:
                classroom.leave(client.client_id)

    return sessions
