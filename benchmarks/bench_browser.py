"""Benchmark in real Chromium: from a slider move to the last change it causes, painted.

``python benchmarks/bench_browser.py [--moves 120] [--rounds 2] [--variant QUERY]``

Measures, in one browser and in alternating rounds (so that a change of load on the
machine, two cores shared with other workers, hits all alike):

* (a) a trivial viser page (a ``viser.ViserServer`` with one slider and one ``add_html``
  whose content is set in the slider's ``on_update``);
* (b) the same trivial page with SCARA Lab's 3-D scene, moved by the slider (the scene's
  cost against (a); SCARA Lab's against (b) is the GUI's);
* (c) SCARA Lab through its one address (``python -m app.cli --port N`` from this checkout,
  FastAPI relaying viser's websocket), and, with ``--variant QUERY``, the same page opened
  at ``/?QUERY`` (e.g. ``quality=full``: viser's default canvas; ``fixedDpr=0.75``), one
  lever at a time;
* (d) the trivial page again with SCARA Lab's ``app/static/slider_keys.js`` run before it:
  viser's own page also turns its camera on every arrow key pressed on a slider (a redraw
  and camera messages per key), SCARA Lab's no longer does; (d) is the trivial page
  without that, for a fair reading of SCARA Lab against (a);

the time from an ArrowRight on the slider's thumb to (1) the change of the text it drives
(``readout-q`` in all), (2) the LAST change of the page the move causes (any DOM mutation
until 400 ms pass without one; what only a screen reader is told is not counted), (3) that
last change painted. The issue's targets are
about (3): median ≤ 1.25× and p95 ≤ 1.5× the trivial page's.

How a move is timed (inside the page, the more accurate of the two ways):

* before the key, the page arms a one-shot ``keydown`` listener (capture phase) and a
  ``MutationObserver`` on the whole document;
* Playwright presses ArrowRight on the thumb ``[role=slider]`` (real input events, through the
  browser's input pipeline: React and Mantine see a trusted key press);
* a time is ``performance.now()`` in the observer's callback minus the keydown event's
  ``timeStamp`` (when the browser created the event, so a busy main thread that delays its
  handling counts too); "painted" is the task after the next ``requestAnimationFrame``
  following the last change. Both clocks are the page's monotonic clock.

Printed as well: what the last change of a move was (a mutation's type and the element it
touched, so that a late layout change, e.g. a scrollbar, shows), the DOM mutation records
per move, the interval between animation frames during a move (what one frame costs: the
software WebGL draw, the DOM's layout and paint), and, for reference only, the time seen
from Python (CDP round trips included) and SCARA Lab's Python work per move. Prints
readable lines, then one JSON line. Not collected by pytest.
"""

from __future__ import annotations

import argparse
import contextlib
import io
import json
import os
import platform
import queue
import re
import signal
import socket
import statistics
import subprocess
import sys
import threading
import time
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

ROOT = Path(__file__).resolve().parents[1]
if str(ROOT) not in sys.path:
    sys.path.insert(0, str(ROOT))

from benchmarks.machine import cpu_model, usable_cores  # noqa: E402
from tests.browser.conftest import CHROMIUM_ARGS  # noqa: E402

CHROMIUM = os.environ.get("SCARA_LAB_CHROMIUM", "/usr/bin/chromium")
VIEWPORT = {"width": 1440, "height": 900}  # --viewport changes it
#: The issue's targets, against the trivial page measured in the same run.
TARGET_MEDIAN_RATIO = 1.25
TARGET_P95_RATIO = 1.5
TARGET_READY_RATIO = 2.0
WARMUP_MOVES = 10
TRIVIAL_KEYS = "trivial + slider_keys.js"
GAP_MS = 40  # between a change and the next key: a person does not press faster than this

