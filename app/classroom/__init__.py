"""Classroom mode: one server for a whole class, led by an instructor who holds a key.

- :mod:`app.classroom.access`: the key, its back-off and lockout, and the link token;
- :mod:`app.classroom.plan`: how often follow-me serves the class (the round plan);
- :mod:`app.classroom.membership`: who is in the class, who leads, who follows, and
  the follow-me broadcast.
"""

from app.classroom.access import (
    ADDRESS_FAILURES_PER_MINUTE,
    MAX_KEY_LENGTH,
    MAX_LOCKOUT_S,
    KeyGuard,
    Login,
    NotInstructor,
    new_key,
    new_token,
    token_matches,
)
from app.classroom.membership import Classroom, Member, Stage
from app.classroom.plan import (
    BROADCAST_HZ,
    FLUSH_AFTER_S,
    LAG_HIGH_S,
    LAG_LOW_S,
    LAG_ROUNDS,
    LIVE_HZ,
    MAX_SLOWDOWN,
    READOUT_BUDGET,
    STAGE_BUDGET,
    YIELD_PER_ROUND_S,
    RoundPlan,
    next_slowdown,
    round_plan,
    sustained_lag,
)

__all__ = [
    "ADDRESS_FAILURES_PER_MINUTE",
    "BROADCAST_HZ",
    "FLUSH_AFTER_S",
    "LAG_HIGH_S",
    "LAG_LOW_S",
    "LAG_ROUNDS",
    "LIVE_HZ",
    "MAX_KEY_LENGTH",
    "MAX_LOCKOUT_S",
    "MAX_SLOWDOWN",
    "READOUT_BUDGET",
    "STAGE_BUDGET",
    "YIELD_PER_ROUND_S",
    "Classroom",
    "KeyGuard",
    "Login",
    "Member",
    "NotInstructor",
    "RoundPlan",
    "Stage",
    "new_key",
    "new_token",
    "next_slowdown",
    "round_plan",
    "sustained_lag",
    "token_matches",
]
