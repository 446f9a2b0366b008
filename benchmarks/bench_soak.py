"""Soak benchmark: ``python benchmarks/bench_soak.py [--cycles 2000] [--lanes 4]``.

Starts the real classroom server (``scara-lab --classroom``, this checkout's code) and opens
and closes tabs over raw websockets (:mod:`tests.support.classroom_client`, viser's protocol as the
browser speaks it): each cycle connects, waits for the whole GUI (sliders, readout,
classroom status) and goes, every other one politely (a close frame: a tab closed or
reloaded) and the others abruptly (a TCP reset: a laptop lid shut). ``--lanes`` cycles run
at once. After ``--warm-up`` cycles (caches filled, the allocator's arenas in use), the
server's RSS (the main process, which relays, and the GUI process, where the tabs' sessions
live; their sum) is the baseline; every 100 cycles the RSS is printed as it is while tabs come
and go, then after ``--settle`` seconds of quiet (the server gives freed memory back to the
system a moment after tabs close, :mod:`app.server.memory`) with the growth since the baseline;
at the end, the growth over all cycles and per cycle. The target of issue 12: at most 20 MB
over 2,000 cycles.

Not collected by pytest (outside its ``testpaths``).
"""

from __future__ import annotations

import argparse
import asyncio
import json
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
if str(ROOT) not in sys.path:
    sys.path.insert(0, str(ROOT))

from benchmarks.machine import cpu_model, usable_cores  # noqa: E402
from tests.security.test_classroom_attacks import listening_ports  # noqa: E402
from tests.support.classroom_client import LabServer, open_tab, rss_mb  # noqa: E402

TARGET_MB = 20.0


def threads_of(pid: int) -> int:
    with open(f"/proc/{pid}/status", encoding="ascii") as f:
        for line in f:
            if line.startswith("Threads:"):
                return int(line.split()[1])
    return -1


async def cycle(url: str, k: int) -> None:
    tab = await open_tab(url, f"soak-{k}", timeout=60.0)
    if k % 2:
        tab.abort()
        await tab.close()
    else:
        await tab.close()


def gui_pid(server: LabServer) -> int | None:
    """The GUI process (below the server, listening on viser's private port), where the tabs'
    sessions live; None with ``--one-process``."""
    for pid in server.processes()[1:]:
        try:
            if listening_ports(pid):
                return pid
        except OSError:
            continue
    return None


def server_rss(server: LabServer, gui: int | None) -> tuple[float, float]:
    """(RSS of the main process, of the GUI process, 0 without one), MB."""
    return rss_mb(server.pid), rss_mb(gui) if gui is not None else 0.0


async def run(server: LabServer, args: argparse.Namespace) -> dict[str, object]:
    done = 0
    gui = gui_pid(server)
    counter = iter(range(10**9))

    async def lane(stop: int) -> None:
        nonlocal done
        while done < stop:
            k = next(counter)
            await cycle(server.ws, k)
            done += 1

    async def cycles(n: int) -> None:
        stop = done + n
        await asyncio.gather(*(lane(stop) for _ in range(args.lanes)))

    started = time.perf_counter()
    await cycles(args.warm_up)
    await asyncio.sleep(args.settle)
    base_main, base_gui = server_rss(server, gui)
    base = base_main + base_gui
    print(
        f"after {args.warm_up} warm-up cycles: RSS {base:.1f} MB (main {base_main:.1f}, GUI "
        f"process {base_gui:.1f}), {threads_of(server.pid)} + "
        f"{threads_of(gui) if gui else 0} threads",
        flush=True,
    )
    series = []
    counted = 0
    t0 = time.perf_counter()
    while counted < args.cycles:
        n = min(100, args.cycles - counted)
        await cycles(n)
        counted += n
        busy = sum(server_rss(server, gui))
        spent = time.perf_counter() - t0
        await asyncio.sleep(args.settle)
        t0 -= args.settle  # the pause is not a cycle's time
        main_mb, gui_mb = server_rss(server, gui)
        rss = main_mb + gui_mb
        series.append(
            {
                "cycles": counted,
                "rss_mb": rss,
                "main_mb": main_mb,
                "gui_mb": gui_mb,
                "busy_rss_mb": busy,
            }
        )
        print(
            f"{counted:5d} cycles: RSS {rss:7.1f} MB  ({rss - base:+5.1f} MB; main "
            f"{main_mb - base_main:+.1f}, GUI {gui_mb - base_gui:+.1f}; {busy:.1f} MB while "
            f"cycling)  {spent / counted:.2f} s/cycle",
            flush=True,
        )
    main_mb, gui_mb = server_rss(server, gui)
    final = main_mb + gui_mb
    growth = final - base
    print(
        f"growth over {args.cycles} cycles: {growth:+.1f} MB ({growth * 1024 / args.cycles:+.1f} "
        f"KB/cycle; main {main_mb - base_main:+.1f} MB, GUI process {gui_mb - base_gui:+.1f} MB); "
        f"target ≤ {TARGET_MB:g} MB: {'met' if growth <= TARGET_MB else 'NOT met'}; "
        f"{time.perf_counter() - started:.0f} s in all",
        flush=True,
    )
    return {
        "base_mb": base,
        "base_main_mb": base_main,
        "base_gui_mb": base_gui,
        "final_mb": final,
        "final_main_mb": main_mb,
        "final_gui_mb": gui_mb,
        "growth_mb": growth,
        "series": series,
    }


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--cycles", type=int, default=2000)
    parser.add_argument("--warm-up", type=int, default=100)
    parser.add_argument("--lanes", type=int, default=4)
    parser.add_argument("--settle", type=float, default=3.0, help="seconds before measuring")
    parser.add_argument(
        "--env", action="append", default=[], help="NAME=VALUE for the server (repeatable)"
    )
    args = parser.parse_args()
    print(f"machine: {cpu_model()}, {usable_cores()} usable cores", flush=True)
    env = dict(item.split("=", 1) for item in args.env)
    server = LabServer("soak-instructor-key-0123456789", env=env)
    try:
        if not server.wait_ready(180):
            raise RuntimeError(server.output())
        result = asyncio.run(run(server, args))
    finally:
        code = server.stop()
    print(json.dumps({**result, "exit_code": code}))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
