"""Plots against time (uPlot, through viser), in one style for the cycle and the simulation:
a black time axis, one coloured curve per quantity, the legend with units.

The value axis is laid out here, not by uPlot: uPlot's default tick labels keep three
decimals (so a signal of 0.0001 reads 0, 0, 0, −0), its axis is 50 px wide whatever the
labels (a "−1000" loses its minus), and a constant signal gets a 0–100 axis. So each plot
gets a range around its data with a minimum span (:func:`value_range`), a unit scaled so
that its numbers are not all decimals (:func:`scaled_units`: mN·m, µm, mrad…), ticks at
round values labelled with as many decimals as their step needs (:func:`ticks`), and an
axis as wide as its longest label (:func:`axis_width`). All of it is plain JSON for uPlot
(a locked range, static splits and values), so it holds in every browser and language.
"""

from __future__ import annotations

import math
import re
from collections.abc import Sequence
from typing import Any

import numpy as np
import numpy.typing as npt
import viser

from app.html.style import AXIS

#: A curve: its legend (with its unit, or the plot's), its colour and its values, one per
#: time sample.
Curve = tuple[str, str, npt.ArrayLike]

#: The units a plot's values may be scaled to, smallest scale first: (factor, unit) at each
#: level (a unit missing from this table is never scaled).
UNIT_LADDERS: dict[str, tuple[tuple[float, str], ...]] = {
    "°": ((1.0, "°"), (math.pi / 180 * 1e3, "mrad"), (math.pi / 180 * 1e6, "µrad")),
    "°/s": ((1.0, "°/s"), (math.pi / 180 * 1e3, "mrad/s"), (math.pi / 180 * 1e6, "µrad/s")),
    "mm": ((1.0, "mm"), (1e3, "µm"), (1e6, "nm")),
    "mm/s": ((1.0, "mm/s"), (1e3, "µm/s"), (1e6, "nm/s")),
    "N·m": ((1.0, "N·m"), (1e3, "mN·m"), (1e6, "µN·m")),
    "N": ((1.0, "N"), (1e3, "mN"), (1e6, "µN")),
    "J": ((1.0, "J"), (1e3, "mJ"), (1e6, "µJ")),
    "W": ((1.0, "W"), (1e3, "mW"), (1e6, "µW")),
    "m²": ((1.0, "m²"), (1e6, "mm²")),
}
#: The smallest span a value axis shows, in the plot's unscaled units: a signal flatter than
#: this (a zero torque, a rounding residue) is drawn flat, in the middle of an axis of this
#: span, not magnified noise, and not uPlot's 0–100. Small enough for a tracking error of
#: a tenth of a micrometre to show as a curve.
MIN_SPAN: dict[str, float] = {"m²": 1e-6}
DEFAULT_MIN_SPAN = 1e-4
#: ... and at least this fraction of the signal's largest magnitude (a constant 0.089 m² is
#: shown on an axis of about 0.01 m², not 1e-4).
RELATIVE_MIN_SPAN = 0.1
#: A plot whose axis stays within ±this is shown in the next unit down (0.0894 m² reads well
#: in m², 0.004 N·m reads better as 4 mN·m).
SCALE_BELOW = 0.01
#: The most intervals between ticks on a value axis.
TICKS = 7
#: The value axis's width: its longest label at about this many CSS px per character
#: (12 px sans-serif digits are 6.7 px wide), plus the ticks and the gap.
CHAR_PX = 7.2
AXIS_EXTRA_PX = 26
MINUS = "\u2212"
#: The plot's padding (top, right, bottom, left; CSS px): room above the top tick's label,
#: which is centred on the plot's top edge.
PADDING_PX = (10, 24, 0, 0)
_UNIT = re.compile(r"\(([^()]*)\)\s*$")


def per_joint(labels: Sequence[str], colours: Sequence[str], values: npt.ArrayLike) -> list[Curve]:
    """One curve per column of ``values`` (shape (N, 4)), labelled and coloured joint by joint."""
    array = np.asarray(values, dtype=float)
    return [(n, c, array[:, j]) for j, (n, c) in enumerate(zip(labels, colours, strict=True))]


def unit_of(label: str) -> str | None:
    """The unit a legend ends with in brackets, ``"τ1 (N·m)"`` → ``"N·m"`` (None: none)."""
    match = _UNIT.search(label)
    return match.group(1) if match else None


def value_range(values: Sequence[npt.ArrayLike], min_span: float) -> tuple[float, float]:
    """The data's range (NaNs ignored), widened about its middle to at least ``min_span`` and
    :data:`RELATIVE_MIN_SPAN` of its largest magnitude; (−min_span/2, min_span/2) with no data."""
    finite = [a[np.isfinite(a)] for a in (np.asarray(v, dtype=float).ravel() for v in values)]
    data = np.concatenate(finite) if finite else np.zeros(0)
    if data.size == 0:
        return -min_span / 2, min_span / 2
    lo, hi = float(data.min()), float(data.max())
    span = max(hi - lo, min_span, RELATIVE_MIN_SPAN * max(abs(lo), abs(hi)))
    middle = (lo + hi) / 2
    return middle - span / 2, middle + span / 2


