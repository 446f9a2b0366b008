"""Grading answer sheets: each answer checked by "check my answer", then marked.

A sheet (format: ``content/answer_sheet.example.toml``) is a list of (question, quantity,
answer) in the course's plain notation, and the points the instructor gives by hand.
Each answer goes to :func:`app.check.check_answer` (safe parsing, the same time limit per
check, in its worker processes); :func:`app.instructor.marking.mark` turns the verdicts
into points by the marking rule (``content/marking.toml``).

Nothing is lost: an unknown quantity, an unreadable formula or a check over its CPU-time
limit is an item of the result with its verdict ("unknown", "invalid", "unchecked"), never
an error. A mark does not depend on how busy the server is: a check the server could not
run yet ("busy") is asked again, and a sheet that cannot be checked completely within
:data:`GRADE_DEADLINE_S` raises :class:`Incomplete` rather than marking it with answers
left unchecked.
"""

from __future__ import annotations

import html
import threading
import time
from collections.abc import Callable, Iterable
from concurrent.futures import ThreadPoolExecutor
from typing import Any

from app.i18n import t
from app.instructor.marking import MarkingRule, load_marking_rule, mark
from app.instructor.sheet import VERDICTS, AnswerIn, Sheet
from models.answers.answer_check import CHAINS
from models.answers.notation import MAX_LENGTH
from models.answers.questions import QUESTION_IDS

#: Checks run at once: the checker has at most 4 worker processes.
PARALLEL_CHECKS = 4
#: Longest a sheet may wait for the checker when the server is busy, in seconds.
GRADE_DEADLINE_S = 600.0
#: Pause before asking again for a check the server was too busy to run, in seconds.
RETRY_PAUSE_S = 0.2
#: Checker statuses that say nothing of the answer: the server could not check it now.
NOT_NOW = frozenset({"busy", "error"})


class Incomplete(Exception):
    """The sheet could not be checked completely (the server busy or stopping): no marks."""


Checker = Callable[..., dict[str, Any]]


def _plain(text: str) -> str:
    return html.unescape(text)


def _checker() -> Checker:
    from app.check import check_answer  # imported late: it starts nothing until used

    return check_answer


def _unknown(answer: AnswerIn, lang: str) -> dict[str, Any]:
    """The item of an answer to a result, or a question, that does not exist."""
    if answer.question in QUESTION_IDS:
        message = t("grade_unknown", lang, quantity=answer.quantity, question=answer.question)
    else:
        message = t(
            "grade_unknown_question",
            lang,
            question=answer.question,
            questions=", ".join(QUESTION_IDS),
        )
    return {
        "verdict": "unknown",
        "status": "unknown",
        "message": message,
        "hint": None,
        "hints": [],
        "label": answer.quantity,
        "entries": {},
        "consistent": False,
    }


def _entries(r: dict[str, Any]) -> dict[str, str]:
    """The verdict on each entry of a matrix or vector checked whole (a cell of the vector
    Jacobian stands for three entries of ⁰J)."""
    entries: dict[str, str] = {}
    for row in r.get("grid") or []:
        for e in row:
            entries.update(
                e.get("parts")
                or {str(e.get("quantity")): "right" if e.get("verdict") == "right" else "wrong"}
            )
    return entries


def _item(r: dict[str, Any], answer: AnswerIn) -> dict[str, Any]:
    """The graded item of the checker's response ``r`` to ``answer``."""
    status = str(r.get("status"))
    if status == "checked":
        verdict = "right" if r.get("verdict") == "right" else "wrong"
    elif status == "invalid":
        verdict = "invalid"
    else:  # over the CPU-time limit: too complex to be checked
        verdict = "unchecked"
    return {
        "verdict": verdict,
        "convention": r.get("convention") if verdict == "right" else None,
        "status": status,
        "message": _plain(str(r.get("message", ""))),
        "hint": r.get("hint"),
        "hints": [_plain(str(h.get("text", ""))) for h in r.get("hints") or []],
        "label": str((r.get("label") or {}).get("text", answer.quantity)),
        "entries": _entries(r),
        "consistent": bool(r.get("consistent")),
    }


