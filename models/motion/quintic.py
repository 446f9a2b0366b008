"""The rest-to-rest quintic (minimum-jerk) profile and the shortest duration the i600's
limits allow it.

    q(t) = q0 + (q1 - q0) p(s),  p(s) = 10 s³ - 15 s⁴ + 6 s⁵,  s = (t - t0) / D.

p' peaks at 15/8 and |p''| at 10/√3, so a segment of duration D moving joint j by Δj has
peak speed 15/8 |Δj| / D and peak acceleration (10/√3) |Δj| / D². The i600 publishes no
joint accelerations, so :data:`MAX_ACCELERATION` is this module's choice: each joint reaches
its top speed in :data:`ACCELERATION_TIME` = 0.1 s.

>>> p, dp, ddp = quintic(np.array([0.0, 0.5, 1.0]))
>>> p.tolist(), dp.tolist()
([0.0, 0.5, 1.0], [0.0, 1.875, 0.0])
"""

from __future__ import annotations

import math

import numpy as np
import numpy.typing as npt

from models.derivation.robot import JOINTS

FloatArray = npt.NDArray[np.float64]

#: Time (s) in which each joint could reach its top speed: sets :data:`MAX_ACCELERATION`.
ACCELERATION_TIME = 0.1
#: Top joint speeds (rad/s, rad/s, m/s, rad/s) of the i600, from
#: :data:`models.derivation.robot.JOINTS`.
MAX_SPEED: tuple[float, ...] = tuple(j.max_speed for j in JOINTS)
#: Top joint accelerations (rad/s², rad/s², m/s², rad/s²): this module's choice, v_max / 0.1 s.
MAX_ACCELERATION: tuple[float, ...] = tuple(v / ACCELERATION_TIME for v in MAX_SPEED)
#: The fraction of each speed and acceleration limit a segment may use at its peak.
LIMIT_FRACTION = 0.95

#: Peak of p'(s) and of |p''(s)| for the quintic p(s) = 10 s³ - 15 s⁴ + 6 s⁵.
QUINTIC_PEAK_SPEED = 15.0 / 8.0
QUINTIC_PEAK_ACCELERATION = 10.0 / math.sqrt(3.0)


def quintic(s: FloatArray) -> tuple[FloatArray, FloatArray, FloatArray]:
    """p(s), p'(s), p''(s) of the rest-to-rest quintic, for s in [0, 1]."""
    s2 = s * s
    p = s2 * s * (10.0 + s * (-15.0 + 6.0 * s))
    dp = 30.0 * s2 * (1.0 - s) ** 2
    ddp = 60.0 * s * (1.0 - s) * (1.0 - 2.0 * s)
    return p, dp, ddp


def quintic_duration(
    dq: npt.ArrayLike,
    max_speed: npt.ArrayLike = MAX_SPEED,
    max_acceleration: npt.ArrayLike = MAX_ACCELERATION,
    fraction: float = LIMIT_FRACTION,
) -> float:
    """The shortest duration (s) of a rest-to-rest quintic moving the joints by ``dq``.

    Parameters
    ----------
    dq : array_like, shape (4,)
        Joint displacements (rad, rad, m, rad).
    max_speed, max_acceleration : array_like, shape (4,)
        Limits (SI); the peaks stay at or below ``fraction`` of them.
    fraction : float
        In (0, 1].

    Returns
    -------
    float
        max over joints of 15/8 |Δ| / (f v) and √((10/√3) |Δ| / (f a)); 0 if dq = 0.
    """
    d = np.abs(np.asarray(dq, dtype=float))
    v = fraction * np.asarray(max_speed, dtype=float)
    a = fraction * np.asarray(max_acceleration, dtype=float)
    by_speed = QUINTIC_PEAK_SPEED * d / v
    by_acceleration = np.sqrt(QUINTIC_PEAK_ACCELERATION * d / a)
    return float(max(by_speed.max(), by_acceleration.max()))
