"""The marking rule: how each question's points are shared among its results.

Read from ``content/marking.toml`` (the rule itself is written there, for the instructor),
or from an instructor's own copy. No checking here: :func:`mark` turns the verdicts of
the checked answers into points.

Examples
--------
>>> from models.answers.questions import QUESTION_IDS
>>> rule = load_marking_rule()
>>> rule.out_of, tuple(q.id for q in rule.questions) == QUESTION_IDS
(16, True)
>>> float(rule.question("2c").points), float(rule.question("2c").by_hand)
(2.0, 0.0)
"""

from __future__ import annotations

import tomllib
from dataclasses import dataclass
from fractions import Fraction
from functools import lru_cache
from pathlib import Path
from typing import Any

from content import load
from models.errors import FieldError


@dataclass(frozen=True)
class MarkedResult:
    """A result that earns ``weight`` shares when any of its ``quantities`` is answered right;
    ``other_convention`` of them (0 to 1) for an answer right in another convention (the DH
    table of 1(a))."""

    quantities: tuple[str, ...]
    weight: Fraction
    other_convention: Fraction = Fraction(1)


@dataclass(frozen=True)
class QuestionRule:
    """A question's points: ``by_hand`` given by the instructor, the rest shared by weight."""

    id: str
    points: Fraction
    by_hand: Fraction
    results: tuple[MarkedResult, ...]

    @property
    def automatic(self) -> Fraction:
        """The points the answers checked earn, at most."""
        return self.points - self.by_hand

    def share(self, result: MarkedResult) -> Fraction:
        """The points ``result`` earns when answered right."""
        total = sum((r.weight for r in self.results), Fraction(0))
        return self.automatic * result.weight / total if total else Fraction(0)


#: The share of a result's points for an answer consistent with the sheet's own earlier
#: answers (a "report d'erreur"), unless the rule says otherwise.
CARRIED_FORWARD = Fraction(1, 2)


@dataclass(frozen=True)
class MarkingRule:
    """The marking rule of every question, in the exercise's order.

    ``carried_forward``: the share of its points a wrong result earns when it is consistent
    with the sheet's own earlier answers (⁰A₄ the product of the sheet's own ⁰A₃ and ³A₄);
    0 turns it off.
    """

    questions: tuple[QuestionRule, ...]
    source: str
    carried_forward: Fraction = CARRIED_FORWARD

    @property
    def out_of(self) -> int | float:
        """The total the marks are out of."""
        return _number(sum((q.points for q in self.questions), Fraction(0)))

    def question(self, question_id: str) -> QuestionRule:
        """The rule of ``question_id``; KeyError if there is none."""
        for q in self.questions:
            if q.id == question_id:
                return q
        raise KeyError(question_id)

    def marked_quantities(self) -> dict[str, str]:
        """Every quantity the rule marks, with its question."""
        return {x: q.id for q in self.questions for r in q.results for x in r.quantities}


def _number(x: Fraction) -> int | float:
    """A Fraction as an int when whole, else a float rounded to 3 decimals."""
    return int(x) if x.denominator == 1 else round(float(x), 3)


def _fraction(value: Any, where: str) -> Fraction:
    if isinstance(value, Fraction):
        return value
    if isinstance(value, bool) or not isinstance(value, int | float):
        raise ValueError(f"{where}: expected a number, got {value!r:.40}")
    f = Fraction(str(value))
    if f < 0:
        raise ValueError(f"{where}: must be zero or positive, got {value}")
    return f


def _result(item: Any, where: str) -> MarkedResult:
    if isinstance(item, str):
        return MarkedResult((item,), Fraction(1))
    keys = {"any_of", "weight", "other_convention"}
    if isinstance(item, dict) and set(item) <= keys and "any_of" in item:
        ids = item["any_of"]
        if not isinstance(ids, list) or not ids or not all(isinstance(x, str) for x in ids):
            raise ValueError(f"{where}.any_of: expected a list of quantity ids")
        other = _fraction(item.get("other_convention", 1), f"{where}.other_convention")
        if other > 1:
            raise ValueError(f"{where}.other_convention: a share from 0 to 1, got {other}")
        return MarkedResult(tuple(ids), _fraction(item.get("weight", 1), f"{where}.weight"), other)
    raise ValueError(
        f"{where}: expected a quantity id or "
        "{ any_of = [...], weight = w[, other_convention = s] }"
    )


def parse_marking_rule(data: dict[str, Any], source: str) -> MarkingRule:
    """Read a marking rule from its TOML data.

    Parameters
    ----------
    data : dict
        The parsed TOML.
    source : str
        Where it comes from, for the messages.

    Returns
    -------
    MarkingRule
        The rule.

    Raises
    ------
    ValueError
        Naming ``source`` and the place of a mistake.
    """
    questions = []
    for k, q in enumerate(data.get("question", [])):
        where = f"{source}: question[{k}]"
        if not isinstance(q, dict) or set(q) - {"id", "points", "by_hand", "results"}:
            raise ValueError(f"{where}: expected id, points, by_hand and results")
        points = _fraction(q.get("points"), f"{where}.points")
        by_hand = _fraction(q.get("by_hand", 0), f"{where}.by_hand")
        if by_hand > points:
            raise ValueError(f"{where}.by_hand: more than the question's {q['points']} points")
        results = tuple(
            _result(item, f"{where}.results[{i}]") for i, item in enumerate(q.get("results", []))
        )
        if by_hand < points and not any(r.weight for r in results):
            raise ValueError(f"{where}: points left to share but no result to share them")
        questions.append(QuestionRule(str(q.get("id")), points, by_hand, results))
    if not questions:
        raise ValueError(f"{source}: no [[question]]")
    carried = _fraction(data.get("carried_forward", CARRIED_FORWARD), f"{source}: carried_forward")
    if carried > 1:
        raise ValueError(f"{source}: carried_forward: a share of the points, at most 1")
    return MarkingRule(tuple(questions), source, carried)


