"""The exercise's text as data: statement, printed answers' prose, errata explanations.

Reads ``content/exercise.fr.toml``, ``content/exercise.en.toml`` and
``content/errata.toml`` into frozen dataclasses. No algebra here: the printed
formulas are in ``content/printed_answers.toml`` (see :mod:`models.answers.printed_answers`),
which a :class:`Question` refers to by id, and the errata are *found* by
:func:`models.answers.printed_answers.errata`; this module only carries their explanations.

Every string may hold LaTeX between ``$...$``; paragraphs are separated by a blank line.

Examples
--------
>>> from models.answers.questions import QUESTION_IDS
>>> ex = load_exercise("en")
>>> tuple(q.id for q in ex.questions) == QUESTION_IDS
True
>>> ex.question("3c").points
2
>>> load_erratum("3c.tau3").text("fr").startswith("$")
True
"""

from __future__ import annotations

from dataclasses import dataclass, fields
from functools import lru_cache
from typing import Any

from content import LANGUAGES, load, require_lang

#: The languages the exercise is written in.

#: Layout tokens that are not answer ids (see :attr:`Question.layout`).
LAYOUT_BLOCKS: tuple[str, ...] = ("text", "statement", "dh_table", "nb", "details")


@dataclass(frozen=True)
class DHColumn:
    """A column of the printed DH table: the row field ``key`` and its printed ``label``."""

    key: str
    label: str


@dataclass(frozen=True)
class DHTableRow:
    """A row (body ``i``) of the printed DH table, each cell as printed: ``"$a_1 = 325$"``…"""

    i: int
    alpha: str
    a: str
    theta: str
    d: str
    q_represented: str

    def cell(self, key: str) -> str:
        """The cell of column ``key`` (``"i"`` gives the row number as text)."""
        if key not in _ROW_KEYS:
            raise KeyError(key)
        return str(getattr(self, key))


#: The fields of a row, which are also its keys in ``content/`` and its columns' keys.
_ROW_KEYS: tuple[str, ...] = tuple(f.name for f in fields(DHTableRow))


@dataclass(frozen=True)
class DHTable:
    """The Denavit-Hartenberg table of question 1(a), as printed (not computed)."""

    columns: tuple[DHColumn, ...]
    rows: tuple[DHTableRow, ...]


@dataclass(frozen=True)
class NotePoint:
    """A point of a note, with its sub-points (possibly none)."""

    text: str
    sub: tuple[str, ...]


@dataclass(frozen=True)
class Note:
    """A note of the printed answer: an introduction and a list of points (the NB of 1(a))."""

    intro: str
    points: tuple[NotePoint, ...]


@dataclass(frozen=True)
class Details:
    """A headed block of the printed answer (the "Détails de calcul" of 2(a))."""

    heading: str
    text: str


@dataclass(frozen=True)
class Part:
    """A part of the exercise (1, 2 or 3): its title, introduction and data bullets."""

    number: int
    title: str
    intro: tuple[str, ...]
    data: tuple[str, ...]


@dataclass(frozen=True)
class Question:
    """A question of the exercise and the text of its printed answer.

    Attributes
    ----------
    id : ``"1a"`` … ``"3c"``.
    part : the part number, 1, 2 or 3.
    points : the points printed for it.
    statement : the question's text (without the "(N points)" mention).
    answer_text : the prose of the printed answer (may be empty).
    answers : ids of ``content/printed_answers.toml``, in reading order.
    layout : display order of the answer's blocks: ``"text"`` (the next paragraph
        of ``answer_text``), ``"statement"`` (``statement_after``), an answer id (its
        printed formula), ``"dh_table"``, ``"nb"`` or ``"details"``. An id of ``answers``
        absent from ``layout`` is written inside the prose or inside another formula.
    statement_after : the rest of the question, which the exam prints inside the answer
        (after the answer's first results), or "".
    dh_table, nb, details : the extra blocks of this question, or None.
    """

    id: str
    part: int
    points: int
    statement: str
    answer_text: str
    answers: tuple[str, ...]
    layout: tuple[str, ...]
    statement_after: str = ""
    dh_table: DHTable | None = None
    nb: Note | None = None
    details: Details | None = None

    @property
    def paragraphs(self) -> tuple[str, ...]:
        """The paragraphs of ``answer_text`` (none if it is empty)."""
        return _paragraphs(self.answer_text)

    @property
    def statement_paragraphs(self) -> tuple[str, ...]:
        """The paragraphs of ``statement``."""
        return _paragraphs(self.statement)

    @property
    def statement_after_paragraphs(self) -> tuple[str, ...]:
        """The paragraphs of ``statement_after`` (none if it is empty)."""
        return _paragraphs(self.statement_after)