# The page side: arm() before a key press, then await window.__move. It records the key's
# timeStamp, the first change of the text it drives, and the LAST change of the page the move
# causes (any mutation in the document until QUIET_MS pass without one), then that last
# change painted: the frame after it has been produced (a requestAnimationFrame, then a task).
QUIET_MS = 400
ARM = """(args) => {
  const [testid, quietMs] = args;
  const el = document.querySelector(`[data-testid="${testid}"]`);
  if (!el) throw new Error(`no ${testid}`);
  const before = el.textContent;
  // What a mutation touched, in a few words (to tell which change of the page came last).
  const describe = (m) => {
    let node = m.target.nodeType === 1 ? m.target : m.target.parentElement;
    const path = [];
    for (let k = 0; node && node !== document.body && k < 4; k++, node = node.parentElement) {
      const id = node.getAttribute('data-testid');
      const cls = (node.getAttribute('class') || '').split(/\\s+/).filter(Boolean)[0];
      path.push(node.tagName.toLowerCase() + (id ? `[${id}]` : cls ? `.${cls}` : ''));
      if (id) break;
    }
    const what = m.type === 'attributes' ? `@${m.attributeName}` : m.type;
    return `${what} ${path.join(' < ')}`;
  };
  window.__move = new Promise((resolve) => {
    let start = null, first = null, last = null, quiet = null, painted = null, seq = 0;
    let lastWhat = '', mutations = 0;
    const frames = [];  // requestAnimationFrame times from the key until the end
    const tick = (t) => { frames.push(t); if (!done) requestAnimationFrame(tick); };
    let done = false;
    const onKey = (e) => {
      if (start === null) { start = e.timeStamp; requestAnimationFrame(tick); }
    };
    document.addEventListener('keydown', onKey, {capture: true, once: true});
    const finish = () => {
      done = true; obs.disconnect(); clearTimeout(timer);
      const upTo = painted !== null ? painted : last;
      const inMove = frames.filter((t) => t <= upTo);
      const gaps = inMove.slice(1).map((t, i) => t - inMove[i]);
      resolve({start, dom: first, last, painted, lastWhat, mutations, gaps});
    };
    // What a screen reader is told (app/static/a11y.js: the live region, off screen, and the
    // 3-D view's text alternative) is no change a person sees: not counted.
    const unseen = (m) => {
      const node = m.target.nodeType === 1 ? m.target : m.target.parentElement;
      return !!node && (node.closest('[data-testid="a11y-live"]') !== null
                        || (m.type === 'attributes' && node.tagName === 'CANVAS'));
    };
    const obs = new MutationObserver((all) => {
      const list = all.filter((m) => !unseen(m));
      if (!list.length) return;
      const now = performance.now();
      if (first === null) {
        const cur = document.querySelector(`[data-testid="${testid}"]`);
        if (!cur || cur.textContent === before) return;
        first = now;
      }
      last = now;
      mutations += list.length;
      lastWhat = describe(list[list.length - 1]);
      const mine = ++seq;
      // The frame that shows this change: after the next animation frame's callbacks,
      // its paint, then this task.
      requestAnimationFrame(() => setTimeout(() => {
        if (mine === seq) painted = performance.now();
      }, 0));
      clearTimeout(quiet);
      quiet = setTimeout(finish, quietMs);
    });
    obs.observe(document.body, {subtree: true, childList: true, characterData: true,
                                attributes: true});
    const timer = setTimeout(() => { done = true; obs.disconnect(); resolve(null); }, 10000);
  });
}"""


# ---- machine --------------------------------------------------------------------------------
def load_average() -> list[float]:
    try:
        return [round(x, 2) for x in os.getloadavg()]
    except OSError:
        return []


def version(module: str) -> str:
    from importlib.metadata import PackageNotFoundError
    from importlib.metadata import version as v

    try:
        return v(module)
    except PackageNotFoundError:
        return "not installed"


# ---- servers --------------------------------------------------------------------------------
def free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return int(s.getsockname()[1])