@lru_cache(maxsize=1)
def load_marking_rule() -> MarkingRule:
    """The marking rule of ``content/marking.toml``."""
    return parse_marking_rule(load("marking.toml"), "content/marking.toml")


def read_marking_rule(path: Path) -> MarkingRule:
    """Read an instructor's own marking rule from ``path``; ValueError with a one-line reason."""
    try:
        data = tomllib.loads(path.read_text("utf-8"))
    except (OSError, UnicodeDecodeError, tomllib.TOMLDecodeError) as exc:
        raise ValueError(f"{path}: {exc}") from None
    return parse_marking_rule(data, str(path))


def _check_by_hand(by_hand: dict[str, float], rule: MarkingRule) -> None:
    """FieldError unless each of the instructor's points is within its question's ``by_hand``."""
    for qid, value in by_hand.items():
        field = f"by_hand.{qid}"
        try:
            allowed = rule.question(qid).by_hand
        except KeyError:
            raise FieldError(field, f"{field}: no such question in the marking rule") from None
        if _fraction(value, field) > allowed:
            raise FieldError(field, f"{field}: at most {_number(allowed)} points, got {value}")


def _flag(items: list[dict[str, Any]], marked: dict[str, str]) -> None:
    """Set each item's ``counted`` (no later answer to its quantity), ``marked`` (the rule
    marks its quantity, or an entry of it) and ``points`` (0 until earned)."""
    last = {item["quantity"]: k for k, item in enumerate(items)}
    for k, item in enumerate(items):
        item["counted"] = last[item["quantity"]] == k
        entries = item.get("entries") or {}
        item["marked"] = marked.get(item["quantity"]) == item["question"] or any(
            marked.get(x) == item["question"] for x in entries
        )
        item["points"] = 0


def _right_answers(
    items: list[dict[str, Any]], marked: dict[str, str], rule: MarkingRule
) -> dict[str, tuple[int, Fraction]]:
    """Each marked quantity answered right: the item that answered it, and the share it earns.

    Each counted answer's verdict on each quantity it answers: its own, and for a matrix or
    vector checked whole, each entry's (an entry answered on its own, later, counts last).
    """
    right: dict[str, tuple[int, Fraction]] = {}
    for k, item in enumerate(items):
        if not (item["counted"] and item["marked"]):
            continue
        answered = {item["quantity"]: item["verdict"], **(item.get("entries") or {})}
        carried = bool(item.get("consistent"))
        for x, verdict in answered.items():
            if marked.get(x) != item["question"]:
                continue
            if verdict == "right":
                right[x] = (k, Fraction(1))
            elif carried and rule.carried_forward:
                right[x] = (k, rule.carried_forward)
            else:
                right.pop(x, None)
    return right


def _earned(
    q: QuestionRule,
    items: list[dict[str, Any]],
    right: dict[str, tuple[int, Fraction]],
    by_hand: float,
) -> Fraction:
    """The points of question ``q``; each result's share is added to the item that earned it."""
    earned = Fraction(str(by_hand))
    for result in q.results:
        hits = [right[x] for x in result.quantities if x in right]
        if not hits:
            continue

        def factor(hit: tuple[int, Fraction], result: MarkedResult = result) -> Fraction:
            k, part = hit
            other = items[k].get("convention") == "other"
            return part * (result.other_convention if other else Fraction(1))

        best = max(hits, key=lambda h: (factor(h), -h[0]))
        share = q.share(result) * factor(best)
        earned += share
        first = items[best[0]]
        first["points"] = _number(Fraction(str(first["points"])) + share)
    return earned


def mark(
    items: list[dict[str, Any]], by_hand: dict[str, float], rule: MarkingRule
) -> dict[str, Any]:
    """Mark one sheet from its checked answers.

    Parameters
    ----------
    items : list of dict
        The checked answers, in the sheet's order. Each needs ``question``, ``quantity``
        and ``verdict`` (and ``convention``, "other" for a DH table right in another
        convention, which earns the result's ``other_convention`` share). This sets its
        ``counted`` (False when a later answer to the same quantity supersedes it),
        ``marked`` (the rule marks its quantity) and ``points`` (what it earned).
    by_hand : dict
        The instructor's points by question, each at most the question's ``by_hand``.
    rule : MarkingRule
        How each question's points are shared among its results.

    Returns
    -------
    dict
        ``points`` (by question), ``by_hand``, ``total`` and ``out_of``.

    Raises
    ------
    FieldError
        Naming ``by_hand.<question>`` for points by hand the rule does not allow.
    """
    _check_by_hand(by_hand, rule)
    marked = rule.marked_quantities()
    _flag(items, marked)
    right = _right_answers(items, marked, rule)
    points = {q.id: _earned(q, items, right, by_hand.get(q.id, 0)) for q in rule.questions}
    return {
        "points": {qid: _number(p) for qid, p in points.items()},
        "by_hand": {qid: by_hand.get(qid, 0) for qid in points if rule.question(qid).by_hand},
        "total": _number(sum(points.values(), Fraction(0))),
        "out_of": rule.out_of,
    }
