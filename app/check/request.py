"""What a check is asked: :class:`AnswerToCheck`, one value for every caller of the check and
for the GUI process's pipe, and :data:`Checker`, what answers one."""

from __future__ import annotations

from collections.abc import Callable, Mapping
from dataclasses import dataclass
from typing import Any

#: An answer: a formula, or a whole matrix or vector as a grid of entries.
Answer = str | list[list[str]]

#: What answers "check my answer": :func:`app.check.check_answer`, or its stand-in in the GUI
#: process (:class:`app.server.gui_process.RemoteChecker`), called with the fields of a
#: :class:`AnswerToCheck` (``question, quantity, answer, lang, client``, and ``own`` by keyword).
Checker = Callable[..., dict[str, Any]]


@dataclass(frozen=True)
class AnswerToCheck:
    """One answer to check (pickled through the GUI process's pipe).

    Attributes
    ----------
    question : str or None
        The question the quantity belongs to (``"1a"`` … ``"3c"``); None: the quantity's own.
    quantity : str
        The catalogue's name of the result (``"A04[0,3]"``, ``"tau1"``…), or ``"dh_table"``
        (a table of cells) or ``"run_model"`` (``{"tau": [4 texts], "q", "qd"}``, or ``"B"``
        and ``"C"`` for τ).
    answer : Answer, or a mapping for ``"run_model"``
        The student's text in the course's notation, or for a whole a grid of texts.
    lang : str
        ``"fr"`` or ``"en"``: the language of the response's sentences.
    client : str or None
        Who asks, for a fair share of the workers (a student's address, a tab, or
        ``"instructor"``); None, for trusted callers such as the CLI's grading, has no limit.
    own : mapping or None
        For a τ, a sheet's own answers to the names it may use (``{"H11": text}``), read in
        the worker (see :func:`models.answers.answer_check.with_own_names`).
    """

    question: str | None
    quantity: str
    answer: Any
    lang: str = "fr"
    client: str | None = None
    own: Mapping[str, Any] | None = None

    def ask(self, checker: Checker) -> dict[str, Any]:
        """``checker``'s response to this request (``own`` only when there is one, so that a
        checker that knows nothing of it is called as before)."""
        kwargs = {"own": self.own} if self.own else {}
        return checker(self.question, self.quantity, self.answer, self.lang, self.client, **kwargs)
