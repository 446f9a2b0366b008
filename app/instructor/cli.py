"""``scara-lab key``, ``scara-lab grade`` and ``scara-lab urdf`` (the instructor's toolkit).

:func:`add_commands` registers them on the ``scara-lab`` parser and :func:`run` runs the
one chosen; each returns the process's exit code (0, or 2 with a one-line message on
standard error for bad input).
"""

from __future__ import annotations

import argparse
import sys
from typing import Any

COMMANDS = ("key", "grade", "urdf")


def _fail(message: str) -> int:
    print(f"scara-lab: {message}", file=sys.stderr)
    return 2


def add_commands(sub: Any) -> None:
    """Add the toolkit's subcommands to the ``scara-lab`` subparsers ``sub``."""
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
    from models.urdf import urdf

    try:
        text = urdf(_params(args.param))
    except ValueError as exc:
        return _fail(str(exc).splitlines()[0])
    sys.stdout.write(text)
    return 0


def run(args: argparse.Namespace) -> int:
    """Run the toolkit's subcommand ``args.command``."""
    if args.command == "urdf":
        return run_urdf(args)
    raise AssertionError(args.command)
