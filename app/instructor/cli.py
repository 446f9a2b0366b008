"""``scara-lab key``, ``scara-lab grade`` and ``scara-lab urdf`` (the instructor's toolkit).

:func:`add_commands` registers them on the ``scara-lab`` parser and :func:`run` runs the
one chosen; each returns the process's exit code (0, or 2 with a one-line message on
standard error for bad input).
"""

from __future__ import annotations

import argparse
import csv
import html
import sys
import threading
import time
import unicodedata
from collections.abc import Callable
from pathlib import Path
from typing import TYPE_CHECKING, Any

from content import DEFAULT_LANG, LANGUAGES

if TYPE_CHECKING:
    from app.instructor.grading import CheckCache
    from app.instructor.marking import MarkingRule
    from app.instructor.sheet import SheetFile

COMMANDS = ("key", "grade", "urdf")


def _fail(message: str) -> int:
    print(f"scara-lab: {message}", file=sys.stderr)
    return 2


def add_commands(sub: Any) -> None:
    """Add the toolkit's subcommands (key, grade, urdf) to the ``scara-lab`` subparsers ``sub``."""
    grade = sub.add_parser(
        "grade",
        help="grade answer sheets (TOML or JSON, see content/answer_sheet.example.toml)",
    )
    grade.add_argument("sheets", nargs="+", type=Path, metavar="SHEET")
    grade.add_argument("--csv", type=Path, help="also write the marks to this CSV file")
    grade.add_argument(
        "--details",
        type=Path,
        default=Path("grading"),
        metavar="DIR",
        help="folder of the details files, one per student (default ./grading)",
    )
    grade.add_argument(
        "--lang", choices=LANGUAGES, help="language of the verdicts (default: each sheet's)"
    )
    grade.add_argument(
        "--marking",
        type=Path,
        help="a marking rule of your own (default content/marking.toml)",
    )
    key = sub.add_parser(
        "key", help="the printable corrected key, one HTML page on standard output"
    )
    key.add_argument(
        "--lang", choices=LANGUAGES, default=DEFAULT_LANG, help="language (default fr)"
    )
    urdf = sub.add_parser("urdf", help="the robot as a URDF on standard output")
    urdf.add_argument(
        "--param",
        action="append",
        default=[],
        metavar="NAME=VALUE",
        help="override a parameter (SI), e.g. --param m3=3.5; may be repeated",
    )


def _params(pairs: list[str]) -> dict[str, float]:
    out: dict[str, float] = {}
    for pair in pairs:
        name, sep, text = pair.partition("=")
        if not sep:
            raise ValueError(f"--param: expected NAME=VALUE, got {pair!r:.40}")
        try:
            out[name.strip()] = float(text)
        except ValueError:
            raise ValueError(
                f"--param {name.strip()}: expected a number, got {text!r:.40}"
            ) from None
    return out


def run_urdf(args: argparse.Namespace) -> int:
    """Print the robot's URDF, with the ``--param`` overrides; a one-line message for a bad one."""
    from models.urdf import urdf

    try:
        text = urdf(_params(args.param))
    except ValueError as exc:
        return _fail(str(exc).splitlines()[0])
    sys.stdout.write(text)
    return 0


def _details(graded: dict[str, Any], name: str) -> str:
    """One student's details file (Markdown): points, then every item with its verdict."""
    from app.i18n import t

    lang = graded["lang"]
    cell = lambda x: str(x).replace("|", "\\|").replace("\n", " ")  # noqa: E731
    lines = [
        f"# {_title(lang, name)}",
        "",
        t("grade_total", lang, total=graded["total"], out_of=graded["out_of"]),
        "",
        "| " + " | ".join(graded["points"]) + " |",
        "|" + "---|" * len(graded["points"]),
        "| " + " | ".join(str(v) for v in graded["points"].values()) + " |",
        "",
    ]
    if graded["by_hand"]:
        given = ", ".join(f"{q}: {v}" for q, v in graded["by_hand"].items())
        lines += [f"{t('grade_by_hand', lang)}: {given}", ""]
    columns = t("grade_columns", lang)
    lines += [f"| {columns} |", "|" + "---|" * len(columns.split(" | "))]
    for k, item in enumerate(graded["items"], start=1):
        verdict = t(f"grade_verdict_{item['verdict']}", lang)
        hint = " ".join([item["message"], *item["hints"]]).strip()
        lines.append(
            "| "
            + " | ".join(
                cell(x)
                for x in (
                    k,
                    item["question"],
                    item["quantity"],
                    f"`{html.unescape(item['answer'])}`",
                    verdict,
                    item["points"],
                    hint,
                )
            )
            + " |"
        )
    return "\n".join(lines) + "\n"


def _count(n: int, noun: str) -> str:
    """``one sheet``, ``2 sheets``."""
    return f"one {noun}" if n == 1 else f"{n} {noun}s"


def _title(lang: str, name: str) -> str:
    """The details file's title; in French « Correction d'Alice », « de Bruno »."""
    from app.i18n import t

    first = unicodedata.normalize("NFD", name.strip()[:1])[:1].lower()
    key = "grade_details_title_elided" if first and first in "aeiouy" else "grade_details_title"
    return t(key, lang, student=name)


def _unique(folder: Path, stem: str, used: set[str]) -> Path:
    name, n = stem, 1
    while name in used:
        n += 1
        name = f"{stem}-{n}"
    used.add(name)
    return folder / f"{name}.md"