def serve_trivial() -> None:
    """The trivial viser page (run in its own process, like SCARA Lab): print the port."""
    import viser

    with contextlib.redirect_stdout(io.StringIO()), contextlib.redirect_stderr(io.StringIO()):
        server = viser.ViserServer(host="127.0.0.1", port=0, verbose=False)
    slider = server.gui.add_slider("x", min=-105.0, max=105.0, step=0.5, initial_value=0.0)
    html = server.gui.add_html('<span data-testid="readout-q">x = 0.0</span>')

    @slider.on_update
    def _(_: Any) -> None:
        html.content = f'<span data-testid="readout-q">x = {slider.value:.1f}</span>'

    print(f"TRIVIAL http://127.0.0.1:{server.get_port()}/", flush=True)
    signal.signal(signal.SIGTERM, lambda *_: sys.exit(0))
    while True:
        time.sleep(3600)


def serve_scene_reference() -> None:
    """The second reference page: SCARA Lab's 3-D scene (the same arm, frames and labels,
    moved through ``apply_scene``) and one slider driving one HTML text, nothing else. Its
    cost against the trivial page is the scene's; SCARA Lab's against it, the GUI's."""
    import math

    import viser

    from app.gui.scene import apply_scene, build_scene, scene_geometry
    from app.values.panels import NEAR_SINGULAR_INDEX, panel_values
    from app.values.state import StudentState

    with contextlib.redirect_stdout(io.StringIO()), contextlib.redirect_stderr(io.StringIO()):
        server = viser.ViserServer(host="127.0.0.1", port=0, verbose=False)
    server.gui.configure_theme(show_share_button=False)

    @server.on_client_connect
    def _(client: viser.ClientHandle) -> None:
        arm = build_scene(client.scene)
        client.camera.position = (0.55, -1.05, 0.45)
        client.camera.look_at = (0.3, 0.0, -0.12)
        client.camera.up_direction = (0.0, 0.0, 1.0)
        slider = client.gui.add_slider("x", min=-105.0, max=105.0, step=0.5, initial_value=0.0)
        html = client.gui.add_html('<span data-testid="readout-q">x = 0.0</span>')

        def show(x: float) -> None:
            state = StudentState(q=(math.radians(x), 0.5, 0.1, 0.0))
            values = panel_values(state)
            with client.atomic():
                html.content = f'<span data-testid="readout-q">x = {x:.1f}</span>'
                apply_scene(
                    arm,
                    scene_geometry(
                        values["numbers"], values["status"], "0", state.q, NEAR_SINGULAR_INDEX
                    ),
                )

        show(0.0)
        slider.on_update(lambda _: show(float(slider.value)))

    print(f"SCENE http://127.0.0.1:{server.get_port()}/", flush=True)
    signal.signal(signal.SIGTERM, lambda *_: sys.exit(0))
    while True:
        time.sleep(3600)


def start(command: list[str], ready: re.Pattern[str], timeout: float = 90.0) -> Any:
    """A server process and the URL it prints when ready (its output is drained meanwhile)."""
    proc = subprocess.Popen(
        command,
        stdout=subprocess.PIPE,
        stderr=subprocess.STDOUT,
        stdin=subprocess.DEVNULL,
        text=True,
        cwd=ROOT,
        env={
            **os.environ,
            "PYTHONUNBUFFERED": "1",
            "PYTHONPATH": os.pathsep.join(filter(None, (str(ROOT), os.environ.get("PYTHONPATH")))),
        },
    )
    lines: queue.Queue[str | None] = queue.Queue()

    def drain() -> None:
        assert proc.stdout is not None
        for text in proc.stdout:
            lines.put(text)
        lines.put(None)

    threading.Thread(target=drain, daemon=True).start()
    deadline = time.monotonic() + timeout
    seen: list[str] = []
    while (left := deadline - time.monotonic()) > 0:
        try:
            text = lines.get(timeout=left)
        except queue.Empty:
            break
        if text is None:
            break
        seen.append(text)
        match = ready.search(text)
        if match:
            return proc, match.group(1)
    proc.kill()
    raise SystemExit(f"{command[0]} did not start:\n{''.join(seen)}")


def stop(proc: Any) -> int:
    proc.send_signal(signal.SIGTERM)
    try:
        return int(proc.wait(timeout=20))
    except subprocess.TimeoutExpired:
        proc.kill()
        return int(proc.wait())


