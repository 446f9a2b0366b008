"""A tab's control panel: the handles (:class:`Controls`) and the one function that builds
them (:func:`build_controls`), as viser's examples build a robot's sliders.

The panel only builds and wires: each control calls a method of :class:`ControlEvents`
(the tab), which reads the handles, updates the state and refreshes.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass, field
from typing import Any, Protocol

import viser

from app.html import render
from app.html.style import PHONE_MAX_WIDTH_PX
from app.i18n import t
from app.instructor.key_page import key_link_html
from app.values.state import StudentState
from app.values.units import ACC_LABELS, JOINT_LABELS, SPEED_LABELS, to_display
from models.derivation.robot import JOINTS, PARAMETERS
from models.numeric.validate import resolve_params

#: Width (px) of the browser's canvas at connection below which the exercise goes into the
#: one control panel (phones, tablets), instead of a wide panel of its own on the right.
WIDE_LAYOUT_MIN_WIDTH = 1280
#: Below this width (px) the page is a phone's: viser's own bottom sheet holds both panels
#: (viser's breakpoint; the page's CSS lays the sheet out below the scene).
PHONE_LAYOUT_MAX_WIDTH = PHONE_MAX_WIDTH_PX
EXERCISE_PANEL_WIDTH = 640
CONTROL_PANEL_WIDTH = 330
#: A tablet's one column: the controls, then the exercise, read at the column's full height;
#: at 1024 px wide enough for the live 4×6 C matrix, and the scene keeps more than half the
#: screen (the column takes at most this share of it).
TABLET_PANEL_WIDTH = 470
TABLET_PANEL_SHARE = 0.46
#: A phone's camera, as a share of a larger screen's distance to the arm.
PHONE_CAMERA_DISTANCE = 0.6
#: The label of the hidden text input by which the page tells its address (address.js).
ADDRESS_CHANNEL = "scara-lab-address"
#: The label of the hidden text input by which the page names a number field left with text
#: that is not a number (number_guard.js).
INVALID_CHANNEL = "scara-lab-invalid"
#: The three groups of joint sliders, as the state names them.
GROUPS: tuple[str, ...] = ("q", "qd", "qdd")

#: Named poses (SI), by the content/ui.toml key of their button: the exercise's check,
#: the reachable singularity, a typical pick.
PRESETS: dict[str, tuple[float, float, float, float]] = {
    "preset_zero": (0.0, 0.0, 0.0, 0.0),
    "preset_singular": (math.radians(30), 0.0, 0.100, 0.0),
    "preset_pick": (math.radians(-35), math.radians(80), 0.150, math.radians(40)),
}

#: Parameters as people type them: lengths in mm, the rest SI (label, factor from SI).
PARAM_DISPLAY: dict[str, tuple[str, float]] = {
    "m1": ("m1 (kg)", 1.0),
    "m2": ("m2 (kg)", 1.0),
    "m3": ("m3 (kg)", 1.0),
    # ℓ, not l: in the panel's sans-serif font "lG1" reads as "IG1".
    "lG1": ("ℓG1 (mm)", 1000.0),
    "lG2": ("ℓG2 (mm)", 1000.0),
    "I4": ("I4 (kg·m²)", 1.0),
    "g": ("g (m/s²)", 1.0),
}


def slider_step(group: str, i: int, top: float) -> float:
    """The step of slider ``i`` of ``group`` (q, qd, qdd) whose range reaches ``top``: half a
    degree for an angle of q, a tenth of a millimetre for d3 (the readout's precision: a
    pose reached by the gizmo reads the same in the slider); for q̇ and q̈ a round number
    near 1/200 of the range (1, 2 or 5 times a power of ten)."""
    if group == "q":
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


@dataclass
class Layout:
    """Where the panels go, from the width of the browser's canvas at connection."""

    wide: bool
    phone: bool
    #: The width (px) of the control panel's column when it is docked (not on a phone).
    column: int = CONTROL_PANEL_WIDTH

    @classmethod
    def for_width(cls, width: int) -> Layout:
        wide = width >= WIDE_LAYOUT_MIN_WIDTH
        column = CONTROL_PANEL_WIDTH
        if not wide and width > 0:
            column = round(
                min(TABLET_PANEL_WIDTH, max(CONTROL_PANEL_WIDTH, width * TABLET_PANEL_SHARE))
            )
        return cls(wide=wide, phone=0 < width < PHONE_LAYOUT_MAX_WIDTH, column=column)


