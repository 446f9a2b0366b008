""" "Check my answer": a student's formula against one result of the exercise, time-bounded
and shared fairly.

* :mod:`~app.check.answer`: :func:`check_answer` (``POST /api/check``, the GUI) and
  :func:`quantities`;
* :mod:`~app.check.request`: :class:`AnswerToCheck`, what a check is asked;
* :mod:`~app.check.pool`: the worker processes (checks, and the API's heavy jobs of
  :mod:`~app.check.jobs`), their CPU-time limits, a fair share per student;
* :mod:`~app.check.worker`: what a worker runs;
* :mod:`~app.check.render`: the answer and the hints as text and MathML, in the worker;
* :mod:`~app.check.texts`: the texts of ``content/``, filled with escaped values.
"""

from app.check.answer import (
    MAX_GRID,
    MAX_LENGTH,
    check_answer,
    label,
    quantities,
    quantity_or_error,
    submit_check,
)
from app.check.pool import (
    CLIENT_LIMIT,
    POOL_SIZE,
    QUEUE_LIMIT,
    QUEUE_WAIT_S,
    RETRY_AFTER_S,
    STARTUP_TIMEOUT_S,
    TIMEOUT_S,
    WorkerPool,
    pool,
    warm_up_now,
)
from app.check.render import plain
from app.check.request import AnswerToCheck, Checker
from app.check.texts import hint_texts
from app.check.worker import CHECK_JOB

__all__ = [
    "CHECK_JOB",
    "CLIENT_LIMIT",
    "MAX_GRID",
    "MAX_LENGTH",
    "POOL_SIZE",
    "QUEUE_LIMIT",
    "QUEUE_WAIT_S",
    "RETRY_AFTER_S",
    "STARTUP_TIMEOUT_S",
    "TIMEOUT_S",
    "AnswerToCheck",
    "Checker",
    "WorkerPool",
    "check_answer",
    "hint_texts",
    "label",
    "plain",
    "pool",
    "quantities",
    "quantity_or_error",
    "submit_check",
    "warm_up_now",
]
