"""How often follow-me serves a class: the round plan and its slowdown under load.

A round moves the class's shared arm; each follower's sliders, readout and live
matrices are written every few rounds, the followers in turn, so that a round
writes about as many messages whatever the class's size. The plan slows down when
the GUI's event loop (which sends every tab's messages) falls behind.
"""

from __future__ import annotations

import math
from collections.abc import Iterable
from dataclasses import dataclass

__all__ = [
    "BROADCAST_HZ",
    "FLUSH_AFTER_S",
    "LAG_HIGH_S",
    "LAG_LOW_S",
    "LAG_ROUNDS",
    "LIVE_HZ",
    "MAX_SLOWDOWN",
    "READOUT_BUDGET",
    "STAGE_BUDGET",
    "YIELD_PER_ROUND_S",
    "RoundPlan",
    "next_slowdown",
    "round_plan",
    "sustained_lag",
]

BROADCAST_HZ = 30.0
#: The class's budget, in tab updates per second, before any slowing down (see
#: :func:`round_plan`). The shared arm goes to every tab of the class at once: it is
#: redrawn at most STAGE_BUDGET / tabs times a second (30 up to 80 tabs, 12 for 200).
STAGE_BUDGET = 2400.0
#: A follower's sliders and readout: READOUT_BUDGET / followers times a second at most
#: (every pose up to 40 followers, 6 a second for 200), the followers in turn.
READOUT_BUDGET = 1200.0
#: A follower's live matrices, at most this often (Hz), the followers in turn.
LIVE_HZ = 1.0
#: How late the GUI's event loop may run a callback (s) before the class is served more
#: slowly (fewer poses, never stale ones), and below which it is served faster again:
#: the plan adapts to the machine (a round's messages are sent by that loop).
LAG_HIGH_S = 0.04
LAG_LOW_S = 0.012
#: The lag the plan follows is the least of the last this many rounds': one late callback
#: (a garbage collection holding the GIL) does not slow the class, which would then take
#: five rounds to recover; a loop that stays behind for this many rounds does.
LAG_ROUNDS = 3
#: The slowest the plan goes: this many times fewer rounds and readouts than the budget.
MAX_SLOWDOWN = 8.0
#: Longest a round of the broadcast waits, in all, for students' own moves being refreshed
#: (the students exploring go first; the class's round is that much later).
YIELD_PER_ROUND_S = 0.02
#: After this long without a new pose, followers' throttled panels are brought up to date.
FLUSH_AFTER_S = 0.3


@dataclass(frozen=True)
class RoundPlan:
    """How a class is served.

    Attributes
    ----------
    period : float
        A round every ``period`` s (the shared arm moves).
    readout_every : int
        Each follower's sliders and readout every this many rounds, the followers in turn.
    live_every : int
        Each follower's live matrices every this many rounds, the followers in turn.
    """

    period: float
    readout_every: int
    live_every: int


def round_plan(tabs: int, followers: int, slowdown: float = 1.0) -> RoundPlan:
    """Plan a class's rounds within :data:`STAGE_BUDGET`, :data:`READOUT_BUDGET`, :data:`LIVE_HZ`.

    Parameters
    ----------
    tabs : int
        Tabs open in the class.
    followers : int
        Those of them following the instructor.
    slowdown : float
        Serve this many times more slowly than the budget allows (see
        :func:`next_slowdown`); 1 is the budget.

    Returns
    -------
    RoundPlan
        The period of a round and the turns of the followers' readouts and live matrices.

    Examples
    --------
    >>> round_plan(21, 20).readout_every
    1
    >>> round_plan(201, 200).readout_every
    2
    """
    period = max(1.0 / BROADCAST_HZ, tabs / STAGE_BUDGET * slowdown)
    readout_period = followers / READOUT_BUDGET * slowdown
    return RoundPlan(
        period=period,
        readout_every=max(1, math.ceil(readout_period / period - 1e-9)),
        live_every=max(1, math.ceil(1.0 / (LIVE_HZ * period) - 1e-9)),
    )


def sustained_lag(lags: Iterable[float]) -> float:
    """The lag (s) the plan follows: the least of the last :data:`LAG_ROUNDS` rounds'.

    Examples
    --------
    >>> sustained_lag([0.002, 0.45, 0.003])  # a garbage collection in the middle round
    0.002
    """
    recent = list(lags)[-LAG_ROUNDS:]
    return min(recent) if recent else 0.0


def next_slowdown(slowdown: float, lag: float) -> float:
    """Return the plan's next slowdown from the event loop's lag after a round.

    Parameters
    ----------
    slowdown : float
        The slowdown of the round just served, in [1, :data:`MAX_SLOWDOWN`].
    lag : float
        How late (s) the GUI's event loop runs a callback, sustained
        (:func:`sustained_lag`).

    Returns
    -------
    float
        Slower as soon as the loop falls behind (:data:`LAG_HIGH_S`), faster again,
        gently, once it keeps up (:data:`LAG_LOW_S`).
    """
    if lag > LAG_HIGH_S:
        return min(MAX_SLOWDOWN, slowdown * 1.25)
    if lag < LAG_LOW_S:
        return max(1.0, slowdown / 1.05)
    return slowdown
