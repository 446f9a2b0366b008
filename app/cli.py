"""The ``scara-lab`` command: the app (default), ``panels``, ``summary`` and more.

* ``scara-lab [--host 127.0.0.1] [--port 8080]`` starts the browser app and the
  JSON API on one address;
* ``scara-lab panels`` reads one request object, or a JSON array of them, on
  standard input and prints the panel values as JSON (the fields of ``POST /api/panels``);
* ``scara-lab summary`` lists every printed answer of the exercise and whether the
  derivation confirms it;
* ``scara-lab simulate`` reads one simulation request (the body of ``POST /api/simulate``)
  on standard input and prints the result as JSON;
* ``scara-lab key``, ``scara-lab grade`` and ``scara-lab urdf``: the instructor's toolkit
  (the printable corrected key, grading answer sheets, the robot as a URDF), see
  :mod:`app.instructor.cli`.
"""

from __future__ import annotations

import argparse
import json
import sys
from typing import Any

from pydantic import TypeAdapter, ValidationError

from app.instructor import cli as instructor

DEFAULT_HOST = "127.0.0.1"
DEFAULT_PORT = 8080


def _fail(message: str) -> int:
    print(f"scara-lab: {message}", file=sys.stderr)
    return 2


def _first_error(exc: ValidationError) -> str:
    e = exc.errors()[0]
    loc = ".".join(str(x) for x in e.get("loc", ())) or "body"
    return f"{loc}: {e.get('msg', 'invalid')}"


def run_panels(stdin: str | bytes) -> tuple[int, str]:
    """The ``panels`` command on a given input text (or its bytes): (exit code, standard output)."""
    from app.requests import MAX_BATCH, PanelRequest
    from app.values.panels import numbers

    try:
        data: Any = json.loads(stdin)
    except RecursionError:
        return _fail("standard input is not JSON: nested too deeply"), ""
    except ValueError as exc:
        # JSONDecodeError, UnicodeDecodeError (bytes not UTF-8) and the int of > 4,300 digits.
        reason = (str(exc).splitlines() or ["unreadable"])[0].split("; use sys.")[0]
        return _fail(f"standard input is not JSON: {reason}"), ""
    try:
        if isinstance(data, list):
            if not data or len(data) > MAX_BATCH:
                return _fail(f"expected 1 to {MAX_BATCH} requests, got {len(data)}"), ""
            requests = TypeAdapter(list[PanelRequest]).validate_python(data)
            out: Any = [numbers(r.to_state()) for r in requests]
        else:
            out = numbers(PanelRequest.model_validate(data).to_state())
    except ValidationError as exc:
        return _fail(_first_error(exc)), ""
    except ValueError as exc:
        return _fail(str(exc).splitlines()[0]), ""
    return 0, json.dumps(out)


def _read_json(stdin: str | bytes) -> tuple[Any, str | None]:
    try:
        return json.loads(stdin), None
    except RecursionError:
        return None, "standard input is not JSON: nested too deeply"
    except ValueError as exc:
        reason = (str(exc).splitlines() or ["unreadable"])[0].split("; use sys.")[0]
        return None, f"standard input is not JSON: {reason}"


def run_simulate(stdin: str | bytes) -> tuple[int, str]:
    """The ``simulate`` command on a given input text: (exit code, standard output)."""
    from app.requests import SimulateRequest
    from app.values.simulation import simulate

    data, problem = _read_json(stdin)
    if problem is not None:
        return _fail(problem), ""
    try:
        out = simulate(SimulateRequest.model_validate(data))
    except ValidationError as exc:
        return _fail(_first_error(exc)), ""
    except ValueError as exc:
        return _fail(str(exc).splitlines()[0]), ""
    return 0, json.dumps(out)


def _summary() -> int:
    from app.html.typeset import plain
    from models.answers.printed_answers import compare_all

    for c in compare_all():
        verdict = "matches" if c.matches else f"ERRATUM, printed − derived = {plain(c.difference)}"
        print(f"{c.answer.id:18s} {c.answer.label:22s} {verdict}")
    return 0


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(prog="scara-lab", description=__doc__.splitlines()[0])
    parser.add_argument(
        "--host",
        default=DEFAULT_HOST,
        help=f"address to listen on (default {DEFAULT_HOST}, this machine only)",
    )
    parser.add_argument(
        "--port", type=int, default=DEFAULT_PORT, help=f"port (default {DEFAULT_PORT})"
    )
    parser.add_argument(
        "--classroom",
        action="store_true",
        help="classroom mode: an instructor (with a key) can lead every student's view",
    )
    parser.add_argument(
        "--instructor-key",
        default=None,
        help="the instructor key in classroom mode. WARNING: a command-line argument is "
        "visible to every user of this machine (ps); prefer --instructor-key-file or "
        "$SCARA_LAB_INSTRUCTOR_KEY (default: that variable, or a new random key printed at "
        "start). The private instructor link printed at start needs no key.",
    )
    parser.add_argument(
        "--instructor-key-file",
        default=None,
        metavar="PATH",
        help="read the instructor key from this file (classroom mode)",
    )
    parser.add_argument(
        "--allow-origin",
        action="append",
        default=[],
        metavar="ORIGIN",
        help="also accept browser pages from this origin (e.g. https://lab.example.org when "
        "a reverse proxy serves the app); repeatable. By default only the app's own "
        "addresses are accepted",
    )
    parser.add_argument(
        "--one-process",
        action="store_true",
        help="run the GUI in the server's own process (by default it has a process of its "
        "own: two cores for a class)",
    )
    sub = parser.add_subparsers(dest="command")
    sub.add_parser("serve", help="start the browser app and the API (the default)")
    sub.add_parser("panels", help="panel values for JSON requests on standard input")
    sub.add_parser("simulate", help="simulate the arm for a JSON request on standard input")
    sub.add_parser("summary", help="compare every printed answer with the derivation")
    instructor.add_commands(sub)
    args = parser.parse_args(argv)
    if args.command in instructor.COMMANDS:
        return instructor.run(args)
    if args.command == "panels":
        # The bytes, so that input that is not UTF-8 is an error message, not a traceback.
        stream = getattr(sys.stdin, "buffer", sys.stdin)
        code, out = run_panels(stream.read())
        if out:
            print(out)
        return code
    if args.command == "simulate":
        code, out = run_simulate(getattr(sys.stdin, "buffer", sys.stdin).read())
        if out:
            print(out)
        return code
    if args.command == "summary":
        return _summary()
    from app.server.serve import serve

    if (args.instructor_key is not None or args.instructor_key_file) and not args.classroom:
        return _fail("--instructor-key and --instructor-key-file need --classroom")
    for origin in args.allow_origin:
        if not origin.startswith(("http://", "https://")) or "/" in origin.split("://", 1)[1]:
            return _fail(f"--allow-origin: expected scheme://host[:port], got {origin!r:.80}")
    return serve(
        host=args.host,
        port=args.port,
        classroom=args.classroom,
        instructor_key=args.instructor_key,
        instructor_key_file=args.instructor_key_file,
        allow_origins=tuple(args.allow_origin),
        one_process=args.one_process,
    )


if __name__ == "__main__":
    sys.exit(main())