def scaled_units(
    units: Sequence[str], values: Sequence[npt.ArrayLike], min_span: float
) -> tuple[list[tuple[float, str]], tuple[float, float]]:
    """Each curve's (factor, unit) and the range in those units: the first level of
    :data:`UNIT_LADDERS` at which the axis reaches :data:`SCALE_BELOW` (or the last level)."""
    levels = min((len(UNIT_LADDERS[u]) for u in units if u in UNIT_LADDERS), default=1)
    for level in range(levels):
        scales = [UNIT_LADDERS[u][level] if u in UNIT_LADDERS else (1.0, u) for u in units]
        factor = max(f for f, _ in scales) if scales else 1.0
        scaled = [np.asarray(v, dtype=float) * f for v, (f, _) in zip(values, scales, strict=True)]
        lo, hi = value_range(scaled, min_span * factor)
        if max(abs(lo), abs(hi)) >= SCALE_BELOW or level == levels - 1:
            return scales, (lo, hi)
    raise AssertionError("unreachable")  # pragma: no cover


def _step(lo: float, hi: float, most: int) -> float:
    """The smallest round step (1, 2 or 5 × 10ⁿ) that cuts [lo, hi], widened to multiples
    of it, into at most ``most`` intervals."""
    power = 10.0 ** math.floor(math.log10((hi - lo) / most))
    while True:
        for m in (1.0, 2.0, 5.0):
            step = m * power
            if math.ceil(hi / step - 1e-9) - math.floor(lo / step + 1e-9) <= most:
                return step
        power *= 10.0


def number(value: float, decimals: int) -> str:
    """``value`` with ``decimals`` decimals, a true minus sign and never "−0"."""
    text = f"{value:.{decimals}f}"
    if float(text) == 0.0:
        text = text.lstrip("-")
    return text.replace("-", MINUS)


def ticks(
    lo: float, hi: float, count: int = TICKS
) -> tuple[tuple[float, float], list[float], list[str]]:
    """The axis range widened to round values, the ticks in it, and their labels, each with
    as many decimals as the step needs (so that no two labels read the same)."""
    step = _step(lo, hi, count)
    first, last = math.floor(lo / step + 1e-9), math.ceil(hi / step - 1e-9)
    decimals = max(0, -math.floor(math.log10(step) + 1e-9))
    splits = [round(k * step, decimals + 2) for k in range(first, last + 1)]
    labels = [number(v, decimals) for v in splits]
    return (splits[0], splits[-1]), splits, labels


def axis_width(labels: Sequence[str]) -> int:
    """CSS px for a value axis whose longest label is the longest of ``labels``."""
    return math.ceil(AXIS_EXTRA_PX + CHAR_PX * max((len(s) for s in labels), default=1))


def _relabel(text: str, old: str, new: str) -> str:
    return text if old == new else text.replace(f"({old})", f"({new})")


def time_plot(
    gui: viser.GuiApi,
    t: npt.ArrayLike,
    title: str,
    curves: Sequence[Curve],
    aspect: float = 2.2,
    unit: str | None = None,
    sync: str | None = None,
) -> Any:
    """A uPlot of ``curves`` against ``t`` (s); returns its handle.

    ``unit`` is the unit of the curves whose legend names none (default: the first curve's);
    ``sync`` names the group of plots whose cursors move together (one time, every plot).
    """
    plain = (
        unit if unit is not None else next(filter(None, map(unit_of, (c[0] for c in curves))), "")
    )
    units = [unit_of(label) or plain for label, _, _ in curves]
    min_span = min((MIN_SPAN.get(u, DEFAULT_MIN_SPAN) for u in units), default=DEFAULT_MIN_SPAN)
    scales, (lo, hi) = scaled_units(units, [y for _, _, y in curves], min_span)
    (lo, hi), splits, labels = ticks(lo, hi)
    shown = dict.fromkeys(u for u in (s for _, s in scales) if u)
    for old, (_, new) in zip(units, scales, strict=True):
        title = _relabel(title, old, new)
    series = (
        viser.uplot.Series(label="t (s)", stroke=AXIS),
        *(
            viser.uplot.Series(label=_relabel(label, old, new), stroke=colour)
            for (label, colour, _), old, (_, new) in zip(curves, units, scales, strict=True)
        ),
    )
    data = (
        np.asarray(t, dtype=float),
        *(np.asarray(y, dtype=float) * f for (_, _, y), (f, _) in zip(curves, scales, strict=True)),
    )
    value_axis: dict[str, Any] = {
        "splits": splits,
        "values": labels,
        "size": axis_width(labels),
        "label": ", ".join(shown),
        "labelSize": 22,
    }
    return gui.add_uplot(
        data,
        series,
        title=title,
        scales={"x": {"time": False}, "y": {"range": [lo, hi]}},
        axes=({}, value_axis),  # type: ignore[arg-type]
        cursor={"sync": {"key": sync}} if sync else None,  # type: ignore[typeddict-item]
        aspect=aspect,
        padding=PADDING_PX,
    )
