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
from collections.abc import Callable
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


def _read_json(stdin: str | bytes) -> tuple[Any, str | None]:
    """The JSON on standard input, or None and a one-line reason why it is not JSON."""
    try:
        return json.loads(stdin), None
    except RecursionError:
        return None, "standard input is not JSON: nested too deeply"
    except ValueError as exc:
        # JSONDecodeError, UnicodeDecodeError (bytes not UTF-8) and the int of > 4,300 digits.
        reason = (str(exc).splitlines() or ["unreadable"])[0].split("; use sys.")[0]
        return None, f"standard input is not JSON: {reason}"


def run_panels(stdin: str | bytes) -> tuple[int, str]:
    """The ``panels`` command on a given input text (or its bytes): (exit code, standard output)."""
    from app.requests import MAX_BATCH, PanelRequest
    from app.values.panels import numbers

    data, problem = _read_json(stdin)
    if problem is not None:
        return _fail(problem), ""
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


#: One request per scenario, for ``scara-lab simulate --help`` (tests check that each is valid).
SIMULATE_EXAMPLES: dict[str, dict[str, Any]] = {
    "free": {"scenario": "free", "q0": [0.3, 1.0, 0.1, 0.0], "qd0": [1.5, -2.0, 0.2, 3.0]},
    "torque": {
        "scenario": "torque",
        "torque": {"joint": 2, "profile": "step", "amplitude": 5.0, "start": 0.1},
    },
    "control": {
        "scenario": "control",
        "control": {"controller": "pd", "bandwidth": 8.0, "damping": 1.0, "payload": 0.5},
    },
    "statics": {
        "scenario": "statics",
        "q0": [0.3, 0.0, 0.1, 0.0],
        "statics": {"force": [20.0, 0.0, 0.0], "moment": [0.0, 0.0, 0.5]},
    },
    "resolved_rate": {
        "scenario": "resolved_rate",
        "duration": 1.0,
        "resolved_rate": {"velocity": [0.1, 0.0, 0.0, 0.0]},
    },
}


def _allowed(schema: dict[str, Any]) -> str:
    """What a field of a request's JSON schema accepts, in a few words."""
    if "enum" in schema:
        return " | ".join(json.dumps(v) for v in schema["enum"])
    if schema.get("type") == "array":
        n = schema.get("minItems")
        return f"{n} × ({_allowed(schema.get('items', {}))})"
    low = schema.get("minimum", schema.get("exclusiveMinimum"))
    high = schema.get("maximum", schema.get("exclusiveMaximum"))
    kind = {"integer": "integer", "number": "number", "boolean": "true | false"}.get(
        str(schema.get("type")), str(schema.get("type", "value"))
    )
    if low is None and high is None:
        return kind
    opening = "(" if "exclusiveMinimum" in schema else "["
    closing = ")" if "exclusiveMaximum" in schema else "]"
    return f"{kind} in {opening}{low:g}, {high:g}{closing}"


