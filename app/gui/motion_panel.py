"""Motion in one tab: a gizmo at E solved by the inverse model, the workspace at E's
height coloured by |det J|, and the pick-and-place cycle played, paused and scrubbed,
with its plots. Values come from :mod:`app.values.motion`; this module only draws them."""

from __future__ import annotations

import math
import time
from collections.abc import Sequence
from typing import TYPE_CHECKING, Any

import numpy as np
import viser
import viser.transforms as vtf

from app.gui.guard import finite, one_of
from app.gui.player import Player, Plays, add_timeline
from app.gui.plots import Curve, per_joint, time_plot
from app.gui.quiet import Quiet
from app.html.style import BAD, JOINT_COLOURS, NEUTRAL, TAU_COLOUR, TERM_COLOURS
from app.i18n import t, table
from app.values.motion import cycle_state, cycle_values, gizmo_target, workspace_values
from app.values.units import JOINT_LABELS, SPEED_LABELS, TAU_LABELS, TAU_TERM_SYMBOLS
from models.motion.inverse_geometric_model import ELBOWS

if TYPE_CHECKING:
    from app.gui.tab import Tab

_WORDS = "motion"  # interface strings: content/ui.toml, keys motion_*


_SPEEDS = {"×0.1": 0.1, "×0.25": 0.25, "×1": 1.0}


