"""Soak benchmark: ``python benchmarks/bench_soak.py [--cycles 2000] [--lanes 4]``.

Starts the real classroom server (``scara-lab --classroom``, this checkout's code) and opens
and closes tabs over raw websockets (:mod:`tests.support.classroom_client`, viser's protocol as the
browser speaks it): each cycle connects, waits for the whole GUI (sliders, readout,
classroom status) and goes, every other one politely (a close frame: a tab closed or
reloaded) and the others abruptly (a TCP reset: a laptop lid shut). ``--lanes`` cycles run
at once. After ``--warm-up`` cycles (caches filled, the allocator's arenas in use), the
server's RSS is the baseline; every 100 cycles the RSS is printed as it is while tabs come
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


async def run(server: LabServer, args: argparse.Namespace) -> dict[str, object]:
    done = 0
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
    base = rss_mb(server.pid)
    print(
        f"after {args.warm_up} warm-up cycles: RSS {base:.1f} MB, {threads_of(server.pid)} threads",
        flush=True,
    )
    series = []
    counted = 0
    t0 = time.perf_counter()
    while counted < args.cycles:
        n = min(100, args.cycles - counted)
        await cycles(n)
        counted += n
        busy = rss_mb(server.pid)
        spent = time.perf_counter() - t0
        await asyncio.sleep(args.settle)
        t0 -= args.settle  # the pause is not a cycle's time
        rss = rss_mb(server.pid)
        series.append({"cycles": counted, "rss_mb": rss, "busy_rss_mb": busy})
        print(
            f"{counted:5d} cycles: RSS {rss:7.1f} MB  ({rss - base:+5.1f} MB; {busy:.1f} MB while "
            f"cycling)  {threads_of(server.pid)} threads  {spent / counted:.2f} s/cycle",
            flush=True,
        )
    final = rss_mb(server.pid)
    growth = final - base
    print(
        f"growth over {args.cycles} cycles: {growth:+.1f} MB ({growth * 1024 / args.cycles:+.1f} "
        f"KB/cycle); target ≤ {TARGET_MB:g} MB: {'met' if growth <= TARGET_MB else 'NOT met'}; "
        f"{time.perf_counter() - started:.0f} s in all",
        flush=True,
    )
    return {"base_mb": base, "final_mb": final, "growth_mb": growth, "series": series}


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