# ---- measuring ------------------------------------------------------------------------------
@dataclass(eq=False)
class Target:
    """A page to measure (its slider, and the element that says it is ready), and what was
    measured on it."""

    name: str
    url: str
    slider_label: str
    ready_testid: str
    other_label: str = ""
    #: A script run in the page before its own (Playwright's init script), if any.
    init_script: str = ""
    dom_ms: list[float] = field(default_factory=list)
    last_ms: list[float] = field(default_factory=list)
    frame_ms: list[float] = field(default_factory=list)
    python_ms: list[float] = field(default_factory=list)
    lost: int = 0
    #: Which change of the page came last, per move (counted), and how many mutations.
    last_what: dict[str, int] = field(default_factory=dict)
    mutations: list[float] = field(default_factory=list)
    #: Intervals between animation frames during a move (the cost of a frame drawn).
    frame_gaps: list[float] = field(default_factory=list)
    load_s: list[float] = field(default_factory=list)


def open_page(browser: Any, target: Target) -> tuple[Any, Any]:
    context = browser.new_context(viewport=VIEWPORT)
    if target.init_script:
        context.add_init_script(target.init_script)
    page = context.new_page()
    page.set_default_timeout(60_000)
    t0 = time.perf_counter()
    page.goto(target.url)
    page.get_by_test_id("readout-q").wait_for()
    page.get_by_test_id(target.ready_testid).wait_for()
    thumb = page.locator(f"[id='{label_for(page, target.slider_label)}'] [role=slider]")
    # Until the first frame of the 3-D scene is drawn, the page's main thread is blocked
    # (SwiftShader compiling shaders, waited for in a readPixels): a first click waits for it.
    thumb.click(trial=True)
    page.evaluate("() => new Promise(r => requestAnimationFrame(() => requestAnimationFrame(r)))")
    target.load_s.append(time.perf_counter() - t0)
    thumb.focus()
    return context, thumb


def label_for(page: Any, text: str) -> str:
    return str(
        page.evaluate(
            """(text) => [...document.querySelectorAll('label')]
                    .find(e => e.textContent.trim() === text).htmlFor""",
            text,
        )
    )


def set_box(page: Any, label: str, value: float) -> None:
    """Type a value in a slider's number box and wait until the readout shows it."""
    box = page.locator(f"[id='{label_for(page, label)}'] + div input")
    box.fill(f"{value:g}")
    box.press("Enter")
    page.get_by_test_id("readout-q").filter(has_text=f"= {value:.1f}°").wait_for()


def move(page: Any, thumb: Any, key: str) -> tuple[dict[str, float] | None, float]:
    page.evaluate(ARM, ["readout-q", QUIET_MS])
    t0 = time.perf_counter()
    thumb.press(key)
    result = page.evaluate("() => window.__move")
    return result, (time.perf_counter() - t0) * 1000


def measure(browser: Any, target: Target, moves: int, round_index: int) -> None:
    """One page, ``moves`` steps of ArrowRight (after the warm-up), never the same pose twice.

    SCARA Lab caches ``panel_values`` per state (an LRU of 256): a pose seen before would be
    cheaper than a new one. So the thumb only moves one way within a round, and each round
    first sets its own θ2, so that no pose of one round is met again in another.
    """
    context, thumb = open_page(browser, target)
    page = thumb.page
    if target.other_label:
        set_box(page, target.other_label, 20.0 + 7.5 * round_index)
        thumb.focus()
    for i in range(WARMUP_MOVES + moves):
        result, python_ms = move(page, thumb, "ArrowRight")
        if i >= WARMUP_MOVES:
            if result is None or result["start"] is None or result["dom"] is None:
                target.lost += 1
            else:
                target.dom_ms.append(result["dom"] - result["start"])
                target.last_ms.append(result["last"] - result["start"])
                painted = result["painted"] if result["painted"] is not None else result["last"]
                target.frame_ms.append(painted - result["start"])
                target.python_ms.append(python_ms)
                what = str(result.get("lastWhat", ""))
                target.last_what[what] = target.last_what.get(what, 0) + 1
                target.mutations.append(float(result.get("mutations", 0)))
                target.frame_gaps.extend(float(g) for g in result.get("gaps", []))
        page.wait_for_timeout(GAP_MS)
    context.close()