class MotionControls(Plays):
    """The motion controls, scene nodes and plots of one tab."""

    def __init__(self, session: Tab) -> None:
        self.session = session
        self.h: dict[str, Any] = {}
        self._dragging = False
        self.quiet = Quiet()
        self._cycle_times: dict[tuple[tuple[str, float], ...], float] = {}
        self.player = Player(
            "cycle",
            duration=self.cycle_time,
            show=self._go_to,
            write_time=self._write_time,
            speed=self._speed,
            loop=True,
            quiet=self.quiet,
        )
        self._last_notice = 0.0
        scene = session.client.scene
        # Large enough to find at the default zoom (the arm is 0.6 m long), drawn over the
        # arm (no depth test) with thick handles.
        self.gizmo = scene.add_transform_controls(
            "/gizmo",
            scale=0.22,
            line_width=4.0,
            disable_sliders=True,
            depth_test=False,
            visible=False,
        )
        self.gizmo.on_update(self._gizmo_moved)
        self.cloud = scene.add_point_cloud(
            "/workspace",
            points=np.zeros((1, 3), np.float32),
            colors=(0, 0, 0),
            point_size=0.008,
            point_shape="circle",
            visible=False,
        )
        self.outline = scene.add_line_segments(
            "/workspace_outline",
            points=np.zeros((1, 2, 3), np.float32),
            colors=(40, 40, 40),
            thickness=0.002,
            visible=False,
        )
        self._workspace_key: tuple[Any, ...] | None = None
        #: The time slider of the Cycle part, above its plots (None until it is opened).
        self.plots_time: Any = None

    def words(self) -> dict[str, str]:
        return table(_WORDS, self.session.state.lang)

    # ---- building ---------------------------------------------------------------------------
    def build_controls(self, gui: viser.GuiApi) -> None:
        w = self.words()
        h: dict[str, Any] = {}
        with gui.add_folder(w["folder"], expand_by_default=False):
            h["gizmo"] = gui.add_checkbox(w["gizmo"], self.gizmo.visible)
            h["gizmo"].on_update(lambda _: self._show_gizmo(bool(h["gizmo"].value)))
            elbows = {w[f"elbow_{e}"]: e for e in ELBOWS}
            h["elbow_by_label"] = elbows
            h["elbow"] = gui.add_dropdown(w["elbow"], tuple(elbows), initial_value=w["elbow_right"])
            h["workspace"] = gui.add_checkbox(w["workspace"], self.cloud.visible)
            h["workspace"].on_update(lambda _: self._show_workspace(bool(h["workspace"].value)))
            gui.add_markdown(w["cycle"])
            top = self.cycle_time()
            h["play"], h["time"] = add_timeline(
                gui, self.player, self._timeline_words(), top, self._scrubbed
            )
            h["speed"] = gui.add_dropdown(w["speed"], tuple(_SPEEDS), initial_value="×0.25")
            h["cycle_time"] = gui.add_html(
                f'<div data-testid="cycle-time" style="font-size:0.85em">'
                f"{w['cycle_time'].format(t=top)}</div>"
            )
        self.h = h

    def build_plots(self, gui: viser.GuiApi) -> None:
        """The cycle's plots, in the exercise panel's "Cycle" part (built when opened)."""
        w = self.words()
        data = cycle_values(self.session.state.overrides())
        t = np.asarray(data["t"], dtype=float)
        colours = JOINT_COLOURS

        def plot(title: str, curves: Sequence[Curve], aspect: float) -> None:
            time_plot(gui, t, title, curves, aspect, sync="cycle")

        text = w["cycle_time"].format(t=data["cycle_time"])
        gui.add_html(f'<div style="font-size:0.85em">{text}</div>')
        # The cycle's own time slider above its plots too (the same player): its time is
        # the one the plots' cursors are read at.
        _, self.plots_time = add_timeline(
            gui, self.player, self._timeline_words(), float(data["cycle_time"]), self._scrubbed
        )
        names = JOINT_LABELS
        plot("q(t)", per_joint(names, colours, data["q_display"]), 2.2)
        plot("q̇(t)", per_joint(SPEED_LABELS, colours, data["qd_display"]), 2.2)
        terms = data["tau_terms"]
        for j, label in enumerate(TAU_LABELS):
            curves = [(label, TAU_COLOUR, data["tau"][:, j])]
            curves += [
                (symbol, TERM_COLOURS[name], terms[name][:, j])
                for name, symbol in TAU_TERM_SYMBOLS.items()
            ]
            plot(f"τ{j + 1}(t)", curves, 2.2)
        plot("det J(t)", [("det ²J (m²)", BAD, data["det_J_R2"])], 2.6)
        plot("T(t)", [("T (J)", NEUTRAL, data["T"])], 2.6)
        plot(
            "τ_i q̇_i (t)",
            [(f"P{j + 1} (W)", colours[j], data["power"][:, j]) for j in range(4)],
            2.2,
        )

    # ---- gizmo ------------------------------------------------------------------------------
    def _show_gizmo(self, on: bool) -> None:
        self.gizmo.visible = on
        if on:
            self.snap_gizmo()

    def snap_gizmo(self) -> None:
        """Put the gizmo on E, oriented by the gripper angle φ."""
        if not self.gizmo.visible or self._dragging:
            return
        a04 = np.asarray(self.session.values()["numbers"]["A04"], dtype=float)
        phi = math.atan2(a04[1, 0], a04[0, 0])
        self.gizmo.position = a04[:3, 3]
        self.gizmo.wxyz = vtf.SO3.from_z_radians(phi).wxyz

    def _gizmo_moved(self, event: Any) -> None:
        phase = getattr(event, "phase", "update")
        self._dragging = phase != "end"
        position, wxyz = tuple(self.gizmo.position), tuple(self.gizmo.wxyz)
        if not finite(*position, *wxyz) or not any(wxyz):
            self.snap_gizmo()  # a forged pose: back to where E is
            return
        x, y, z = (float(v) for v in position)
        rotation = vtf.SO3(np.asarray(wxyz, dtype=float)).normalize()
        x_axis = rotation.as_matrix()[:, 0]
        phi = math.atan2(float(x_axis[1]), float(x_axis[0]))
        elbow = "right"
        if self.h:  # the dropdown shows the elbows' names in the tab's language
            by_label = self.h["elbow_by_label"]
            elbow = by_label[
                one_of(self.h["elbow"].value, tuple(by_label), self.words()["elbow_right"])
            ]
        result = gizmo_target(x, y, z, phi, elbow, self.session.state.overrides())
        if result["ok"]:
            self.session.set_pose(tuple(result["q"]))
        else:
            now = time.monotonic()
            if now - self._last_notice > 2.0:
                self._last_notice = now
                lang = self.session.state.lang
                notice = result["notice"]
                values = dict(notice["values"])
                for name in ("elbow", "other"):  # the elbows' names in the tab's language
                    if name in values:
                        values[name] = t(f"motion_elbow_{values[name]}", lang)
                self.session.client.add_notification(
                    self.words()["unreachable"],
                    t(notice["key"], lang, **values),
                    color="yellow",
                    auto_close_seconds=4.0,
                )
        if phase == "end":
            self.snap_gizmo()

    # ---- workspace --------------------------------------------------------------------------
    def _show_workspace(self, on: bool) -> None:
        self.cloud.visible = on
        self.outline.visible = on
        self._workspace_key = None
        if on:
            self.update_workspace()

    def update_workspace(self) -> None:
        if not self.cloud.visible:
            return
        state = self.session.state
        a04 = np.asarray(self.session.values()["numbers"]["A04"], dtype=float)
        z = round(float(a04[2, 3]), 3)  # redraw per millimetre of height
        key = (z, state.params)
        if key == self._workspace_key:
            return
        self._workspace_key = key
        ws = workspace_values(z, state.overrides())
        if len(ws["points"]):
            self.cloud.points = ws["points"].astype(np.float32)
            self.cloud.colors = ws["colours"]
        outline = ws["outline"]
        if outline is not None and len(outline) > 1:
            self.outline.points = np.stack([outline[:-1], outline[1:]], axis=1).astype(np.float32)

    # ---- the cycle --------------------------------------------------------------------------
    def cycle_time(self) -> float:
        """The cycle's duration (s) with the tab's parameters (computed once per parameters:
        the player asks it every frame)."""
        key = self.session.state.params
        if key not in self._cycle_times:
            overrides = self.session.state.overrides()
            self._cycle_times[key] = float(cycle_values(overrides)["cycle_time"])  # type: ignore[index]
        return self._cycle_times[key]  # type: ignore[index]

    def _speed(self) -> float:
        return _SPEEDS.get(str(self.h["speed"].value), 0.25) if self.h else 0.25

    def _timeline_words(self) -> tuple[str, str, str]:
        w = self.words()
        return w["play"], w["pause"], w["time"]

    def _write_time(self, t: float) -> None:
        for handle in (self.h.get("time"), self.plots_time):
            if handle is not None:
                handle.value = round(t, 3)

    def _scrubbed(self, handle: Any) -> None:
        """One of the cycle's time sliders moved (its value checked by the player)."""
        self._go_to(self.player.scrubbed(handle, self.cycle_time()))
        with self.quiet():
            self._write_time(self.player.t)

    def scrub(self, t: float) -> None:
        self.player.t = t
        self._go_to(t)

    def _go_to(self, t: float) -> None:
        q, qd, qdd = cycle_state(self.session.state.overrides(), t)
        self.session.set_pose(tuple(q), tuple(qd), tuple(qdd))