def check_item(
    answer: AnswerIn,
    lang: str,
    checker: Checker,
    own: Own = (),
    deadline: float | None = None,
    stopping: Callable[[], bool] = lambda: False,
) -> dict[str, Any]:
    """Check one answer of a sheet.

    Parameters
    ----------
    answer : AnswerIn
        The answer.
    lang : str
        The language of the messages.
    checker : Checker
        What checks it (:func:`app.check.check_answer`, or the cache's).
    own : Own
        The sheet's own answers to the names of a τ (see :func:`own_answers`).
    deadline : float or None
        A check the server could not run now is asked again until then
        (``time.monotonic()``), then :class:`Incomplete`.
    stopping : callable
        True when the server stops: :class:`Incomplete` at once.

    Returns
    -------
    dict
        ``verdict``, ``status``, ``message``, ``hint``, ``hints`` (plain text), ``label``,
        ``entries`` and ``consistent``. An unknown quantity is the verdict "unknown", not
        an error.
    """
    kwargs = {"own": dict(own)} if own else {}
    try:
        while True:
            r = checker(answer.question, answer.quantity, answer.answer, lang, **kwargs)
            if str(r.get("status")) not in NOT_NOW:
                break
            if stopping() or deadline is None or time.monotonic() > deadline:
                raise Incomplete(f"{answer.quantity}: the checker is {r.get('status')}")
            time.sleep(RETRY_PAUSE_S)
    except ValueError:  # an unknown quantity, or question
        return _unknown(answer, lang)
    return _item(r, answer)


#: A sheet's own answers given with a τ: ((name, text), …), sorted (a key of the cache).
Own = tuple[tuple[str, str], ...]


def own_answers(sheet: Sheet, answer: AnswerIn) -> Own:
    """Return the sheet's own answers to the names a τᵢ may use.

    A τ that uses H or G is then read with the sheet's own values, and its expected value
    moves with them: an error of 3(a) or 3(b) is not counted twice.

    Parameters
    ----------
    sheet : Sheet
        The sheet.
    answer : AnswerIn
        One of its answers.

    Returns
    -------
    Own
        ``(("H11", text), ("G1", text)…)``: the last answer to each (Hⱼᵢ stands for Hᵢⱼ, H
        being symmetric); empty unless ``answer`` is a τᵢ.
    """
    # The sheet's last answer to each quantity (one too long to be read is no own answer:
    # the checker would refuse it, and the derived value is used instead).
    last = {
        a.quantity: a.answer
        for a in sheet.answers
        if isinstance(a.answer, str) and len(a.answer) <= MAX_LENGTH
    }
    if answer.quantity in CHAINS:
        # ⁰A₂, ⁰A₃, ⁰A₄: the sheet's own factors, for the carried-forward error.
        factors = {f for chain in CHAINS[answer.quantity] for f in chain}
        return tuple(sorted((f, last[f]) for f in factors if f in last))
    if answer.question != "3c" or answer.quantity not in ("tau1", "tau2", "tau3", "tau4"):
        return ()
    row = int(answer.quantity[3:]) - 1
    out: list[tuple[str, str]] = []
    for j in range(4):
        text = last.get(f"H[{row},{j}]", last.get(f"H[{j},{row}]"))
        if text is not None:
            out.append((f"H{row + 1}{j + 1}", text))
    if f"G[{row}]" in last:
        out.append((f"G{row + 1}", last[f"G[{row}]"]))
    return tuple(sorted(out))


def sheet_checks(sheet: Sheet) -> list[tuple[AnswerIn, str, Own]]:
    """Return every check a sheet needs: each answer, its language, and its own answers (τ)."""
    return [(a, sheet.lang, own_answers(sheet, a)) for a in sheet.answers]


