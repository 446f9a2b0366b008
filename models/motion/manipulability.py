"""The manipulability ellipse of E's planar motion (numbers, from the Jacobian).

Joint speeds of unit norm ``‖(θ̇1, θ̇2)‖ = 1`` move E, in the horizontal plane,
on an ellipse whose semi-axes are the singular values of the planar block
``J_p`` (rows vx, vy; columns θ1, θ2) of ⁰J, along its left singular vectors.
At the stretched-arm singularity the smaller axis is zero: E cannot move
radially.
"""

from __future__ import annotations

from functools import lru_cache

import numpy as np
import numpy.typing as npt


def planar_ellipse(
    j_r0: npt.ArrayLike,
) -> tuple[npt.NDArray[np.float64], npt.NDArray[np.float64]]:
    """Return the planar manipulability ellipse of E.

    Parameters
    ----------
    j_r0 : array_like, shape (6, 4)
        ⁰J at the pose.

    Returns
    -------
    tuple of (ndarray, shape (2,), ndarray, shape (2, 2))
        The semi-axes (m/rad, largest first) and their unit directions (columns) in R0's xy.

    Examples
    --------
    >>> axes, directions = planar_ellipse([[0, 0, 0, 0], [0.6, 0.275, 0, 0]] + [[0] * 4] * 4)
    >>> bool(axes[1] < 1e-12)
    True
    """
    jp = np.asarray(j_r0, dtype=float)[:2, :2]
    u, sigma, _ = np.linalg.svd(jp)
    return sigma, u


@lru_cache(maxsize=8)
def _unit_circle(n: int) -> npt.NDArray[np.float64]:
    t = np.linspace(0.0, 2.0 * np.pi, n, endpoint=False)
    circle = np.vstack([np.cos(t), np.sin(t)])
    circle.setflags(write=False)
    return circle


def ellipse_points(
    centre: npt.ArrayLike, j_r0: npt.ArrayLike, scale: float = 1.0, n: int = 64
) -> npt.NDArray[np.float64]:
    """``n`` points of the ellipse around ``centre`` (3,), in a horizontal plane, shape (n, 3)."""
    axes, directions = planar_ellipse(j_r0)
    xy = directions @ (axes[:, None] * _unit_circle(n)) * scale
    c = np.asarray(centre, dtype=float)
    return np.column_stack([c[0] + xy[0], c[1] + xy[1], np.full(n, c[2])])
