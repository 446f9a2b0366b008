"""Answer checks timed: ``python benchmarks/bench_check.py [--requests 40]``.

Measures what the README quotes for "check my answer" and the DH table of 1(a):

* through the real server (``python -m app.cli --port <free>`` from this checkout, started
  as :mod:`benchmarks.bench_startup` starts it, each request sent once ``/api/health`` is
  200 and on its own connection, one after the other): ``POST /api/check`` of a whole 4×4
  ⁰A₄ (right, as text; one entry wrong, as a JSON array), a whole 6×4 ⁰J, the singular set
  and the printed DH table, ``--requests`` each; the median, p95 and max latency and the
  verdict (each must be the one named, or the numbers measure something else);
* in this process: the DH table judged (``models.answers.dh_table.check``, read and
  judged, median of 24 after one warm-up) and the ghost frames of a table already read at
  one slider move (the student's frames at the pose, then placed in a viser scene with no
  client, as ``app.gui.dh_table_panel`` does on a move);
* the panel values of one pose (numbers, status, readout and the live MathML of the open
  part, as ``Session.refresh`` computes them).

Prints readable lines, then one JSON line. Not collected by pytest (outside its
``testpaths``).
"""

from __future__ import annotations

import argparse
import contextlib
import io
import json
import math
import os
import platform
import subprocess
import sys
import time
from pathlib import Path
from typing import Any

ROOT = Path(__file__).resolve().parents[1]
if str(ROOT) not in sys.path:
    sys.path.insert(0, str(ROOT))

from benchmarks.bench_browser import summary  # noqa: E402
from benchmarks.bench_startup import free_port, request, start_app  # noqa: E402
from benchmarks.machine import cpu_model, usable_cores  # noqa: E402

A04 = [
    ["c124", "s124", "0", "a1 c1 + a2 c12"],
    ["s124", "-c124", "0", "a1 s1 + a2 s12"],
    ["0", "0", "-1", "d4 - d3"],
    ["0", "0", "0", "1"],
]
A04_ONE_WRONG = [list(r) for r in A04]
A04_ONE_WRONG[1][3] = "a1 s1 - a2 s12"
J_R0 = [
    ["-a1 s1 - a2 s12", "-a2 s12", "0", "0"],
    ["a1 c1 + a2 c12", "a2 c12", "0", "0"],
    ["0", "0", "-1", "0"],
    ["0", "0", "0", "0"],
    ["0", "0", "0", "0"],
    ["1", "1", "0", "1"],
]


def as_text(rows: list[list[str]]) -> str:
    """A matrix as a student types it: entries by commas, rows by semicolons."""
    return "; ".join(", ".join(r) for r in rows)


def server_cases() -> list[tuple[str, dict[str, Any], str]]:
    """(name, body, expected verdict) of each ``POST /api/check`` timed."""
    from models.answers.dh_table import printed_cells

    return [
        ("4×4 A04, text", {"question": "1b", "quantity": "A04", "answer": as_text(A04)}, "right"),
        (
            "4×4 A04, one entry wrong, JSON array",
            {"question": "1b", "quantity": "A04", "answer": A04_ONE_WRONG},
            "wrong",
        ),
        (
            "6×4 J_R0, text",
            {"question": "2b", "quantity": "J_R0", "answer": as_text(J_R0)},
            "right",
        ),
        (
            "singular set",
            {"question": "2c", "quantity": "singular_set", "answer": "θ2 = 0 [π]"},
            "right",
        ),
        (
            "DH table (printed)",
            {"question": "1a", "quantity": "dh_table", "answer": printed_cells()},
            "right",
        ),
    ]


def through_server(requests: int) -> dict[str, Any]:
    port = free_port()
    base = f"http://127.0.0.1:{port}"
    proc = start_app(port, output=subprocess.DEVNULL)
    out: dict[str, Any] = {}
    try:
        deadline = time.perf_counter() + 300
        while time.perf_counter() < deadline and proc.poll() is None:
            status, _ = request(base + "/api/health", timeout=2.0)
            if status == 200:
                break
            time.sleep(0.1)
        else:
            raise RuntimeError("the server never answered /api/health with 200")
        for name, body, expected in server_cases():
            times, verdicts = [], set()
            for _ in range(requests):
                t0 = time.perf_counter()
                status, answer = request(base + "/api/check", {**body, "lang": "en"})
                times.append((time.perf_counter() - t0) * 1000)
                verdicts.add(f"{status} {(answer or {}).get('verdict')}")
            out[name] = {**summary(times), "verdicts": sorted(verdicts), "expected": expected}
            ok = verdicts == {f"200 {expected}"}
            print(
                f"  {name:<38} median {out[name]['median_ms']:6.1f} ms  p95 "
                f"{out[name]['p95_ms']:6.1f} ms  max {out[name]['max_ms']:6.1f} ms  "
                f"{', '.join(sorted(verdicts))}{'' if ok else f' (expected 200 {expected})'}"
            )
    finally:
        proc.terminate()
        try:
            proc.wait(timeout=30)
        except subprocess.TimeoutExpired:
            proc.kill()
    return out


