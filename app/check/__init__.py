""" "Check my answer": a student's formula against one result of the exercise, time-bounded
and shared fairly.

* :mod:`~app.check.answer`: :func:`check_answer` (``POST /api/check``, the GUI) and
  :func:`quantities`;
* :mod:`~app.check.pool`: the worker processes, the 1 s limit, a fair share per client;
* :mod:`~app.check.worker`: what a worker runs;
* :mod:`~app.check.render`: the answer and the hints as text and MathML, in the worker;
* :mod:`~app.check.texts`: the texts of ``content/``, filled with escaped values.
"""

from app.check.answer import (
    MAX_GRID,
    MAX_LENGTH,
    Checker,
    check_answer,
    label,
    quantities,
    quantity_or_error,
)
from app.check.pool import (
    CLIENT_LIMIT,
    POOL_SIZE,
    QUEUE_WAIT_S,
    STARTUP_TIMEOUT_S,
    TIMEOUT_S,
    CheckPool,
    pool,
    warm_up_now,
)
from app.check.render import plain
from app.check.texts import hint_texts
from app.check.worker import CHECK_JOB

__all__ = [
    "CHECK_JOB",
    "CLIENT_LIMIT",
    "MAX_GRID",
    "MAX_LENGTH",
    "POOL_SIZE",
    "QUEUE_WAIT_S",
    "STARTUP_TIMEOUT_S",
    "TIMEOUT_S",
    "CheckPool",
    "Checker",
    "check_answer",
    "hint_texts",
    "label",
    "plain",
    "pool",
    "quantities",
    "quantity_or_error",
    "warm_up_now",
]
