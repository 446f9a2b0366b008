"""``scara-lab`` whose answer checks never end, for the tests of a stop: run as
``python -m tests.support.endless_checks`` with ``scara-lab``'s arguments.

Every check (``POST /api/check``, each answer of ``POST /api/grade``, a tab's "check my
answer") runs the pool's test job ``spin`` (a loop that never ends and ignores SIGTERM)
with a CPU-time limit of an hour: only a stop can end it. The warm-up's own first check
is the real one.
"""

from __future__ import annotations

import sys

#: The CPU-time limit of a check here, in seconds: longer than any test.
ENDLESS_S = 3600.0


def main(argv: list[str] | None = None) -> int:
    from app.check import answer
    from app.cli import main as scara_lab

    answer.CHECK_JOB = "spin"
    answer.TIMEOUT_S = ENDLESS_S
    return scara_lab(sys.argv[1:] if argv is None else argv)


if __name__ == "__main__":
    sys.exit(main())