def simulate_help() -> str:
    """The scenario objects of a simulation request, each field with what it accepts and
    its default, then one example per scenario (built from :mod:`app.requests`)."""
    from app.requests import SimulateRequest

    lines = [
        "The request is one JSON object (the body of POST /api/simulate), SI units (rad, m,",
        's); every field but "scenario" may be left out:',
    ]
    top = SimulateRequest.model_json_schema()
    for name, field in SimulateRequest.model_fields.items():
        if name in SIMULATE_EXAMPLES:
            continue
        if name == "params":
            lines.append('    "params": the robot\'s parameters, as in POST /api/panels')
            continue
        prop = top["properties"][name]
        options = [o for o in prop.get("anyOf", [prop]) if o.get("type") != "null"]
        allowed = " or ".join(_allowed(o) for o in options)
        default = (
            ""
            if field.is_required()
            else f", default {json.dumps(field.get_default(call_default_factory=True))}"
        )
        note = f" ({field.description})" if field.description else ""
        lines.append(f'    "{name}": {allowed}{default}{note}')
    lines += ["and the scenario's own object, named after it:", ""]
    for scenario in SIMULATE_EXAMPLES:
        if scenario not in SimulateRequest.model_fields:
            lines.append(f'"{scenario}": no object of its own (q0, qd0, duration…).')
            continue
        model = SimulateRequest.model_fields[scenario].annotation
        inner: Any = next(a for a in getattr(model, "__args__", (model,)) if a is not type(None))
        schema = inner.model_json_schema()["properties"]
        lines.append(f'"{scenario}": {(inner.__doc__ or "").strip()}')
        for name, field in inner.model_fields.items():
            default = json.dumps(field.get_default(call_default_factory=True))
            lines.append(f'    "{name}": {_allowed(schema[name])}, default {default}')
    lines += ["", "Examples, one per scenario:"]
    for body in SIMULATE_EXAMPLES.values():
        lines.append(f"  echo '{json.dumps(body)}' | scara-lab simulate")
    return "\n".join(lines)


class _SimulateHelp(argparse.Action):
    """``simulate --help``: the scenario objects are read from the request models only when
    asked (they import the derivation)."""

    def __call__(self, parser: argparse.ArgumentParser, *_args: Any, **_kwargs: Any) -> None:
        parser.epilog = simulate_help()
        parser.print_help()
        parser.exit()


def _summary() -> int:
    from app.html.typeset import plain
    from models.answers.printed_answers import compare_all

    for c in compare_all():
        verdict = "matches" if c.matches else f"ERRATUM, printed − derived = {plain(c.difference)}"
        print(f"{c.answer.id:18s} {c.answer.label:22s} {verdict}")
    return 0


def _add_serve_options(parser: argparse.ArgumentParser) -> None:
    """The options of the app itself (``scara-lab`` and ``scara-lab serve``)."""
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


def _add_commands(sub: Any) -> None:
    """The subcommands: serve, panels, simulate, summary and the instructor's toolkit."""
    sub.add_parser("serve", help="start the browser app and the API (the default)")
    sub.add_parser("panels", help="panel values for JSON requests on standard input")
    simulate_parser = sub.add_parser(
        "simulate",
        help="simulate the arm for a JSON request on standard input",
        description="Simulate the arm for one JSON request on standard input; print the "
        "result as JSON.",
        formatter_class=argparse.RawDescriptionHelpFormatter,
        add_help=False,
    )
    simulate_parser.add_argument(
        "-h",
        "--help",
        action=_SimulateHelp,
        nargs=0,
        help="show this help (each scenario's fields, with an example) and exit",
    )
    sub.add_parser("summary", help="compare every printed answer with the derivation")
    instructor.add_commands(sub)


def _parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(prog="scara-lab", description=__doc__.splitlines()[0])
    _add_serve_options(parser)
    _add_commands(parser.add_subparsers(dest="command"))
    return parser


def _on_stdin(run: Callable[[str | bytes], tuple[int, str]]) -> int:
    """Run a command on standard input's bytes (input that is not UTF-8 is then an error
    message, not a traceback) and print its output."""
    code, out = run(getattr(sys.stdin, "buffer", sys.stdin).read())
    if out:
        print(out)
    return code


def _serve(args: argparse.Namespace) -> int:
    """Start the app with the options given, once they are checked."""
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


def main(argv: list[str] | None = None) -> int:
    """Run ``scara-lab`` with ``argv`` (the command line's when None).

    Returns
    -------
    int
        The exit code: 0, or 2 with a one-line message on standard error.
    """
    args = _parser().parse_args(argv)
    if args.command in instructor.COMMANDS:
        return instructor.run(args)
    if args.command == "panels":
        return _on_stdin(run_panels)
    if args.command == "simulate":
        return _on_stdin(run_simulate)
    if args.command == "summary":
        return _summary()
    return _serve(args)


if __name__ == "__main__":
    sys.exit(main())
