"""Colours of the panels and plots, in one place (a term of τ has the same colour in the τ
bars, the cycle's plots and the simulation's). Display units are in :mod:`app.values.units`."""

from __future__ import annotations

#: The four terms of τ = H q̈ + B [q̇²] + C [q̇ᵢq̇ⱼ] + G, and τ itself.
TERM_COLOURS: dict[str, str] = {
    "inertial": "#3b6fb6",
    "centrifugal": "#e08a1e",
    "coriolis": "#8e44ad",
    "gravity": "#2e8b57",
}
TAU_COLOUR = "#222222"
#: The stops' reaction, the fifth term of τ when a joint rests on its stop.
STOP_COLOUR = "#c0392b"
#: One colour per joint θ1, θ2, d3, θ4 in plots of q, q̇, powers.
JOINT_COLOURS: tuple[str, ...] = ("#3b6fb6", "#e08a1e", "#2e8b57", "#8e44ad")
#: Verdicts and levels.
GOOD = "#1e7a46"
WARNING = "#b36b00"
BAD = "#c62828"
NEUTRAL = "#3b6fb6"
#: Secondary text (a caption, a unit), the time axis of plots, the zero line of a bar.
MUTED = "#555555"
AXIS = "#000000"
ZERO_LINE = "#999999"
#: The boxes of the panels, and the track of a bar.
BOX_BACKGROUND = "#f6f8fb"
BOX_BORDER = "#e1e6ee"
BAR_TRACK = "#eef1f5"
#: A remark's margin (the explanations beside the exercise).
REMARK_MARGIN = WARNING
#: The energies of a simulation: T, V and T + V.
ENERGY_COLOURS: dict[str, str] = {"T": NEUTRAL, "V": "#2e8b57", "T + V": TAU_COLOUR}
#: The ghost frames R1′…R4′ of the student's DH table (RGB): paler x, y, z than the arm's
#: own frames, and the colour of an axis that breaks a rule of the DH convention.
GHOST_AXIS_RGB: tuple[tuple[int, int, int], ...] = (
    (235, 140, 140),
    (140, 205, 140),
    (140, 160, 235),
)
GHOST_BROKEN_RGB: tuple[int, int, int] = (255, 120, 0)
#: The scene's arrows and curves, as the legend shows them (app/gui/scene.py draws them).
VELOCITY_RGB: tuple[int, int, int] = (230, 120, 20)
OMEGA_RGB: tuple[int, int, int] = (140, 60, 200)
ELLIPSE_RGB: tuple[int, int, int] = (30, 160, 90)
#: The workspace's colours by |sin θ2| (app/values/motion.py): singular, middle, well inside.
WORKSPACE_RGB: tuple[tuple[int, int, int], ...] = ((214, 40, 40), (235, 190, 40), (40, 160, 90))
#: The statics force at E in the scene: a colour of its own (the frames' axes are red, green,
#: blue; V_E orange, ω violet, the ellipse green).
FORCE_RGB: tuple[int, int, int] = (214, 0, 150)
