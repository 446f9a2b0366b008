"""The "Simulation" tab of one browser tab: choose a scenario, run it from the current pose,
play, pause and scrub the motion, with its plots. Values come from :mod:`app.values.simulation`
(the same function as ``POST /api/simulate``); this module only draws them."""

from __future__ import annotations

import math
from collections.abc import Sequence
from typing import TYPE_CHECKING, Any

import numpy as np
import viser
from pydantic import ValidationError

from app.gui.player import Player, Plays, add_timeline
from app.gui.plots import Curve, per_joint, time_plot
from app.gui.quiet import Quiet
from app.gui.scene import hidden_arrow
from app.gui.simulation_report import JOINTS, report_html, speed_bars_html, stopped_text
from app.html import render
from app.html.style import (
    ENERGY_COLOURS,
    FORCE_RGB,
    JOINT_COLOURS,
    STOP_COLOUR,
    TAU_COLOUR,
    TERM_COLOURS,
)
from app.i18n import t
from app.requests import SimulateRequest
from app.values.simulation import simulate
from app.values.units import (
    DISPLAY_FACTORS,
    JOINT_LABELS,
    SPEED_LABELS,
    TAU_LABELS,
    TAU_TERM_SYMBOLS,
)
from models.simulation.inputs import (
    CONTROL,
    CONTROLLERS,
    DEFAULT_DURATION,
    PROFILES,
    RESOLVED_RATE,
    SCENARIOS,
    TORQUE,
)

if TYPE_CHECKING:
    from app.gui.tab import Tab

_SCENARIOS = SCENARIOS
_JOINTS = JOINTS
_COLOURS = JOINT_COLOURS
_TERMS = tuple((symbol, name) for name, symbol in TAU_TERM_SYMBOLS.items())
_TERM_COLOURS = TERM_COLOURS
#: SI → display (°, °, mm, °) for each joint.
_DISPLAY = DISPLAY_FACTORS
#: Seconds of motion per second of playback (slowed, so that a student can follow it).
PLAY_SPEED = 0.25
_JOG = 0.5  # s
_FORCE_SCALE = 0.005  # m of arrow per N


def _per_joint(labels: tuple[str, ...], values: np.ndarray) -> list[tuple[str, str, Any]]:
    return [(n, c, values[:, j]) for j, (n, c) in enumerate(zip(labels, _COLOURS, strict=True))]