def server_side_compute(moves: int) -> dict[str, float]:
    """What one θ1 step costs SCARA Lab's Python side (what ``Session.refresh`` computes)."""
    import math

    if str(ROOT) not in sys.path:
        sys.path.insert(0, str(ROOT))
    from app.html import render
    from app.html.live import live_html
    from app.values.panels import panel_values
    from app.values.state import StudentState
    from models.answers.questions import PARTS

    state = StudentState()
    panel_values(state)  # the formulas and verdicts are computed once, then cached
    times = []
    for i in range(moves):
        pose = (math.radians(0.5 * (i + 1)), 0.0, 0.0, 0.0)
        t0 = time.perf_counter()
        values = panel_values(state.with_(q=pose))
        render.status_html(values)
        for qid in PARTS["1"]:  # the open part only, as the tab writes it
            live_html(qid, values)
        times.append((time.perf_counter() - t0) * 1000)
    return summary(times)


def percentile(values: list[float], p: float) -> float:
    """Nearest-rank percentile (p in 0..100)."""
    ordered = sorted(values)
    k = max(0, min(len(ordered) - 1, int(-(-p * len(ordered) // 100)) - 1))
    return ordered[k]


def summary(values: list[float]) -> dict[str, float]:
    if not values:
        return {"n": 0}
    return {
        "median_ms": round(statistics.median(values), 2),
        "p95_ms": round(percentile(values, 95), 2),
        "max_ms": round(max(values), 2),
        "min_ms": round(min(values), 2),
        "mean_ms": round(statistics.fmean(values), 2),
        "n": len(values),
    }


def line(name: str, s: dict[str, float]) -> str:
    if not s.get("n"):
        return f"  {name:<22} no samples"
    return (
        f"  {name[:30]:<30} median {s['median_ms']:7.1f} ms   p95 {s['p95_ms']:7.1f} ms   "
        f"max {s['max_ms']:7.1f} ms   min {s['min_ms']:6.1f} ms   n {s['n']}"
    )


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--moves", type=int, default=120, help="moves per target (≥ 100)")
    parser.add_argument("--rounds", type=int, default=2, help="alternating rounds per target")
    parser.add_argument(
        "--viewport",
        default="1440x900",
        help="browser viewport WxH (the 3-D canvas is drawn in software: its size matters)",
    )
    parser.add_argument(
        "--variant",
        action="append",
        default=[],
        metavar="QUERY",
        help="also measure SCARA Lab's page with this query, e.g. quality=full (repeatable)",
    )
    parser.add_argument("--serve-trivial", action="store_true", help=argparse.SUPPRESS)
    parser.add_argument("--serve-scene", action="store_true", help=argparse.SUPPRESS)
    args = parser.parse_args()
    if args.serve_trivial:
        serve_trivial()
        return
    if args.serve_scene:
        serve_scene_reference()
        return

    width, height = (int(x) for x in args.viewport.lower().split("x"))
    VIEWPORT.update(width=width, height=height)
    server_compute = server_side_compute(moves=60)

    from playwright.sync_api import sync_playwright

    # This checkout's code (``python -m app.cli`` from ROOT), not the installed ``scara-lab``
    # script, which runs the code of the checkout it was installed from.
    lab_proc, lab_url = start(
        [sys.executable, "-m", "app.cli", "--port", str(free_port())],
        re.compile(r"SCARA Lab is running\. Open (\S+)"),
    )
    trivial_proc, trivial_url = start(
        [sys.executable, __file__, "--serve-trivial"], re.compile(r"TRIVIAL (\S+)")
    )
    scene_proc, scene_url = start(
        [sys.executable, __file__, "--serve-scene"], re.compile(r"SCENE (\S+)")
    )
    targets = [
        Target("trivial viser page", trivial_url, "x", "readout-q"),
        Target("same scene + 1 text", scene_url, "x", "readout-q"),
        Target("SCARA Lab", lab_url, "θ1 (°)", "live-1a", other_label="θ2 (°)"),
    ]
    # The trivial page with SCARA Lab's slider_keys.js: viser's own page turns its camera
    # on every arrow key pressed on a slider (a redraw, camera messages), SCARA Lab's no
    # longer does. What the trivial page would cost without that, for a fair reading.
    slider_keys = (ROOT / "app" / "static" / "slider_keys.js").read_text(encoding="utf-8")
    targets.append(Target(TRIVIAL_KEYS, trivial_url, "x", "readout-q", init_script=slider_keys))
    # SCARA Lab again with a query (one lever at a time: ?quality=full, ?fixedDpr=0.75…).
    targets += [
        Target(f"SCARA Lab ?{query}", f"{lab_url}?{query}", "θ1 (°)", "live-1a", "θ2 (°)")
        for query in args.variant
    ]
    per_round = -(-args.moves // args.rounds)
    if WARMUP_MOVES + per_round > 200:  # θ1 goes from 0 to at most 100° (its limit is 105°)
        parser.error("at most 190 moves per round: use more rounds")
    load_before = load_average()
    try:
        with sync_playwright() as p:
            browser = p.chromium.launch(executable_path=CHROMIUM, args=CHROMIUM_ARGS)
            machine = {
                "cpu": cpu_model(),
                "cores_logical": os.cpu_count(),
                "cores_usable": usable_cores(),
                "load_average_at_start": load_before,
                "python": platform.python_version(),
                "platform": platform.platform(),
                "chromium": browser.version,
                "playwright": version("playwright"),
                "viser": version("viser"),
                "fastapi": version("fastapi"),
                "uvicorn": version("uvicorn"),
                "viewport": f"{VIEWPORT['width']}x{VIEWPORT['height']}",
                "webgl": "SwiftShader (software)",
            }
            print("== machine")
            for key, value in machine.items():
                print(f"{key:>22}: {value}")
            print(
                f"\n== {args.moves} moves per target ({args.rounds} rounds of {per_round}, "
                f"after {WARMUP_MOVES} warm-up moves per page; {GAP_MS} ms between moves)"
            )
            for r in range(args.rounds):
                for target in targets if r % 2 == 0 else targets[::-1]:
                    t0 = time.perf_counter()
                    measure(browser, target, per_round, r)
                    print(
                        f"  round {r + 1}: {target.name:<20} {per_round} moves in "
                        f"{time.perf_counter() - t0:5.1f} s (page ready in "
                        f"{target.load_s[-1]:.1f} s)",
                        flush=True,
                    )
            browser.close()
    finally:
        lab_code = stop(lab_proc)
        stop(trivial_proc)
        stop(scene_proc)
    machine["load_average_at_end"] = load_average()
    print(f"  load average at end: {machine['load_average_at_end']}")

    results: dict[str, Any] = {"machine": machine, "targets": {}}
    results["scara_lab_server_compute"] = server_compute
    print("\n== key press → first change of the driven text (keydown timeStamp → observer)")
    for t in targets:
        print(line(t.name, summary(t.dom_ms)))
    print("\n== key press → the LAST change the move causes in the page")
    for t in targets:
        print(line(t.name, summary(t.last_ms)))
    print("\n== key press → that last change painted (what the issue's targets are about)")
    for t in targets:
        print(line(t.name, summary(t.frame_ms)))
    print("\n== interval between two animation frames during a move (a frame's cost)")
    for t in targets:
        print(line(t.name, summary(t.frame_gaps)))
    print("\n== the LAST change of a move: what it was (moves), and DOM mutations per move")
    for t in targets:
        per_move = statistics.median(t.mutations) if t.mutations else 0
        print(f"  {t.name:<22} {per_move:.0f} mutation records per move (median)")
        for what, n in sorted(t.last_what.items(), key=lambda kv: -kv[1])[:4]:
            print(f"      {n:4d} × {what}")
    print("\n== for reference: from Python (press() + awaiting the page's promise, CDP included)")
    for t in targets:
        print(line(t.name, summary(t.python_ms)))
    print(
        "\n== for reference: SCARA Lab's Python work per move, in this process "
        "(panel_values + the open part's HTML; no viser, no network)"
    )
    print(line("panel_values + HTML", server_compute))
    for t in targets:
        results["targets"][t.name] = {
            "url": t.url,
            "first_change": summary(t.dom_ms),
            "last_change": summary(t.last_ms),
            "last_change_painted": summary(t.frame_ms),
            "python_side": summary(t.python_ms),
            "frame_interval": summary(t.frame_gaps),
            "mutation_records_per_move": statistics.median(t.mutations) if t.mutations else 0,
            "last_change_was": t.last_what,
            "lost_moves": t.lost,
            "page_ready_s": [round(x, 2) for x in t.load_s],
        }

    trivial, scene, lab = (summary(t.frame_ms) for t in targets[:3])
    ready = {t.name: statistics.median(t.load_s) for t in targets}
    ratio: dict[str, Any] = {
        "median": round(lab["median_ms"] / trivial["median_ms"], 2),
        "p95": round(lab["p95_ms"] / trivial["p95_ms"], 2),
        "scene_reference_median": round(scene["median_ms"] / trivial["median_ms"], 2),
        "page_ready": round(ready["SCARA Lab"] / ready["trivial viser page"], 2),
    }
    verdict = {
        "median_le_1.25x_trivial": ratio["median"] <= TARGET_MEDIAN_RATIO,
        "p95_le_1.5x_trivial": ratio["p95"] <= TARGET_P95_RATIO,
        "page_ready_le_2x_trivial": ratio["page_ready"] <= TARGET_READY_RATIO,
    }
    results["ratio_scara_lab_to_trivial"] = ratio
    results["targets_met"] = verdict
    results["scara_lab_exit_code_on_sigterm"] = lab_code
    print(
        f"\n== last change painted, SCARA Lab / trivial page: median {ratio['median']:.2f}x "
        f"(target ≤ {TARGET_MEDIAN_RATIO}x: "
        f"{'met' if verdict['median_le_1.25x_trivial'] else 'NOT met'}), "
        f"p95 {ratio['p95']:.2f}x (target ≤ {TARGET_P95_RATIO}x: "
        f"{'met' if verdict['p95_le_1.5x_trivial'] else 'NOT met'}); the same scene with one "
        f"text: {ratio['scene_reference_median']:.2f}x"
    )
    print(
        "== page ready (sliders live, the open part typeset): "
        + ", ".join(f"{name} {sec:.1f} s" for name, sec in ready.items())
        + f"; SCARA Lab / trivial {ratio['page_ready']:.2f}x (target ≤ {TARGET_READY_RATIO}x: "
        f"{'met' if verdict['page_ready_le_2x_trivial'] else 'NOT met'})"
    )
    keys = summary(targets[3].frame_ms)
    ratio["against_trivial_with_slider_keys"] = {
        "median": round(lab["median_ms"] / keys["median_ms"], 2),
        "p95": round(lab["p95_ms"] / keys["p95_ms"], 2),
    }
    print(
        f"== last change painted, SCARA Lab / {TRIVIAL_KEYS} (the trivial page without "
        f"viser's camera turning on a slider's arrow keys): median "
        f"{ratio['against_trivial_with_slider_keys']['median']:.2f}x, p95 "
        f"{ratio['against_trivial_with_slider_keys']['p95']:.2f}x"
    )
    for t in targets[4:]:
        v = summary(t.frame_ms)
        ratio[t.name] = {
            "median": round(v["median_ms"] / trivial["median_ms"], 2),
            "p95": round(v["p95_ms"] / trivial["p95_ms"], 2),
        }
        print(
            f"== last change painted, {t.name} / trivial page: median "
            f"{ratio[t.name]['median']:.2f}x, p95 {ratio[t.name]['p95']:.2f}x"
        )
    lost = {t.name: t.lost for t in targets}
    print(f"   lost moves (no change within 10 s): {lost}")
    print(json.dumps(results))


if __name__ == "__main__":
    main()