def timed(func: Any, n: int) -> dict[str, Any]:
    """Wall and CPU (this thread's) time of ``n`` calls ``func(i)``, ms per call: the CPU time
    is what a loaded machine changes least."""
    walls, cpus = [], []
    for i in range(n):
        t0, c0 = time.perf_counter(), time.thread_time()
        func(i)
        cpus.append((time.thread_time() - c0) * 1000)
        walls.append((time.perf_counter() - t0) * 1000)
    return {**summary(walls), "cpu": summary(cpus)}


def dh_in_process(moves: int) -> dict[str, Any]:
    import viser

    from app.gui.ghost_frames import GhostFrames
    from models.answers.dh_cells import read_table
    from models.answers.dh_table import check, printed_cells, student_frames

    cells = printed_cells()
    verdict = check(cells)  # warm-up: the conventions' product and the samples are built once
    judged = timed(lambda _i: check(cells), 24)
    table = read_table(cells)

    def pose(i: int) -> tuple[float, float, float, float]:
        return (math.radians(0.5 * (i + 1)), 0.0, 0.05, 0.0)

    frames = timed(lambda i: student_frames(table, pose(i)), moves)
    with contextlib.redirect_stdout(io.StringIO()):  # viser's banner
        server = viser.ViserServer(host="127.0.0.1", port=free_port(), verbose=False)
    try:
        ghosts = GhostFrames(server.scene).build()
        broken: list[str | None] = [None] * 4
        ghosts.show(list(student_frames(table, (0.0, 0.0, 0.0, 0.0))), broken)
        drawn = timed(lambda i: ghosts.show(list(student_frames(table, pose(i))), broken), moves)
    finally:
        with contextlib.redirect_stdout(io.StringIO()):
            server.stop()
    return {
        "verdict": verdict.verdict,
        "judge": judged,
        "student_frames_per_move": frames,
        "ghost_frames_per_move": drawn,
    }


def panel_values_per_pose(moves: int) -> dict[str, Any]:
    """The panel values of one pose and the HTML a move writes (status, the open part's
    live blocks), as ``benchmarks.bench_browser.server_side_compute`` times them."""
    from app.html import render
    from app.html.live import live_html
    from app.values.panels import panel_values
    from app.values.state import StudentState
    from models.answers.questions import PARTS

    state = StudentState()
    panel_values(state)  # the formulas and verdicts are computed once, then cached

    def pose(i: int, offset: float) -> tuple[float, float, float, float]:
        # Poses never timed before: the values of a pose are cached.
        return (math.radians(0.5 * (i + 1) + offset), 0.0, 0.0, 0.0)

    def move(i: int) -> None:
        values = panel_values(state.with_(q=pose(i, 0.25)))
        render.status_html(values)
        for qid in PARTS["1"]:
            live_html(qid, values)

    return {
        "values": timed(lambda i: panel_values(state.with_(q=pose(i, 0.0))), moves),
        "values_and_html": timed(move, moves),
    }


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--requests", type=int, default=40, help="requests per case")
    args = parser.parse_args()
    machine = {
        "cpu": cpu_model(),
        "cores_usable": usable_cores(),
        "python": platform.python_version(),
        "load_average": os.getloadavg(),
    }
    print(
        f"machine: {machine['cpu']}, {machine['cores_usable']} usable cores, Python "
        f"{machine['python']}, load average {machine['load_average'][0]:.1f}"
    )
    results: dict[str, Any] = {"machine": machine}
    print(f"\n== POST /api/check through the real server ({args.requests} requests each)")
    results["server"] = through_server(args.requests)
    print("\n== in this process")
    dh = dh_in_process(60)
    results["dh"] = dh
    panels = panel_values_per_pose(60)
    results["panel_values_per_pose"] = panels
    for name, r in (
        (f"DH table judged ({dh['verdict']})", dh["judge"]),
        ("student's frames R1′…R4′ at a move", dh["student_frames_per_move"]),
        ("the same, placed in a viser scene", dh["ghost_frames_per_move"]),
        ("panel values of a pose", panels["values"]),
        ("the same + status and part 1's HTML", panels["values_and_html"]),
    ):
        print(
            f"  {name:<38} median {r['median_ms']:6.2f} ms (CPU {r['cpu']['median_ms']:.2f}), "
            f"max {r['max_ms']:.2f} ms, n {r['n']}"
        )
    results["load_average_end"] = os.getloadavg()
    print(f"\nload average at the end {results['load_average_end'][0]:.1f}")
    print(json.dumps(results, sort_keys=True, default=str))


if __name__ == "__main__":
    main()