@dataclass(frozen=True)
class Exercise:
    """The whole exercise in one language."""

    lang: str
    number: str
    title: str
    introduction: tuple[str, ...]
    parts: tuple[Part, ...]
    questions: tuple[Question, ...]

    def question(self, question_id: str) -> Question:
        """The question ``question_id`` (``"1a"`` … ``"3c"``); KeyError if there is none."""
        for q in self.questions:
            if q.id == question_id:
                return q
        raise KeyError(question_id)

    def part(self, number: int) -> Part:
        """Part ``number`` (1, 2 or 3); KeyError if there is none."""
        for p in self.parts:
            if p.number == number:
                return p
        raise KeyError(number)

    @property
    def mass_data(self) -> tuple[str, ...]:
        """The mass and inertia data of part 3, one bullet each."""
        return self.part(3).data

    @property
    def dh_nb(self) -> Note:
        """The NB about θ3 that follows the DH table of question 1(a)."""
        nb = self.question("1a").nb
        if nb is None:
            raise KeyError("1a has no NB")
        return nb

    @property
    def total_points(self) -> int:
        """The sum of the questions' points."""
        return sum(q.points for q in self.questions)


@dataclass(frozen=True)
class Erratum:
    """The explanation of a printed answer the comparison rejects, keyed by its ``id``."""

    id: str
    fr: str
    en: str

    def text(self, lang: str) -> str:
        """The explanation in ``lang`` (``"fr"`` or ``"en"``)."""
        return getattr(self, require_lang(lang))


@dataclass(frozen=True)
class Remark:
    """A note on the exercise that is not an erratum found by comparison."""

    id: str
    question: str
    fr: str
    en: str

    def text(self, lang: str) -> str:
        """The remark in ``lang`` (``"fr"`` or ``"en"``)."""
        return getattr(self, require_lang(lang))


def _paragraphs(text: str) -> tuple[str, ...]:
    return tuple(p.strip() for p in text.split("\n\n") if p.strip())


def _dh_table(data: dict[str, Any]) -> DHTable:
    return DHTable(
        columns=tuple(DHColumn(key=c["key"], label=c["label"]) for c in data["columns"]),
        rows=tuple(DHTableRow(**{key: r[key] for key in _ROW_KEYS}) for r in data["row"]),
    )


def _note(data: dict[str, Any]) -> Note:
    return Note(
        intro=data["intro"],
        points=tuple(NotePoint(text=p["text"], sub=tuple(p["sub"])) for p in data["point"]),
    )


def _question(data: dict[str, Any]) -> Question:
    return Question(
        id=data["id"],
        part=data["part"],
        points=data["points"],
        statement=data["statement"],
        answer_text=data["answer_text"],
        answers=tuple(data["answers"]),
        layout=tuple(data["layout"]),
        statement_after=data.get("statement_after", ""),
        dh_table=_dh_table(data["dh_table"]) if "dh_table" in data else None,
        nb=_note(data["nb"]) if "nb" in data else None,
        details=(
            Details(heading=data["details"]["heading"], text=data["details"]["text"])
            if "details" in data
            else None
        ),
    )


@lru_cache(maxsize=len(LANGUAGES))
def load_exercise(lang: str) -> Exercise:
    """The exercise in ``lang``, from ``content/exercise.<lang>.toml``.

    Parameters
    ----------
    lang : ``"fr"`` (the source) or ``"en"`` (its translation).

    Returns
    -------
    Exercise
        Frozen; the same object on every call for a language.

    Raises
    ------
    ValueError
        If ``lang`` is not one of :data:`LANGUAGES`, or the file is not in ``lang``.
    """
    data = load(f"exercise.{require_lang(lang)}.toml")
    if data["lang"] != lang:
        raise ValueError(f"exercise.{lang}.toml declares lang = {data['lang']!r}")
    return Exercise(
        lang=lang,
        number=data["number"],
        title=data["title"],
        introduction=tuple(data["introduction"]),
        parts=tuple(
            Part(
                number=p["number"],
                title=p["title"],
                intro=tuple(p["intro"]),
                data=tuple(p["data"]),
            )
            for p in data["part"]
        ),
        questions=tuple(_question(q) for q in data["question"]),
    )


@lru_cache(maxsize=1)
def load_errata() -> tuple[Erratum, ...]:
    """The errata explanations of ``content/errata.toml``, in file order.

    Returns
    -------
    tuple of Erratum
        One per printed answer that :func:`models.answers.printed_answers.errata` rejects.
    """
    return tuple(
        Erratum(id=e["id"], fr=e["fr"], en=e["en"]) for e in load("errata.toml")["erratum"]
    )


def load_erratum(answer_id: str) -> Erratum:
    """Return the explanation of the erratum of printed answer ``answer_id``; KeyError if none."""
    for e in load_errata():
        if e.id == answer_id:
            return e
    raise KeyError(answer_id)


@lru_cache(maxsize=1)
def load_remarks() -> tuple[Remark, ...]:
    """The remarks of ``content/errata.toml`` (notes that are not errata), in file order."""
    return tuple(
        Remark(id=r["id"], question=r["question"], fr=r["fr"], en=r["en"])
        for r in load("errata.toml")["remark"]
    )
