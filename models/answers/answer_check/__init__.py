"""Check a student's answer to one result of the exercise, and say what is wrong with it.

Pure sympy (and numpy for the numeric probes); no web code. The app runs
:func:`check_text` in a worker process with a time limit (see :mod:`app.check`).

* :mod:`~models.answers.answer_check.catalogue`: the checkable results, by id;
* :mod:`~models.answers.answer_check.exact`: exact equality (the verdict);
* :mod:`~models.answers.answer_check.probing`: numeric probes at random configurations;
* :mod:`~models.answers.answer_check.diagnosis`: hints for a wrong answer;
* :mod:`~models.answers.answer_check.verdict`: reading, checking, the result.

The text is read by :mod:`models.answers.notation` (never ``eval``, ``sympify`` or ``parse_expr``),
which also holds the bounds on what it reads.
"""

from models.answers.answer_check.catalogue import (
    QUESTIONS,
    Confusion,
    Quantity,
    catalogue,
    course_name_symbols,
    course_names,
    install,
    name_quantity,
    quantities_by_question,
    siblings,
    tau_row_names,
)
from models.answers.answer_check.diagnosis import HINT_CODES, MAX_EXPANDED_TERMS, Issue
from models.answers.answer_check.exact import is_identically_zero
from models.answers.answer_check.probing import ALL_SYMBOLS, JOINT_SYMBOLS, PROBES
from models.answers.answer_check.verdict import (
    CheckResult,
    Verdict,
    check,
    check_text,
    parse_answer,
    read_answer,
    with_own_names,
)
from models.answers.answer_check.whole import (
    CHAINS,
    EntryResult,
    WholeResult,
    basis_names,
    check_whole,
    read_whole,
)

__all__ = [
    "ALL_SYMBOLS",
    "CHAINS",
    "HINT_CODES",
    "JOINT_SYMBOLS",
    "MAX_EXPANDED_TERMS",
    "PROBES",
    "QUESTIONS",
    "CheckResult",
    "Confusion",
    "EntryResult",
    "Issue",
    "Quantity",
    "Verdict",
    "WholeResult",
    "basis_names",
    "catalogue",
    "check",
    "check_text",
    "check_whole",
    "course_name_symbols",
    "course_names",
    "install",
    "is_identically_zero",
    "name_quantity",
    "parse_answer",
    "quantities_by_question",
    "read_answer",
    "read_whole",
    "siblings",
    "tau_row_names",
    "with_own_names",
]
