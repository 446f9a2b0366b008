"""Colours and display units of the panels and plots, in one place (a term of τ has the
same colour in the τ bars, the cycle's plots and the simulation's)."""

from __future__ import annotations

#: The four terms of τ = H q̈ + B [q̇²] + C [q̇ᵢq̇ⱼ] + G, and τ itself.
TERM_COLOURS: dict[str, str] = {
    "inertial": "#3b6fb6",
    "centrifugal": "#e08a1e",
    "coriolis": "#8e44ad",
    "gravity": "#2e8b57",
}
TAU_COLOUR = "#222222"
#: One colour per joint θ1, θ2, d3, θ4 in plots of q, q̇, powers.
JOINT_COLOURS: tuple[str, ...] = ("#3b6fb6", "#e08a1e", "#2e8b57", "#8e44ad")
#: Verdicts and levels.
GOOD = "#1e7a46"
WARNING = "#b36b00"
BAD = "#c62828"
NEUTRAL = "#3b6fb6"
#: The scene's arrows and curves, as the legend shows them (app/gui/scene.py draws them).
VELOCITY_RGB: tuple[int, int, int] = (230, 120, 20)
OMEGA_RGB: tuple[int, int, int] = (140, 60, 200)
ELLIPSE_RGB: tuple[int, int, int] = (30, 160, 90)
#: The workspace's colours by |sin θ2| (app/values/motion.py): singular, middle, well inside.
WORKSPACE_RGB: tuple[tuple[int, int, int], ...] = ((214, 40, 40), (235, 190, 40), (40, 160, 90))
#: The statics force at E in the scene: a colour of its own (the frames' axes are red, green,
#: blue; V_E orange, ω violet, the ellipse green).
FORCE_RGB: tuple[int, int, int] = (214, 0, 150)
#: Units of τ's entries, joint by joint (d3 is prismatic: a force).
TAU_UNITS: tuple[str, ...] = ("N·m", "N·m", "N", "N·m")
#: The joints as the course writes them, by their name in :data:`models.derivation.robot.JOINTS`.
JOINT_NAMES: dict[str, str] = {"theta1": "θ1", "theta2": "θ2", "d3": "d3", "theta4": "θ4"}
