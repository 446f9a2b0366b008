"""Colours of the panels and plots, in one place (a term of τ has the same colour in the τ
bars, the cycle's plots and the simulation's). Display units are in :mod:`app.values.units`.

Against :data:`LIGHT_BACKGROUNDS`, text colours reach 4.5:1 and the colours of bars and
curves 3:1 (WCAG 2.1 AA; ``tests/app/html/test_style.py``)."""

from __future__ import annotations

#: The four terms of τ = H q̈ + B [q̇²] + C [q̇ᵢq̇ⱼ] + G, and τ itself.
TERM_COLOURS: dict[str, str] = {
    "inertial": "#3b6fb6",
    "centrifugal": "#c97512",
    "coriolis": "#8e44ad",
    "gravity": "#2e8b57",
}
TAU_COLOUR = "#222222"
#: The stops' reaction, the fifth term of τ when a joint rests on its stop.
STOP_COLOUR = "#c0392b"
#: One colour per joint θ1, θ2, d3, θ4 in plots of q, q̇, powers.
JOINT_COLOURS: tuple[str, ...] = ("#3b6fb6", "#c97512", "#2e8b57", "#8e44ad")
#: Verdicts and levels (text on the panels' light boxes: at least 4.5:1, WCAG 2.1 AA).
GOOD = "#1e7a46"
WARNING = "#8a5300"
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
#: A leader line from a label moved aside back to the point it names (scene).
LEADER_RGB: tuple[int, int, int] = (120, 124, 132)
#: The workspace's colours by |sin θ2| (app/values/motion.py): singular, middle, well inside.
WORKSPACE_RGB: tuple[tuple[int, int, int], ...] = ((214, 40, 40), (235, 190, 40), (40, 160, 90))
#: The statics force at E in the scene: a colour of its own (the frames' axes are red, green,
#: blue; V_E orange, ω violet, the ellipse green).
FORCE_RGB: tuple[int, int, int] = (214, 0, 150)

#: The panels' light backgrounds that text is written on (white, a box, a bar's track).
LIGHT_BACKGROUNDS: tuple[str, ...] = ("#ffffff", BOX_BACKGROUND, BAR_TRACK)
#: Secondary text of viser's page (its labels, Mantine's "dimmed" grey #868e96 is 3.3:1).
DIMMED_TEXT = "#596069"
#: A filled red button (Mantine's red 6 under white text is 3.3:1; its red 9).
DANGER = "#c92a2a"
#: The outline of the focused control.
FOCUS = "#1c5fa8"
#: The shade at the edge of a formula's box that scrolls sideways, where more of it lies.
SCROLL_SHADE = "rgba(0, 0, 0, 0.4)"

#: Below this width (px) viser 1.1.1 shows its controls in a bottom sheet, not in panels:
#: Mantine's breakpoint ``xs`` (36em). The page is then a phone's (:func:`phone_css`).
PHONE_MAX_WIDTH_PX = 576
#: A phone's screen: the scene above, the sheet below (viser's sheet is at most 60 % high).
PHONE_SCENE_SHARE = 40


def page_css() -> str:
    """CSS inlined into viser's page (``app/server/serve.py``): contrast at 4.5:1 where
    viser's theme falls short, a visible focus, and the class of text for screen readers
    only (``app/static/a11y.js``). The selectors outrank Mantine's own (which its page
    writes after the head)."""
    return (
        'html:root[data-mantine-color-scheme="light"] {'
        f"--mantine-color-dimmed: {DIMMED_TEXT};"
        # viser makes the brand colour shade 8 of its palette and Mantine fills with shade
        # 6, lighter: white text on it, or it as text on white, is 3.5:1. Shade 8 is 5.2:1.
        "--mantine-color-custom-filled: var(--mantine-color-custom-8);"
        "--mantine-color-custom-filled-hover: var(--mantine-color-custom-9);"
        "--mantine-color-custom-outline: var(--mantine-color-custom-8);"
        "--mantine-color-custom-light-color: var(--mantine-color-custom-8);"
        "--mantine-color-anchor: var(--mantine-color-custom-8);"
        f"--mantine-color-red-filled: {DANGER};"
        "}"
        "[tabindex]:focus-visible, [role=button]:focus-visible, button:focus-visible, "
        "input:focus-visible, [role=slider]:focus-visible {"
        f"outline: 2px solid {FOCUS} !important; outline-offset: 2px;"
        "}"
        ".scara-sr-only {position: absolute; width: 1px; height: 1px; margin: -1px; "
        "padding: 0; overflow: hidden; clip: rect(0 0 0 0); white-space: nowrap; border: 0;}"
        + scroll_cue_css()
        + phone_css()
    )


