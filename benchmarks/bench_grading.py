"""Grading a class: ``scara-lab grade`` on 40 sheets of 30 answers, timed (issue 15: < 60 s).

Runs the real command in a fresh process (``python -m app.cli grade``), so the time includes
starting Python, deriving the results and starting the checker's worker processes. Two
classes: answers drawn from a few variants per result (right, sign error, wrong factor,
unreadable), as a real class gives them, so that equal answers are checked once; and every
answer text distinct (``+ 0*k``), the worst case, where each of the 1,200 is checked.

    python benchmarks/bench_grading.py
"""

from __future__ import annotations

import json
import platform
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

from benchmarks.machine import cpu_model, usable_cores  # noqa: E402
from tests.support.grading_sheets import class_of_sheets  # noqa: E402

SHEETS, ANSWERS = 40, 30


def run(distinct: bool) -> tuple[float, str]:
    with tempfile.TemporaryDirectory() as tmp:
        folder = Path(tmp)
        paths = []
        for k, sheet in enumerate(class_of_sheets(SHEETS, ANSWERS, distinct)):
            path = folder / f"student{k + 1:02d}.json"
            path.write_text(json.dumps(sheet), "utf-8")
            paths.append(str(path))
        started = time.perf_counter()
        done = subprocess.run(
            [
                sys.executable,
                "-m",
                "app.cli",
                "grade",
                *paths,
                "--csv",
                str(folder / "m.csv"),
                "--details",
                str(folder / "details"),
            ],
            cwd=ROOT,
            capture_output=True,
            text=True,
            check=True,
        )
        elapsed = time.perf_counter() - started
        return elapsed, done.stderr.strip().splitlines()[-1]


def main() -> None:
    print(f"machine: {usable_cores()} cores, {cpu_model()}; Python {platform.python_version()}")
    for distinct, what in (
        (False, "a class's answers (equal ones checked once)"),
        (True, "every answer distinct (worst case)"),
    ):
        elapsed, summary = run(distinct)
        print(f"{SHEETS} sheets x {ANSWERS} answers, {what}: {elapsed:.1f} s wall")
        print(f"    {summary}")


if __name__ == "__main__":
    main()