class CheckCache:
    """Checks of distinct (question, quantity, answer, lang), run once each, in parallel.

    A class often gives the same answer to a result: it is checked once. ``on_done`` is
    called after each answer (a progress bar)."""

    def __init__(
        self,
        checker: Checker | None = None,
        parallel: int = PARALLEL_CHECKS,
        deadline_s: float = GRADE_DEADLINE_S,
        stopping: Callable[[], bool] = lambda: False,
    ) -> None:
        self.checker = checker or _checker()
        self.parallel = parallel
        self.deadline_s = deadline_s
        self.stopping = stopping
        self._results: dict[tuple[str, str, str, str], dict[str, Any]] = {}
        self._lock = threading.Lock()

    def _key(self, a: AnswerIn, lang: str, own: Own = ()) -> tuple[Any, ...]:
        return (a.question, a.quantity, a.key(), lang, own)

    def run(
        self,
        answers: Iterable[tuple[AnswerIn, str, Own]],
        on_done: Callable[[], None] | None = None,
    ) -> None:
        """Check every (answer, lang, own answers) not yet checked (see
        :func:`sheet_checks`); the first alone (it starts the checker's workers), then
        :attr:`parallel` at a time. :class:`Incomplete` if one could not be checked (nothing
        is kept of a sheet half checked)."""
        deadline = time.monotonic() + self.deadline_s
        todo: list[tuple[AnswerIn, str, Own]] = []
        seen: set[tuple[Any, ...]] = set()
        repeats = 0
        for a, lang, own in answers:
            key = self._key(a, lang, own)
            if key in self._results or key in seen:
                repeats += 1
                continue
            seen.add(key)
            todo.append((a, lang, own))

        failed = threading.Event()  # one answer could not be checked: stop the others

        def stop() -> bool:
            return failed.is_set() or self.stopping()

        def one(item: tuple[AnswerIn, str, Own]) -> None:
            a, lang, own = item
            try:
                result = check_item(a, lang, self.checker, own, deadline, stop)
            except Incomplete:
                failed.set()
                raise
            with self._lock:
                self._results[self._key(a, lang, own)] = result
            if on_done:
                on_done()

        if todo:
            one(todo[0])
            with ThreadPoolExecutor(self.parallel, thread_name_prefix="scara-grade") as pool:
                list(pool.map(one, todo[1:]))
        if on_done:
            for _ in range(repeats):
                on_done()

    def result(self, a: AnswerIn, lang: str, own: Own = ()) -> dict[str, Any]:
        return dict(self._results[self._key(a, lang, own)])


def graded(sheet: Sheet, cache: CheckCache, rule: MarkingRule | None = None) -> dict[str, Any]:
    """Mark a sheet whose answers ``cache`` has checked.

    Parameters
    ----------
    sheet : Sheet
        The sheet.
    cache : CheckCache
        The checks, already run.
    rule : MarkingRule or None
        The marking rule (``content/marking.toml`` when None).

    Returns
    -------
    dict
        As :func:`grade`.
    """
    rule = rule or load_marking_rule()
    items = []
    for a in sheet.answers:
        r = cache.result(a, sheet.lang, own_answers(sheet, a))
        items.append(
            {
                "question": a.question,
                "quantity": a.quantity,
                "label": r["label"],
                "answer": a.shown(),
                **{
                    k: r[k]
                    for k in (
                        "verdict",
                        "status",
                        "message",
                        "hint",
                        "hints",
                        "entries",
                        "consistent",
                    )
                },
                "convention": r.get("convention"),
            }
        )
    marks = mark(items, dict(sheet.by_hand), rule)
    for item in items:
        if not item["counted"]:
            item["hints"] = [t("grade_superseded", sheet.lang), *item["hints"]]
        elif not item["marked"] and item["verdict"] != "unknown":
            item["hints"] = [t("grade_not_marked", sheet.lang), *item["hints"]]
    counts = {v: sum(1 for i in items if i["verdict"] == v) for v in VERDICTS}
    return {
        "student": sheet.student,
        "student_id": sheet.student_id,
        "lang": sheet.lang,
        "items": items,
        **marks,
        "counts": counts,
        "marking_rule": rule.source,
    }


def grade(
    sheet: Sheet,
    rule: MarkingRule | None = None,
    checker: Checker | None = None,
    cache: CheckCache | None = None,
    on_done: Callable[[], None] | None = None,
) -> dict[str, Any]:
    """Check and mark one sheet; ``on_done()`` is called after each answer is checked (one
    call per answer of the sheet: progress).

    Parameters
    ----------
    sheet : Sheet
        The sheet.
    rule : MarkingRule or None
        The marking rule (``content/marking.toml`` when None).
    checker : Checker or None
        What checks an answer (:func:`app.check.check_answer` when None).
    cache : CheckCache or None
        Checks shared with other sheets.

    Returns
    -------
    dict
        ``items`` (in the sheet's order: ``question``, ``quantity``, ``label``, ``answer``
        (HTML-escaped), ``verdict`` (right, wrong, invalid, unknown or unchecked), ``status``,
        ``message``, ``hint`` (code), ``hints`` (texts), ``counted``, ``marked``, ``points``),
        ``points`` by question, ``by_hand``, ``total``, ``out_of``, ``counts`` by verdict and
        ``marking_rule``.

    Raises
    ------
    FieldError
        Naming ``by_hand.<question>`` when the points given by hand exceed the rule's.
    Incomplete
        When the sheet could not be checked completely.
    """
    rule = rule or load_marking_rule()
    mark([], dict(sheet.by_hand), rule)  # refuse bad by-hand points before checking
    cache = cache or CheckCache(checker)
    cache.run(sheet_checks(sheet), on_done)
    return graded(sheet, cache, rule)