def scroll_cue_css() -> str:
    """A box marked ``scara-scrolls`` (``app/static/a11y.js``: its formula is wider than it)
    shows a shade at each edge beyond which more of it lies: covers that scroll with the
    content hide the shade at an end that is reached. A phone shows no scrollbar at rest."""
    cover = f"{BOX_BACKGROUND} 40%, rgba(246, 248, 251, 0)"
    return (
        ".scara-scrolls {background:"
        f"linear-gradient(to right, {cover}) left center / 28px 100% no-repeat local,"
        f"linear-gradient(to left, {cover}) right center / 28px 100% no-repeat local,"
        f"radial-gradient(farthest-side at 0 50%, {SCROLL_SHADE}, rgba(0, 0, 0, 0))"
        " left center / 14px 100% no-repeat scroll,"
        f"radial-gradient(farthest-side at 100% 50%, {SCROLL_SHADE}, rgba(0, 0, 0, 0))"
        " right center / 14px 100% no-repeat scroll;}"
    )


def phone_css() -> str:
    """A phone's page (narrower than :data:`PHONE_MAX_WIDTH_PX`): the scene in the top
    :data:`PHONE_SCENE_SHARE` % of the screen, viser's bottom sheet across the whole width
    below it (viser makes it a 20em card at the lower right, over the scene), and in it each
    slider on a line of its own under its label, its number field beside it, wide enough
    for "−105.5", its thumb big enough for a finger. The selectors are viser 1.1.1's: the
    sheet is its one fixed paper at most 60 % high (``tests/browser/test_phone_and_tablet.py``
    measures the result)."""
    sheet = '.mantine-Paper-root[style*="position: fixed"][style*="max-height: 60%"]'
    row = f"{sheet} .mantine-Flex-root:has(> div > .mantine-Flex-root > .mantine-Slider-root)"
    return (
        f"@media (max-width: {PHONE_MAX_WIDTH_PX - 0.02}px) {{"
        f"#root {{height: {PHONE_SCENE_SHARE}% !important;}}"
        # The sheet closed (a tap on its handle) leaves the whole screen to the scene.
        f'#root:has({sheet} div[style*="width: 20em"] > [aria-hidden="true"])'
        " {height: 100% !important;}"
        f"{sheet} {{left: 0 !important; width: 100% !important;"
        f" max-height: {100 - PHONE_SCENE_SHARE}% !important;}}"
        f'{sheet} div[style*="width: 20em"] {{width: 100% !important;}}'
        # Mantine's scroll area grows to its widest formula (min-content): the sheet would
        # scroll sideways as a whole, its text cut. A formula's own box scrolls instead.
        f"{sheet} .mantine-ScrollArea-content {{min-width: 0 !important;}}"
        f"{row} {{flex-wrap: wrap;}}"
        f"{row} > div:first-child {{width: 100% !important;}}"
        f"{sheet} .mantine-Slider-root + .mantine-NumberInput-root {{width: 4.6rem !important;}}"
        f"{sheet} .mantine-Slider-root {{padding-top: 8px; padding-bottom: 8px;}}"
        f"{sheet} .mantine-Slider-thumb {{width: 1rem !important; height: 1.4rem !important;}}"
        "}"
    )