@dataclass
class Controls:
    """The handles of one tab's control panel."""

    status: viser.GuiHtmlHandle | None = None
    q: list[viser.GuiSliderHandle[float]] = field(default_factory=list)
    qd: list[viser.GuiSliderHandle[float]] = field(default_factory=list)
    qdd: list[viser.GuiSliderHandle[float]] = field(default_factory=list)
    params: dict[str, viser.GuiNumberHandle[float]] = field(default_factory=dict)
    frames: list[viser.GuiCheckboxHandle] = field(default_factory=list)
    student_mode: viser.GuiCheckboxHandle | None = None
    panel: viser.PanelHandle | None = None

    def sliders(self, group: str) -> list[Any]:
        """The four sliders of ``group`` (``"q"``, ``"qd"`` or ``"qdd"``). Typed ``Any``:
        viser 1.1.1's slider props declare ``value`` read-only to a type checker, though the
        handle's setter writes it."""
        handles: list[Any] = getattr(self, group)
        return handles


class ControlEvents(Protocol):
    """What the control panel calls: the tab's reactions to its controls."""

    def set_language(self, lang: str) -> None: ...
    def slider_moved(self, group: str) -> None: ...
    def param_changed(self, name: str, factor: float, handle: Any) -> None: ...
    def frame_toggled(self, index: int, visible: bool) -> None: ...
    def preset(self, name: object) -> None: ...
    def reset_own(self) -> None: ...
    def options_used(self, student_mode: object) -> None: ...
    def address_told(self, text: object) -> None: ...
    def not_a_number(self, text: object) -> None: ...


@dataclass
class Extras:
    """The parts of the control panel other panels build, in their places."""

    classroom: Callable[[], None] | None = None
    motion: Callable[[viser.GuiApi], None] | None = None
    exercise: Callable[[viser.GuiApi], None] | None = None


def build_controls(
    gui: viser.GuiApi,
    state: StudentState,
    events: ControlEvents,
    ranges: dict[str, tuple[tuple[float, float], ...]],
    layout: Layout,
    *,
    student_mode: bool = False,
    frames_visible: list[bool] | None = None,
    open_folders: set[str] | None = None,
    extras: Extras | None = None,
) -> Controls:
    """Build a tab's control panel in ``gui`` (values from ``state``, display units) and
    wire each control to ``events``."""
    lang = state.lang
    extras = extras or Extras()
    frames_visible = frames_visible or [True] * 5
    open_folders = open_folders or set()
    c = Controls()
    gui.configure_theme(show_share_button=False, control_width="medium", brand_color=(38, 110, 190))
    if not layout.phone:  # a phone keeps viser's own layout: a bottom sheet
        gui.main_panel.dock_left()
        gui.main_panel.set_width(layout.column)
    # The page's h1; it carries the words of the page's accessibility script (a11y.js).
    gui.add_html(render.title_html(lang))
    if extras.classroom is not None:
        extras.classroom()
    language = gui.add_dropdown(
        "Langue / Language",
        ("Français", "English"),
        initial_value="Français" if lang == "fr" else "English",
    )
    language.on_update(
        lambda _: events.set_language("fr" if language.value == "Français" else "en")
    )
    c.status = gui.add_html("")
    with gui.add_folder("q  (θ1, θ2, d3, θ4)"):
        for i, label in enumerate(JOINT_LABELS):
            lo, hi = ranges["q"][i]
            step = slider_step("q", i, hi)
            value = shown(to_display(i, state.q[i]), step)
            s = gui.add_slider(label, min=lo, max=hi, step=step, initial_value=value)
            s.on_update(lambda _: events.slider_moved("q"))
            c.q.append(s)
    # On a phone or a tablet the exercise follows the controls: q̇ opens on request.
    c.qd = _rate_sliders(gui, state, events, ranges, "q̇", "qd", SPEED_LABELS, expand=layout.wide)
    c.qdd = _rate_sliders(gui, state, events, ranges, "q̈", "qdd", ACC_LABELS, expand=False)
    if extras.motion is not None:
        extras.motion(gui)
    preset_keys = {t(key, lang): key for key in PRESETS}
    presets = gui.add_button_group("Poses", tuple(preset_keys))
    presets.on_click(lambda event: events.preset(preset_keys.get(event.target.value)))
    reset = gui.add_button(t("reset", lang))
    reset.on_click(lambda _: events.reset_own())
    _options_folder(gui, lang, events, c, student_mode, frames_visible, "options" in open_folders)
    with gui.add_folder(t("legend_folder", lang), expand_by_default=False):
        gui.add_html(render.legend_html(lang))
    _masses_folder(gui, state, events, c, "masses" in open_folders)
    channel = gui.add_text(ADDRESS_CHANNEL, "")
    channel.on_update(lambda _: events.address_told(channel.value))
    invalid = gui.add_text(INVALID_CHANNEL, "")
    invalid.on_update(lambda _: events.not_a_number(invalid.value))
    c.panel = _exercise_panel(gui, lang, layout, extras.exercise)
    return c


