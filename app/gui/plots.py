"""Plots against time (uPlot, through viser), in one style for the cycle and the simulation:
a black time axis, one coloured curve per quantity, the legend with units."""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

import numpy as np
import numpy.typing as npt
import viser

from app.html.style import AXIS

#: A curve: its legend (with its unit), its colour and its values, one per time sample.
Curve = tuple[str, str, npt.ArrayLike]


def per_joint(labels: Sequence[str], colours: Sequence[str], values: npt.ArrayLike) -> list[Curve]:
    """One curve per column of ``values`` (shape (N, 4)), labelled and coloured joint by joint."""
    array = np.asarray(values, dtype=float)
    return [(n, c, array[:, j]) for j, (n, c) in enumerate(zip(labels, colours, strict=True))]


def time_plot(
    gui: viser.GuiApi, t: npt.ArrayLike, title: str, curves: Sequence[Curve], aspect: float = 2.2
) -> Any:
    """A uPlot of ``curves`` against ``t`` (s); returns its handle."""
    series = (
        viser.uplot.Series(label="t (s)", stroke=AXIS),
        *(viser.uplot.Series(label=label, stroke=colour) for label, colour, _ in curves),
    )
    data = (np.asarray(t, dtype=float), *(np.asarray(y, dtype=float) for _, _, y in curves))
    return gui.add_uplot(data, series, title=title, scales={"x": {"time": False}}, aspect=aspect)