def _read_sheets(
    paths: list[Path], lang: str | None, rule: MarkingRule
) -> tuple[list[SheetFile], int]:
    """The sheets that can be read (in ``lang`` when given), and how many could not: each of
    those is a line on standard error."""
    from app.instructor.marking import mark
    from app.instructor.sheet import read_sheet

    failed = 0
    sheets: list[SheetFile] = []
    for path in paths:
        try:
            sf = read_sheet(path)
            if lang:
                sf = type(sf)(sf.path, sf.sheet.model_copy(update={"lang": lang}))
            try:
                mark([], dict(sf.sheet.by_hand), rule)
            except ValueError as exc:
                raise ValueError(f"{path}: {exc}") from None
        except ValueError as exc:
            print(f"scara-lab: {str(exc).splitlines()[0]}", file=sys.stderr)
            failed += 1
            continue
        sheets.append(sf)
    return sheets, failed


def _mark_sheets(
    sheets: list[SheetFile], cache: CheckCache, rule: MarkingRule, details: Path
) -> list[dict[str, Any]]:
    """Print one line of marks per sheet, write its details file, and return the CSV rows."""
    from app.instructor.grading import graded

    questions = [q.id for q in rule.questions]
    width = max([len(sf.name) for sf in sheets] + [7])
    print(f"{'student':{width}s}  " + "  ".join(f"{q:>6s}" for q in questions) + "     total")
    rows = []
    details.mkdir(parents=True, exist_ok=True)
    used: set[str] = set()
    for sf in sheets:
        g = graded(sf.sheet, cache, rule)
        marks = "  ".join(f"{g['points'][q]:>6g}" for q in questions)
        print(f"{sf.name:{width}s}  {marks}  {g['total']:>6g}/{g['out_of']:g}")
        _unique(details, sf.path.stem, used).write_text(_details(g, sf.name), "utf-8")
        rows.append(
            {
                "file": str(sf.path),
                "student": sf.name,
                "student_id": sf.sheet.student_id or "",
                **{q: g["points"][q] for q in questions},
                "total": g["total"],
                "out_of": g["out_of"],
                **g["counts"],
            }
        )
    return rows


def run_grade(args: argparse.Namespace) -> int:
    """Grade every sheet of ``args.sheets``.

    One line each on standard output, a details file per student in ``args.details``, the
    marks in ``args.csv``; a sheet that cannot be read is a line on standard error.

    Returns
    -------
    int
        0, or 2 when a sheet or the marking rule could not be read.
    """
    from tqdm import tqdm

    from app.instructor.grading import CheckCache, sheet_checks
    from app.instructor.marking import load_marking_rule, read_marking_rule

    started = time.perf_counter()
    try:
        rule = read_marking_rule(args.marking) if args.marking else load_marking_rule()
    except ValueError as exc:
        return _fail(str(exc).splitlines()[0])
    sheets, failed = _read_sheets(args.sheets, args.lang, rule)
    answers = [check for sf in sheets for check in sheet_checks(sf.sheet)]
    cache = CheckCache()
    if sys.stderr.isatty():
        with tqdm(total=len(answers), unit="answer", file=sys.stderr, desc="grading") as bar:
            cache.run(answers, on_done=lambda: bar.update(1))
    else:  # a log, not a terminal: a line at each tenth
        cache.run(answers, on_done=_progress_lines(len(answers)))
    rows = _mark_sheets(sheets, cache, rule, args.details)
    if args.csv and rows:
        with args.csv.open("w", newline="", encoding="utf-8") as f:
            writer = csv.DictWriter(f, fieldnames=list(rows[0]))
            writer.writeheader()
            writer.writerows(rows)
    elapsed = time.perf_counter() - started
    checks = len({(a.question, a.quantity, a.key(), lang, own) for a, lang, own in answers})
    print(
        f"scara-lab: graded {_count(len(sheets), 'sheet')}, {_count(len(answers), 'answer')} "
        f"({_count(checks, 'distinct check')}) in {elapsed:.1f} s; details in {args.details}/",
        file=sys.stderr,
    )
    _shutdown_checker()
    return 2 if failed else 0


def _progress_lines(total: int) -> Callable[[], None]:
    """A step counter that prints ``grading: n of N answers`` on standard error at each
    tenth of ``total`` and at the end (called from the grading threads)."""
    lock = threading.Lock()
    done = 0
    tenths = 0

    def step() -> None:
        nonlocal done, tenths
        with lock:
            done += 1
            if done * 10 >= (tenths + 1) * total or done == total:
                tenths = done * 10 // total
                noun = "answer" if total == 1 else "answers"
                print(f"grading: {done} of {total} {noun}", file=sys.stderr)

    return step


def _shutdown_checker() -> None:
    """Stop the checker's worker processes (they would be ended at exit anyway)."""
    from app import check

    pool = getattr(check, "pool", None)
    if pool is not None:
        pool().shutdown()


def run_key(args: argparse.Namespace) -> int:
    """Print the corrected key, one self-contained HTML page, on standard output (UTF-8)."""
    from app.i18n import t
    from app.instructor.key_page import key_html, math_font_path

    if math_font_path() is None:
        print(f"scara-lab: {t('key_font_missing', args.lang)}", file=sys.stderr)
    page = key_html(args.lang)
    out = getattr(sys.stdout, "buffer", None)
    if out is not None:
        out.write(page.encode("utf-8"))
        out.flush()
    else:
        sys.stdout.write(page)
    return 0


def run(args: argparse.Namespace) -> int:
    """Run the toolkit's subcommand ``args.command``; return its exit code."""
    if args.command == "urdf":
        return run_urdf(args)
    if args.command == "key":
        return run_key(args)
    if args.command == "grade":
        return run_grade(args)
    raise AssertionError(args.command)