def _options_folder(
    gui: viser.GuiApi,
    lang: str,
    events: ControlEvents,
    c: Controls,
    student_mode: bool,
    frames_visible: list[bool],
    expand: bool,
) -> None:
    """Student mode, the printable key's link and the frames shown."""
    with gui.add_folder("Options", expand_by_default=expand):
        mode = gui.add_checkbox(
            t("student_mode", lang), student_mode, hint=t("student_mode_hint", lang)
        )
        mode.on_update(lambda _: events.options_used(mode.value))
        c.student_mode = mode
        gui.add_html(key_link_html(lang))  # the printable corrected key
        for i in range(5):
            c.frames.append(_frame_checkbox(gui, events, i, frames_visible[i]))


def _masses_folder(
    gui: viser.GuiApi, state: StudentState, events: ControlEvents, c: Controls, expand: bool
) -> None:
    """The (illustrative) mass model, in the units people type."""
    with gui.add_folder(t("masses_folder", state.lang), expand_by_default=expand):
        gui.add_markdown(t("illustrative", state.lang))
        resolved = resolve_params(state.overrides())
        for name, (label, factor) in PARAM_DISPLAY.items():
            c.params[name] = _param_number(gui, events, name, label, factor, resolved[name])


def _exercise_panel(
    gui: viser.GuiApi,
    lang: str,
    layout: Layout,
    build: Callable[[viser.GuiApi], None] | None,
) -> viser.PanelHandle | None:
    """The exercise in a panel of its own: a wide column on the right of a wide screen; a
    section of the bottom sheet, open, on a phone. On a tablet, an open folder after the
    controls in their one column, which it fills when scrolled to (a panel docked below the
    controls got half the column's height: a window of 330×330 px)."""
    if not layout.wide and not layout.phone:
        with gui.add_folder(t("exercise_panel", lang)):
            if build is not None:
                build(gui)
        return None
    panel = gui.add_panel()
    with panel.add_tab(t("exercise_panel", lang)):
        if build is not None:
            build(gui)
    if layout.wide:
        panel.dock_right()
        panel.set_width(EXERCISE_PANEL_WIDTH)
    else:
        panel.expand()
    return panel


def _rate_sliders(
    gui: viser.GuiApi,
    state: StudentState,
    events: ControlEvents,
    ranges: dict[str, tuple[tuple[float, float], ...]],
    title: str,
    group: str,
    labels: tuple[str, ...],
    expand: bool,
) -> list[viser.GuiSliderHandle[float]]:
    """A folder of four symmetric sliders (display units) for q̇ or q̈."""
    handles = []
    with gui.add_folder(title, expand_by_default=expand):
        for i, label in enumerate(labels):
            lo, hi = ranges[group][i]
            step = slider_step(group, i, hi)
            s = gui.add_slider(
                label,
                min=lo,
                max=hi,
                step=step,
                initial_value=shown(to_display(i, getattr(state, group)[i]), step),
            )
            s.on_update(lambda _: events.slider_moved(group))
            handles.append(s)
    return handles


def _frame_checkbox(
    gui: viser.GuiApi, events: ControlEvents, index: int, visible: bool
) -> viser.GuiCheckboxHandle:
    box = gui.add_checkbox(f"R{index}", visible)
    box.on_update(lambda _: events.frame_toggled(index, bool(box.value)))
    return box


def _param_number(
    gui: viser.GuiApi,
    events: ControlEvents,
    name: str,
    label: str,
    factor: float,
    value_si: float,
) -> viser.GuiNumberHandle[float]:
    spec = PARAMETERS[name]
    number = gui.add_number(
        label,
        initial_value=round(value_si * factor, 6),
        min=spec.minimum * factor,
        max=spec.maximum * factor,
        step=0.001,
        hint=spec.description,
    )
    number.on_update(lambda _: events.param_changed(name, factor, number))
    return number