class SimulationControls(Plays):
    """The widgets, plots, playback and scene arrow of the Simulation tab."""

    def __init__(self, session: Tab) -> None:
        self.session = session
        self.h: dict[str, Any] = {}
        self.plots: list[Any] = []
        self.choices: dict[str, dict[str, str]] = {}
        self.result: dict[str, Any] | None = None
        self.quiet = Quiet()
        self.player = Player(
            "simulation",
            duration=lambda: float(self.result["t"][-1]) if self.result is not None else None,
            show=self.scrub,
            write_time=self._write_time,
            speed=lambda: PLAY_SPEED,
            loop=False,
            quiet=self.quiet,
        )
        self.arrow = hidden_arrow(session.client.scene, "/simulation_force", FORCE_RGB, 0.005)
        self.arrow_label = session.client.scene.add_label(
            "/simulation_force_label", "F", position=(0.0, 0.0, 0.0), visible=False
        )

    def lang(self) -> str:
        return self.session.state.lang

    def w(self, key: str, **values: object) -> str:
        return t(key, self.lang(), **values)

    # ---- building ---------------------------------------------------------------------------
    def build(self, gui: viser.GuiApi) -> None:
        """The Simulation part of the exercise panel (built when first opened)."""
        h: dict[str, Any] = {}
        self.plots = []
        names = tuple(self.w(f"sim_{s}") for s in _SCENARIOS)
        h["scenario"] = gui.add_dropdown(self.w("sim_scenario"), names, initial_value=names[0])
        h["scenario"].on_update(lambda _: self._show_inputs())
        h["duration"] = gui.add_number(
            self.w("sim_duration"), DEFAULT_DURATION, min=0.01, max=20.0, step=0.1
        )
        h["stops"] = gui.add_checkbox(self.w("sim_stops"), True)
        h["joint"] = gui.add_dropdown(
            self.w("sim_joint"), _JOINTS, initial_value=_JOINTS[TORQUE.joint - 1]
        )
        # Dropdowns show their choices in the tab's language; the request takes their ids.
        self.choices = {
            name: {self.w(f"sim_{name}_{c}"): c for c in ids}
            for name, ids in (("profile", PROFILES), ("controller", CONTROLLERS))
        }
        label_of = {
            name: {c: label for label, c in table.items()} for name, table in self.choices.items()
        }
        h["profile"] = gui.add_dropdown(
            self.w("sim_profile"),
            tuple(self.choices["profile"]),
            initial_value=label_of["profile"][TORQUE.profile],
        )
        h["amplitude"] = gui.add_number(
            self.w("sim_amplitude"), TORQUE.amplitude, min=-1e4, max=1e4
        )
        h["start"] = gui.add_number(self.w("sim_start"), TORQUE.start, min=0.0, max=20.0, step=0.01)
        h["width"] = gui.add_number(
            self.w("sim_width"), TORQUE.width, min=0.001, max=20.0, step=0.01
        )
        h["controller"] = gui.add_dropdown(
            self.w("sim_controller"),
            tuple(self.choices["controller"]),
            initial_value=label_of["controller"][CONTROL.controller],
        )
        h["bandwidth"] = gui.add_number(
            self.w("sim_bandwidth"), CONTROL.bandwidth, min=0.1, max=50.0
        )
        h["damping"] = gui.add_number(
            self.w("sim_damping"), CONTROL.damping, min=0.1, max=10.0, step=0.05
        )
        h["payload"] = gui.add_number(
            self.w("sim_payload"), CONTROL.payload, min=0.0, max=20.0, step=0.5
        )
        h["force"] = gui.add_vector3(self.w("sim_force"), (20.0, 0.0, 0.0), step=1.0)
        h["moment"] = gui.add_vector3(self.w("sim_moment"), (0.0, 0.0, 0.0), step=0.1)
        h["force"].on_update(lambda _: self._draw_arrow())
        vx, vy, vz, wz = RESOLVED_RATE.velocity
        h["velocity"] = gui.add_vector3(
            self.w("sim_velocity"), (vx * 1000, vy * 1000, vz * 1000), step=10.0
        )
        h["omega"] = gui.add_number(self.w("sim_omega"), math.degrees(wz), min=-500.0, max=500.0)
        h["jog"] = gui.add_button_group(self.w("sim_jog"), ("+x", "−x", "+y", "−y", "+z", "−z"))
        h["jog"].on_click(lambda e: self._jog(str(e.target.value)))
        h["run"] = gui.add_button(self.w("sim_run"))
        h["run"].on_click(lambda _: self.run())
        words = (self.w("sim_play"), self.w("sim_pause"), self.w("sim_time"))
        h["play"], h["time"] = add_timeline(
            gui, self.player, words, 1.0, lambda _: self._scrubbed(), "×0.25"
        )
        h["report"] = gui.add_html('<div data-testid="sim-report"></div>')
        h["bars"] = gui.add_html("")
        h["plots"] = gui.add_folder(self.w("sim_plots"), expand_by_default=True)
        self.h = h
        self._show_inputs()

    def _scenario(self) -> str:
        names = [self.w(f"sim_{s}") for s in _SCENARIOS]
        value = str(self.h["scenario"].value)
        return _SCENARIOS[names.index(value)] if value in names else "free"

    def _show_inputs(self) -> None:
        scenario = self._scenario()
        groups = {
            "torque": ("joint", "profile", "amplitude", "start", "width"),
            "control": ("controller", "bandwidth", "damping", "payload"),
            "statics": ("force", "moment"),
            "resolved_rate": ("velocity", "omega", "jog"),
        }
        for name, keys in groups.items():
            for key in keys:
                self.h[key].visible = name == scenario
        self.h["duration"].visible = scenario != "statics"
        self.h["stops"].visible = scenario in ("free", "torque", "control")
        self._draw_arrow()

    # ---- running ----------------------------------------------------------------------------
    def request(self, velocity: tuple[float, ...] | None = None) -> dict[str, Any]:
        """The JSON body of ``POST /api/simulate`` for the inputs and the current pose."""
        h, state = self.h, self.session.state
        scenario = "resolved_rate" if velocity is not None else self._scenario()
        body: dict[str, Any] = {
            "scenario": scenario,
            "q0": list(state.q),
            "qd0": list(state.qd) if scenario in ("free", "torque") else None,
            "params": state.overrides(),
            "stops": bool(h["stops"].value),
        }
        if scenario != "statics":
            body["duration"] = _JOG if velocity is not None else float(h["duration"].value)
        if scenario == "torque":
            body["torque"] = {
                "joint": _JOINTS.index(str(h["joint"].value)) + 1,
                "profile": self.choices["profile"].get(str(h["profile"].value), TORQUE.profile),
                "amplitude": float(h["amplitude"].value),
                "start": float(h["start"].value),
                "width": float(h["width"].value),
            }
        elif scenario == "control":
            body["control"] = {
                "controller": self.choices["controller"].get(
                    str(h["controller"].value), CONTROL.controller
                ),
                "bandwidth": float(h["bandwidth"].value),
                "damping": float(h["damping"].value),
                "payload": float(h["payload"].value),
            }
        elif scenario == "statics":
            body["statics"] = {
                "force": [float(x) for x in h["force"].value],
                "moment": [float(x) for x in h["moment"].value],
            }
        elif scenario == "resolved_rate":
            if velocity is None:
                vx, vy, vz = (float(x) / 1000 for x in h["velocity"].value)
                velocity = (vx, vy, vz, math.radians(float(h["omega"].value)))
            body["resolved_rate"] = {"velocity": list(velocity)}
        return body

    def run(self, velocity: tuple[float, ...] | None = None) -> None:
        self.pause()
        try:
            result = simulate(SimulateRequest.model_validate(self.request(velocity)))
        except ValidationError as exc:
            e = exc.errors()[0]
            where = ".".join(str(x) for x in e.get("loc", ()))
            self._refused(f"{where}: {e.get('msg', 'invalid')}")
            return
        except ValueError as exc:
            self._refused(str(exc).splitlines()[0])
            return
        self.result = result
        duration = float(result["t"][-1])
        with self.quiet():
            self.h["time"].max = max(duration, 0.001)
        self._write_report(result)
        self._draw_plots(result)
        self.player.seek(0.0)
        stopped = self.stopped_text(result)
        if stopped is not None:
            self.session.client.add_notification(
                self.w("sim_stopped"), stopped, color="yellow", auto_close_seconds=12.0
            )
        # A jog is a motion asked for; a run plays by itself unless the page prefers
        # reduced motion (then Play plays it).
        if velocity is not None or (
            result["scenario"] == "resolved_rate" and not self.session.reduced_motion
        ):
            self.play()

    def run_statics(self, force: tuple[float, float, float]) -> None:
        """Choose the statics scenario with ``force`` (N, in R0) and no moment, and run it
        (a hint's link to the statics dual of a singularity)."""
        with self.quiet():
            self.h["scenario"].value = self.w("sim_statics")
            self.h["force"].value = force
            self.h["moment"].value = (0.0, 0.0, 0.0)
        self._show_inputs()
        self._draw_arrow()
        self.run()

    def stopped_text(self, r: dict[str, Any]) -> str | None:
        """What the tab says when the run did not complete (None when it did)."""
        return stopped_text(r, self.lang())

    def _refused(self, message: str) -> None:
        self.session.client.add_notification(
            self.w("sim_refused"), message, color="red", auto_close_seconds=6.0
        )

    def _jog(self, direction: str) -> None:
        speed = max(float(np.linalg.norm(self.h["velocity"].value)) / 1000, 0.01)
        axis = "xyz".index(direction[-1])
        v = [0.0, 0.0, 0.0, 0.0]
        v[axis] = speed if direction[0] == "+" else -speed
        self.run(tuple(v))

    # ---- writing ----------------------------------------------------------------------------
    def _write_report(self, r: dict[str, Any]) -> None:
        self.h["report"].content = report_html(r, self.lang())

    def _draw_plots(self, r: dict[str, Any]) -> None:
        gui = self.session.client.gui
        for handle in self.plots:
            handle.remove()
        self.plots = []
        tt = np.asarray(r["t"], dtype=float)
        if len(tt) < 2:
            return

        def plot(title: str, curves: Sequence[Curve], unit: str | None = None) -> None:
            with self.h["plots"]:
                self.plots.append(time_plot(gui, tt, title, curves, unit=unit, sync="sim"))

        q = np.asarray(r["q"]) * _DISPLAY
        qd = np.asarray(r["qd"]) * _DISPLAY
        labels = JOINT_LABELS
        plot("q(t)", per_joint(labels, _COLOURS, q))
        plot("q̇(t)", per_joint(SPEED_LABELS, _COLOURS, qd))
        if r["scenario"] == "control":
            e = np.asarray(r["tracking_error"]) * _DISPLAY
            plot("e = q_d − q", _per_joint(labels, e))
        if r["scenario"] == "resolved_rate":
            ratio = np.asarray(r["speed_ratio"])
            plot("|q̇| / q̇max", per_joint(_JOINTS, _COLOURS, ratio))
        tau = np.asarray(r["tau"])
        terms = {k: np.asarray(v) for k, v in r["tau_terms"].items()}
        stop = -np.asarray(r.get("tau_stop") or np.zeros_like(tau))
        for j, label in enumerate(TAU_LABELS):
            curves = [(label, TAU_COLOUR, tau[:, j])]
            curves += [(label, _TERM_COLOURS[name], terms[name][:, j]) for label, name in _TERMS]
            curves.append(("−λ", STOP_COLOUR, stop[:, j]))
            plot(f"τ{j + 1}(t)", curves)
        T, V = np.asarray(r["T"]), np.asarray(r["V"])
        energies = {"T": T, "V": V, "T + V": T + V}
        plot("T, V, T + V (J)", [(n, ENERGY_COLOURS[n], e) for n, e in energies.items()], "J")

    def _draw_arrow(self) -> None:
        if not self.h:
            return
        on = self._scenario() == "statics"
        self.arrow.visible = on
        self.arrow_label.visible = on
        if not on:
            return
        a04 = np.asarray(self.session.values()["numbers"]["A04"], dtype=float)
        e = a04[:3, 3]
        force = np.asarray(self.h["force"].value, dtype=float)
        f = force * _FORCE_SCALE
        self.arrow.points = np.array([[e, e + f]], dtype=np.float32)
        # Its label at the tip, a little beyond it (clear of the arrow's head).
        self.arrow_label.text = self.w("sim_force_label", value=f"{np.linalg.norm(force):g}")
        self.arrow_label.position = e + f * 1.08 + np.array([0.0, 0.0, 0.02])

    def _bars(self, k: int) -> None:
        r = self.result
        if r is None:
            return
        terms = {n: np.asarray(v)[k].tolist() for n, v in r["tau_terms"].items()}
        stop = r["tau_stop"][k] if r.get("tau_stop") else [0.0, 0.0, 0.0, 0.0]
        numbers = {"tau_terms": terms, "tau": r["tau"][k], "tau_stop": stop}
        values = {"numbers": numbers, "lang": self.lang()}
        html = render.bars_html(values).replace('data-testid="tau-bars-', 'data-testid="sim-bars-')
        if r["scenario"] == "resolved_rate":
            html += speed_bars_html(r, k, self.lang())
        self.h["bars"].content = html

    # ---- playback ---------------------------------------------------------------------------
    def scrub(self, t: float) -> None:
        r = self.result
        if r is None:
            return
        tt = r["t"]
        k = int(np.clip(np.searchsorted(tt, t), 0, len(tt) - 1))
        self.session.set_pose(tuple(r["q"][k]), tuple(r["qd"][k]), tuple(r["qdd"][k]))
        self._bars(k)
        self._draw_arrow()

    @property
    def t(self) -> float:
        return self.player.t

    def _scrubbed(self) -> None:
        """The time slider moved (its value checked: the browser's word is not trusted)."""
        if self.result is not None:
            self.scrub(self.player.scrubbed(self.h["time"], float(self.result["t"][-1])))

    def _write_time(self, t: float) -> None:
        self.h["time"].value = round(t, 3)
