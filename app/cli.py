"""The ``scara-lab`` command."""

from __future__ import annotations

import argparse
import sys


def _summary() -> int:
    from models.printed_answers import compare_all

    for c in compare_all():
        verdict = "matches" if c.matches else f"ERRATUM, printed - derived = {c.difference}"
        print(f"{c.answer.id:18s} {c.answer.label:22s} {verdict}")
    return 0


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(prog="scara-lab", description=__doc__)
    sub = parser.add_subparsers(dest="command")
    sub.add_parser("summary", help="compare every printed answer with the derivation")
    args = parser.parse_args(argv)
    if args.command in (None, "summary"):
        return _summary()
    return 0


if __name__ == "__main__":
    sys.exit(main())
