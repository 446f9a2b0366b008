"""Classroom load benchmark: ``python benchmarks/bench_classroom.py``.

Starts the real server (``scara-lab --classroom --instructor-key KEY --port <free>``) and
drives it with simulated tabs over raw websockets (:mod:`tests.support.classroom_client`, which
speaks viser's protocol as the browser does; the instructor is one of them too). Prints
readable lines, then one JSON line with every number. Phases:

1. **load**: 60 students connect; the instructor logs in and ticks "follow me". First the
   instructor drags θ1 alone at 30 Hz for 6 s (every student following); then drags θ1 at
   30 Hz for 20 s while 10 of the students drag their own θ1 at 20 Hz (the browser sends a
   slider at most every 50 ms; a student who moves leaves follow-me, so 50 follow). Reported:
   the server's CPU (% of one core, from ``/proc/<pid>/stat``) and RSS before, during and
   after; the delay from each instructor move to each following student's receipt of the
   readout that reflects it ("θ1 = v°" in the pose readout, or a later move: the latest pose
   wins), median / p95 / max over every student x move pair; how many moves a student saw
   exactly; the draggers' own slider-to-readout delay; bytes/s per student.
2. **cycles**: 200 connect / receive the whole GUI / close abruptly (TCP reset) cycles, in
   4 lanes, with the class connected. RSS before, after 100 and after 200 cycles, and the
   instructor's "N students connected" before and after.
3. **vanish**: while the instructor streams at 30 Hz, 10 following tabs drop one after the
   other (TCP reset mid-stream), and the server is asked ``/api/health`` throughout. The others
   must still receive the final pose.
4. **early close**: tabs that go before their GUI has arrived (a reload, a flaky network):
   how many stay counted as students afterwards.

The benchmark process itself runs every simulated tab, on the same (shared) cores as the
server: its own CPU is printed too, since a saturated client inflates the delays.

Not collected by pytest (outside its ``testpaths``).
"""

from __future__ import annotations

import argparse
import asyncio
import contextlib
import itertools
import json
import os
import platform
import random
import statistics
import sys
import time
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

ROOT = Path(__file__).resolve().parents[1]
if str(ROOT) not in sys.path:
    sys.path.insert(0, str(ROOT))

from tests.support.classroom_client import (  # noqa: E402
    FOLLOW_LABELS,
    GuiClient,
    LabServer,
    cpu_seconds,
    descendants,
    open_tab,
    rss_mb,
    start_server,
    thread_count,
)

KEY = "bench-classroom-key"
THETA1 = "θ1 (°)"


# ---- measuring the server ------------------------------------------------------------------------
def machine_jiffies() -> tuple[int, int]:
    """(busy, total) CPU time of the whole machine, all cores (``/proc/stat``)."""
    with open("/proc/stat", encoding="ascii") as f:
        values = [int(x) for x in f.readline().split()[1:]]
    idle_time = values[3] + values[4]  # idle + iowait
    return sum(values) - idle_time, sum(values)


@dataclass
class Snap:
    t: float
    cpu: float  # server CPU seconds (all its processes: the GUI process, the checkers)
    rss: float  # server RSS, MB
    own_cpu: float  # this process's CPU seconds
    machine: tuple[int, int] = (0, 0)  # (busy, total) jiffies of the machine

    @staticmethod
    def take(pid: int) -> Snap:
        return Snap(
            time.perf_counter(),
            tree_cpu_seconds(pid),
            rss_mb(pid),
            time.process_time(),
            machine_jiffies(),
        )


def machine_pct(a: Snap, b: Snap) -> float:
    """How busy the whole machine was (every process, % of all its cores)."""
    busy, total = b.machine[0] - a.machine[0], b.machine[1] - a.machine[1]
    return 100.0 * busy / max(total, 1)


def cpu_pct(a: Snap, b: Snap) -> float:
    return 100.0 * (b.cpu - a.cpu) / max(b.t - a.t, 1e-9)


def own_pct(a: Snap, b: Snap) -> float:
    return 100.0 * (b.own_cpu - a.own_cpu) / max(b.t - a.t, 1e-9)


@dataclass
class Sampler:
    """RSS and CPU of the server every ``period`` seconds, in the background."""

    pid: int
    period: float = 0.5
    samples: list[Snap] = field(default_factory=list)

    async def run(self) -> None:
        while True:
            with contextlib.suppress(OSError):
                self.samples.append(Snap.take(self.pid))
            await asyncio.sleep(self.period)

    def window(self, t0: float, t1: float) -> dict[str, float]:
        inside = [s for s in self.samples if t0 <= s.t <= t1]
        if len(inside) < 2:
            return {"rss_max_mb": float("nan"), "cpu_peak_pct": float("nan")}
        peaks = [cpu_pct(a, b) for a, b in itertools.pairwise(inside)]
        return {"rss_max_mb": max(s.rss for s in inside), "cpu_peak_pct": max(peaks)}


def tree_cpu_seconds(pid: int) -> float:
    """CPU seconds of the server and every process below it (its GUI process, the checkers)."""
    total = cpu_seconds(pid)
    for k in descendants(pid):
        with contextlib.suppress(OSError):
            total += cpu_seconds(k)
    return total


def tree_rss_mb(pid: int) -> tuple[float, int]:
    """Sum of the RSS of the server and its descendants (shared pages counted twice)."""
    kids = descendants(pid)
    total = rss_mb(pid)
    for k in kids:
        with contextlib.suppress(OSError):
            total += rss_mb(k)
    return total, len(kids)


def wait_idle(pid: int, limit: float = 30.0) -> float:
    """Seconds until the server uses < 10 % of a core over 0.5 s (it warms up after "ready")."""
    start = time.perf_counter()
    while time.perf_counter() - start < limit:
        a = Snap.take(pid)
        time.sleep(0.5)
        if cpu_pct(a, Snap.take(pid)) < 10.0:
            break
    return time.perf_counter() - start


async def aidle(pid: int, seconds: float) -> tuple[Snap, Snap]:
    a = Snap.take(pid)
    await asyncio.sleep(seconds)
    return a, Snap.take(pid)


def pct(values: list[float], q: float) -> float:
    if not values:
        return float("nan")
    values = sorted(values)
    k = min(len(values) - 1, max(0, round(q / 100 * (len(values) - 1))))
    return values[k]


def ms(x: float) -> float:
    return round(1000 * x, 1)


def summary_ms(values: list[float]) -> dict[str, float]:
    if not values:
        return {"n": 0}
    return {
        "n": len(values),
        "median_ms": ms(statistics.median(values)),
        "p95_ms": ms(pct(values, 95)),
        "max_ms": ms(max(values)),
    }


# ---- the moves and what the students saw ---------------------------------------------------------
def triangle(k: int, lo: float = -100.0, hi: float = 0.0, step: float = 0.5) -> float:
    """The k-th value of a back-and-forth sweep on the slider's 0.5° grid (k = 0 at ``lo``)."""
    n = round((hi - lo) / step)
    i = k % (2 * n)
    return lo + step * (i if i <= n else 2 * n - i)


def delays(
    moves: list[tuple[float, float]], log: list[tuple[float, float]]
) -> tuple[list[float], int, int]:
    """Per move, the delay until the tab showed that move or a later one.

    ``moves`` are (send time, value), ``log`` the tab's (arrival time, θ1 shown). A value
    shown is mapped to the latest move with that value sent before it arrived (values repeat
    only on the sweep's way back). Returns (delays, moves never reflected, moves seen exactly).
    """
    shown: list[tuple[float, int]] = []
    by_value: dict[float, list[int]] = {}
    for k, (_, v) in enumerate(moves):
        by_value.setdefault(v, []).append(k)
    for at, v in log:
        candidates = [k for k in by_value.get(v, []) if moves[k][0] <= at]
        if candidates:
            shown.append((at, candidates[-1]))
    exact = len({k for _, k in shown})
    out: list[float] = []
    missing = 0
    best = -1
    j = 0
    # For move k, the first arrival whose running-max index reaches k.
    running: list[tuple[float, int]] = []
    for at, k in shown:
        best = max(best, k)
        running.append((at, best))
    for k, (sent, _) in enumerate(moves):
        while j < len(running) and running[j][1] < k:
            j += 1
        if j == len(running):
            missing += 1
            continue
        out.append(max(0.0, running[j][0] - sent))
    return out, missing, exact


async def connect_many(
    url: str, n: int, prefix: str, lanes: int = 6, times: list[float] | None = None
) -> list[GuiClient]:
    """``n`` tabs, ``lanes`` at a time; ``times`` gets each one's connect-to-whole-GUI time."""
    gate = asyncio.Semaphore(lanes)

    async def one(i: int) -> GuiClient:
        async with gate:
            t0 = time.perf_counter()
            tab = await open_tab(url, f"{prefix}{i}", timeout=120.0)
            if times is not None:
                times.append(time.perf_counter() - t0)
            return tab

    return list(await asyncio.gather(*(one(i) for i in range(n))))


async def wait_all(tabs: list[GuiClient], predicate: Any, timeout: float = 60.0) -> int:
    """How many of the tabs reached ``predicate`` within ``timeout``."""
    ok = await asyncio.gather(*(t.wait_until(lambda t=t: predicate(t), timeout) for t in tabs))
    return sum(ok)


async def count_when_stable(teacher: GuiClient, quiet: float = 1.5, limit: float = 30.0) -> Any:
    start = time.monotonic()
    last, since = teacher.student_count(), time.monotonic()
    while time.monotonic() - since < quiet and time.monotonic() - start < limit:
        await asyncio.sleep(0.1)
        if teacher.student_count() != last:
            last, since = teacher.student_count(), time.monotonic()
    return last


async def drive(
    teacher: GuiClient, seconds: float, hz: float, k0: int = 0
) -> list[tuple[float, float]]:
    """The instructor drags θ1 at ``hz``: returns (send time, value) of every move."""
    uuid = teacher.find(THETA1, "GuiSliderMessage")
    moves: list[tuple[float, float]] = []
    start = time.perf_counter()
    k = 0
    while True:
        due = start + k / hz
        if due - start > seconds:
            break
        now = time.perf_counter()
        if due > now:
            await asyncio.sleep(due - now)
        value = triangle(k0 + k)
        sent = time.perf_counter()
        await teacher.set_value(uuid, value)
        moves.append((sent, value))
        k += 1
    return moves


async def drag_own(
    tab: GuiClient, seconds: float, hz: float, seed: int
) -> list[tuple[float, float]]:
    """A student drags its own θ1 (a sweep of its own, never the instructor's values)."""
    rng = random.Random(seed)
    uuid = tab.find(THETA1, "GuiSliderMessage")
    await asyncio.sleep(rng.random() / hz)
    moves: list[tuple[float, float]] = []
    start = time.perf_counter()
    k = 0
    base = 10 + 7 * seed
    while time.perf_counter() - start < seconds:
        value = triangle(base + k, lo=5.0, hi=100.0)  # never one of the instructor's values
        sent = time.perf_counter()
        await tab.set_value(uuid, value)
        moves.append((sent, value))
        k += 1
        await asyncio.sleep(max(0.0, start + k / hz - time.perf_counter()))
    return moves


# ---- the benchmark -----------------------------------------------------------------------------
async def bench(server: LabServer, args: argparse.Namespace, out: dict[str, Any]) -> None:
    pid = server.pid
    sampler = Sampler(pid)
    sampler_task = asyncio.create_task(sampler.run())
    say = print

    busy = await asyncio.to_thread(wait_idle, pid)
    a, b = await aidle(pid, 2.0)
    tree, kids = tree_rss_mb(pid)
    out["idle_no_clients"] = {
        "busy_after_ready_s": round(busy, 1),
        "cpu_pct": round(cpu_pct(a, b), 1),
        "rss_mb": round(b.rss, 1),
        "tree_rss_mb": round(tree, 1),
        "descendant_processes": kids,
    }
    say(
        f"server pid {pid}: busy for {busy:.1f} s after its 'running' line; then idle, no tab: "
        f"CPU {cpu_pct(a, b):.1f} %, RSS {b.rss:.1f} MB ({tree:.1f} MB with its {kids} "
        f"child processes)"
    )

    # ---- phase 1: connect --------------------------------------------------------------------
    t0 = time.perf_counter()
    # The instructor opens the private link (its cookie): no key to type.
    teacher = await open_tab(
        server.ws, "instructor", headers={"Cookie": server.instructor_cookie()}
    )
    await teacher.wait_until(lambda: teacher.role() == "instructor", 30.0)
    to_gui: list[float] = []
    tabs = await connect_many(server.ws, args.students, "student", times=to_gui)
    connect_s = time.perf_counter() - t0
    initial_bytes = [t.bytes_in for t in tabs]
    a, b = await aidle(pid, 3.0)
    count = await count_when_stable(teacher)
    out["connected_idle"] = {
        "students": args.students,
        "connect_all_s": round(connect_s, 2),
        "initial_gui_kb_per_tab": round(statistics.median(initial_bytes) / 1024, 1),
        "tab_connect_to_gui": summary_ms(to_gui),
        "cpu_pct": round(cpu_pct(a, b), 1),
        "rss_mb": round(b.rss, 1),
        "threads": thread_count(pid),
        "instructor_count": count,
    }
    say(
        f"{args.students} students + instructor connected in {connect_s:.1f} s "
        f"(6 at a time; one tab's connect to whole GUI: {summary_ms(to_gui)}; initial GUI "
        f"{statistics.median(initial_bytes) / 1024:.0f} KB per tab); idle: CPU "
        f"{cpu_pct(a, b):.1f} %, RSS {b.rss:.1f} MB, {thread_count(pid)} threads; "
        f'instructor shows "{count} students"'
    )

    # ---- phase 1: load -----------------------------------------------------------------------
    box = teacher.find_any(FOLLOW_LABELS, "GuiCheckboxMessage")
    await teacher.set_value(box, True)
    following = await wait_all(tabs, lambda t: t.role() == "following")
    say(f"follow-me on: {following}/{len(tabs)} students show 'following'")
    draggers, followers = tabs[: args.draggers], tabs[args.draggers :]
    for t in tabs:
        t.record_readout = True
    teacher.record_readout = True

    # ---- phase 1a: the instructor alone, every student following ----------------------------
    a = Snap.take(pid)
    solo = await drive(teacher, args.solo_seconds, 30.0, k0=101)
    b = Snap.take(pid)
    await wait_all(tabs, lambda t: t.theta1() == solo[-1][1], 60.0)
    solo_d: list[float] = []
    solo_arm: list[float] = []
    solo_exact: list[int] = []
    for t in tabs:
        d, _, e = delays(solo, t.readout_log)
        solo_d += d
        solo_exact.append(e)
        solo_arm += delays(solo, t.arm_log)[0]
        t.readout_log.clear()
        t.arm_log.clear()
    teacher.readout_log.clear()
    solo_hz = statistics.median(solo_exact) / (b.t - a.t)
    out["instructor_alone"] = {
        "seconds": round(b.t - a.t, 1),
        "moves": len(solo),
        "followers": len(tabs),
        "cpu_pct": round(cpu_pct(a, b), 1),
        "machine_busy_pct_all_cores": round(machine_pct(a, b), 1),
        "delay_instructor_to_student": summary_ms(solo_d),
        "delay_instructor_to_student_arm": summary_ms(solo_arm),
        "poses_per_s_reaching_a_student": round(solo_hz, 1),
    }
    say(
        f"instructor alone, {len(tabs)} following, {b.t - a.t:.1f} s at 30 Hz: server CPU "
        f"{cpu_pct(a, b):.1f} % (machine {machine_pct(a, b):.0f} % busy); "
        f"move -> student readout {summary_ms(solo_d)}; "
        f"move -> student's arm {summary_ms(solo_arm)}; "
        f"{solo_hz:.1f} poses/s reach a student"
    )
    bytes0 = {t.name: t.bytes_in for t in tabs}
    health_load: list[tuple[int, float]] = []

    async def time_health() -> None:
        while True:
            t_h = time.perf_counter()
            code = await asyncio.to_thread(server.health, 5.0)
            health_load.append((code, time.perf_counter() - t_h))
            await asyncio.sleep(0.5)

    health_load_task = asyncio.create_task(time_health())
    before = Snap.take(pid)
    drag_tasks = [
        asyncio.create_task(drag_own(t, args.seconds, 20.0, i)) for i, t in enumerate(draggers)
    ]
    moves = await drive(teacher, args.seconds, 30.0)
    drag_moves = await asyncio.gather(*drag_tasks)
    during = Snap.take(pid)
    health_load_task.cancel()
    with contextlib.suppress(asyncio.CancelledError):
        await health_load_task
    # Let the last moves arrive: every follower must show the instructor's last value.
    last = moves[-1][1]
    settled = await wait_all(followers, lambda t: t.theta1() == last, 60.0)
    settle_s = time.perf_counter() - moves[-1][0]
    load_s = during.t - before.t
    a, b = await aidle(pid, 3.0)
    window = sampler.window(before.t, during.t)

    all_delays: list[float] = []
    arm_delays: list[float] = []
    missing = 0
    exact: list[int] = []
    # The arm's delays by when the move was sent: the first 2 s of the load (the draggers
    # leave follow-me and build their own arm) and the rest.
    arm_early: list[float] = []
    arm_late: list[float] = []
    for t in followers:
        d, m, e = delays(moves, t.readout_log)
        a_d, a_m, _ = delays(moves, t.arm_log)
        arm_delays += a_d
        if a_m == 0:
            for (sent, _), delay in zip(moves, a_d, strict=True):
                (arm_early if sent - moves[0][0] < 2.0 else arm_late).append(delay)
        all_delays += d
        missing += m
        exact.append(e)
    own: list[float] = []
    for t, dm in zip(draggers, drag_moves, strict=True):
        d, _, _ = delays(dm, t.readout_log)
        own += d
    teacher_own, _, _ = delays(moves, teacher.readout_log)
    rates = {
        "follower": [(t.bytes_in - bytes0[t.name]) / load_s for t in followers],
        "dragger": [(t.bytes_in - bytes0[t.name]) / load_s for t in draggers],
    }
    left = sum(1 for t in draggers if t.role() == "student")
    out["load"] = {
        "seconds": round(load_s, 2),
        "instructor_moves": len(moves),
        "instructor_hz": round(len(moves) / load_s, 1),
        "draggers": len(draggers),
        "dragger_moves": sum(len(m) for m in drag_moves),
        "draggers_left_follow_me": left,
        "followers": len(followers),
        "cpu_pct": round(cpu_pct(before, during), 1),
        "health_checks": len(health_load),
        "health_not_200_within_1s": sum(1 for c, d in health_load if c != 200 or d > 1.0),
        "health_max_ms": round(max((d for _, d in health_load), default=0.0) * 1000, 1),
        "cpu_peak_pct": round(window["cpu_peak_pct"], 1),
        "rss_before_mb": round(before.rss, 1),
        "rss_max_mb": round(window["rss_max_mb"], 1),
        "rss_after_mb": round(b.rss, 1),
        "tree_rss_after_mb": round(tree_rss_mb(pid)[0], 1),
        "cpu_after_pct": round(cpu_pct(a, b), 1),
        "bench_process_cpu_pct": round(own_pct(before, during), 1),
        "machine_busy_pct_all_cores": round(machine_pct(before, during), 1),
        "delay_instructor_to_student": summary_ms(all_delays),
        "delay_instructor_to_student_arm": summary_ms(arm_delays),
        "delay_instructor_to_student_arm_first_2s": summary_ms(arm_early),
        "delay_instructor_to_student_arm_after_2s": summary_ms(arm_late),
        "pairs_never_reflected": missing,
        "moves_seen_exactly_per_student_median": statistics.median(exact) if exact else 0,
        "poses_per_s_reaching_a_student": round(statistics.median(exact) / load_s, 1)
        if exact
        else 0.0,
        "followers_with_last_pose": settled,
        "last_pose_all_arrived_after_s": round(settle_s, 2),
        "delay_dragger_own_readout": summary_ms(own),
        "delay_instructor_own_readout": summary_ms(teacher_own),
        "kbytes_per_s_per_follower_median": round(statistics.median(rates["follower"]) / 1024, 1),
        "kbytes_per_s_per_follower_max": round(max(rates["follower"]) / 1024, 1),
        "kbytes_per_s_per_dragger_median": round(statistics.median(rates["dragger"]) / 1024, 1)
        if draggers
        else 0.0,
    }
    L = out["load"]
    D = L["delay_instructor_to_student"]
    say(
        f"load {load_s:.1f} s: instructor {len(moves)} moves ({L['instructor_hz']} Hz), "
        f"{len(draggers)} draggers {L['dragger_moves']} moves ({left} left follow-me), "
        f"{len(followers)} followers"
    )
    say(
        f"  server CPU {L['cpu_pct']} % of one core (peak {L['cpu_peak_pct']} % over 0.5 s); "
        f"RSS {L['rss_before_mb']} -> max {L['rss_max_mb']} -> {L['rss_after_mb']} MB after; "
        f"CPU after {L['cpu_after_pct']} %"
    )
    say(
        f"  this benchmark process (every simulated tab): CPU {L['bench_process_cpu_pct']} %; "
        f"whole machine busy {L['machine_busy_pct_all_cores']} % of its "
        f"{os.cpu_count()} cores (other workers share them)"
    )
    say(
        f"  instructor move -> student readout, {D.get('n', 0)} student x move pairs: "
        f"median {D.get('median_ms')} ms, p95 {D.get('p95_ms')} ms, max {D.get('max_ms')} ms; "
        f"{missing} pairs never reflected; a student saw "
        f"{L['moves_seen_exactly_per_student_median']} of {len(moves)} moves exactly "
        f"({L['poses_per_s_reaching_a_student']} poses/s; the latest pose wins); "
        f"last pose at {settled}/{len(followers)} followers "
        f"{settle_s:.2f} s after it was sent"
    )
    arm = L["delay_instructor_to_student_arm"]
    say(f"  instructor move -> student's arm (the shared arm): {arm}")
    say(
        f"    moves of the first 2 s: {L['delay_instructor_to_student_arm_first_2s']}; "
        f"after: {L['delay_instructor_to_student_arm_after_2s']}"
    )
    say(
        f"  /api/health during the load: {L['health_checks']} checks, "
        f"{L['health_not_200_within_1s']} not 200 within 1 s, slowest {L['health_max_ms']} ms"
    )
    say(
        f"  dragger's own slider -> own readout: {L['delay_dragger_own_readout']}; "
        f"instructor's own: {L['delay_instructor_own_readout']}"
    )
    say(
        f"  bytes per student: follower median {L['kbytes_per_s_per_follower_median']} KB/s "
        f"(max {L['kbytes_per_s_per_follower_max']}), dragger median "
        f"{L['kbytes_per_s_per_dragger_median']} KB/s"
    )

    # ---- phase 2: connect / disconnect cycles -------------------------------------------------
    await teacher.set_value(box, False)
    await wait_all(tabs, lambda t: t.role() == "student", 30.0)
    count0 = await count_when_stable(teacher)
    rss: list[float] = []
    cyc_times: list[float] = []
    errors: list[str] = []

    async def lane(n: int, lane_id: int) -> None:
        for i in range(n):
            t1 = time.perf_counter()
            try:
                tab = await open_tab(server.ws, f"cycle{lane_id}-{i}", timeout=60.0)
            except Exception as exc:
                errors.append(repr(exc))
                continue
            tab.abort()
            await tab.close()
            cyc_times.append(time.perf_counter() - t1)

    lanes = 4
    half = args.cycles // 2
    await asyncio.sleep(0.5)
    rss.append(rss_mb(pid))
    t_cycles = time.perf_counter()
    for _ in range(2):
        await asyncio.gather(*(lane(half // lanes, k) for k in range(lanes)))
        await count_when_stable(teacher)
        await asyncio.sleep(1.0)
        rss.append(rss_mb(pid))
    cycles_s = time.perf_counter() - t_cycles
    count1 = await count_when_stable(teacher)
    done = len(cyc_times)
    per_cycle_kb = (rss[2] - rss[1]) * 1024 / max(1, done // 2)
    out["cycles"] = {
        "cycles": done,
        "errors": len(errors),
        "seconds": round(cycles_s, 1),
        "cycle_median_ms": ms(statistics.median(cyc_times)) if cyc_times else None,
        "rss_before_mb": round(rss[0], 1),
        "rss_after_half_mb": round(rss[1], 1),
        "rss_after_mb": round(rss[2], 1),
        "rss_second_half_kb_per_cycle": round(per_cycle_kb, 1),
        "students_before": count0,
        "students_after": count1,
        "threads_after": thread_count(pid),
    }
    say(
        f"cycles: {done} connect / whole GUI / abrupt close in {cycles_s:.1f} s "
        f"({len(errors)} errors, {ms(statistics.median(cyc_times)) if cyc_times else '-'} ms "
        f"each); RSS {rss[0]:.1f} -> {rss[1]:.1f} (after {done // 2}) -> {rss[2]:.1f} MB "
        f"({per_cycle_kb:.1f} KB per cycle over the second half); instructor shows "
        f"{count0} students before, {count1} after; {thread_count(pid)} threads"
    )
    if errors:
        say(f"  first error: {errors[0]}")

    # ---- phase 3: tabs vanishing mid-update --------------------------------------------------
    await teacher.set_value(box, True)
    vanishers = await connect_many(server.ws, args.vanishers, "vanisher")
    everyone = [*followers, *vanishers]
    await wait_all(everyone, lambda t: t.role() == "following", 30.0)
    for t in followers:
        t.readout_log.clear()
        t.record_readout = True
    count_v0 = await count_when_stable(teacher)
    health: list[int] = []

    async def ask_health() -> None:
        while True:
            health.append(await asyncio.to_thread(server.health, 5.0))
            await asyncio.sleep(0.5)

    v_before = Snap.take(pid)
    health_task = asyncio.create_task(ask_health())
    drive_task = asyncio.create_task(drive(teacher, args.vanish_seconds, 30.0, k0=17))
    gap = args.vanish_seconds * 0.8 / max(1, len(vanishers))
    for t in vanishers:
        await asyncio.sleep(gap)
        t.abort()  # mid-stream: frames are on their way to it
    vmoves = await drive_task
    v_during = Snap.take(pid)
    last = vmoves[-1][1]
    got_last = await wait_all(followers, lambda t: t.theta1() == last, 60.0)
    health_task.cancel()
    with contextlib.suppress(asyncio.CancelledError):
        await health_task
    vd: list[float] = []
    vmissing = 0
    for t in followers:
        d, m, _ = delays(vmoves, t.readout_log)
        vd += d
        vmissing += m
    await asyncio.gather(*(t.close() for t in vanishers))
    count_v1 = await count_when_stable(teacher)
    out["vanish"] = {
        "vanished": len(vanishers),
        "seconds": round(v_during.t - v_before.t, 1),
        "moves": len(vmoves),
        "server_alive": server.alive(),
        "health_checks": len(health),
        "health_not_200": sum(1 for h in health if h != 200),
        "health_after": server.health(),
        "followers_with_last_pose": got_last,
        "followers": len(followers),
        "delay_instructor_to_student": summary_ms(vd),
        "pairs_never_reflected": vmissing,
        "cpu_pct": round(cpu_pct(v_before, v_during), 1),
        "rss_before_mb": round(v_before.rss, 1),
        "rss_after_mb": round(rss_mb(pid), 1),
        "students_before": count_v0,
        "students_after": count_v1,
    }
    V = out["vanish"]
    say(
        f"vanish: {len(vanishers)} following tabs reset mid-stream over "
        f"{V['seconds']} s ({len(vmoves)} moves): server alive {V['server_alive']}, "
        f"/api/health {len(health) - V['health_not_200']}/{len(health)} x 200 during, "
        f"{V['health_after']} after; last pose at {got_last}/{len(followers)} followers; "
        f"delay {V['delay_instructor_to_student']}; RSS {V['rss_before_mb']} -> "
        f"{V['rss_after_mb']} MB; instructor shows "
        f"{count_v0} students before, {count_v1} after"
    )

    # ---- phase 4: tabs that go before their GUI arrived --------------------------------------
    await teacher.set_value(box, False)
    count_e0 = await count_when_stable(teacher)
    rss_e0 = rss_mb(pid)
    for i in range(args.early):
        tab = await GuiClient(server.ws, f"early{i}").connect()
        if i % 2:
            await tab.wait_until(lambda tab=tab: tab.frames_in > 0, 5.0)  # first frame of the GUI
            tab.abort()
        await tab.close()
    await asyncio.sleep(2.0)
    count_e1 = await count_when_stable(teacher)
    out["early_close"] = {
        "tabs": args.early,
        "students_before": count_e0,
        "students_after": count_e1,
        "ghost_students": (count_e1 or 0) - (count_e0 or 0),
        "rss_before_mb": round(rss_e0, 1),
        "rss_after_mb": round(rss_mb(pid), 1),
    }
    say(
        f"early close: {args.early} tabs closed before their GUI arrived (half right after "
        f"the camera message, half after the first frame): instructor shows {count_e0} "
        f"students before, {count_e1} after ({(count_e1 or 0) - (count_e0 or 0)} ghost "
        f"students); RSS {rss_e0:.1f} -> {rss_mb(pid):.1f} MB"
    )

    # ---- the end: everyone leaves ------------------------------------------------------------
    await asyncio.gather(*(t.close() for t in tabs))
    await asyncio.sleep(2.0)
    last_count = await count_when_stable(teacher)
    a, b = await aidle(pid, 3.0)
    tree, kids = tree_rss_mb(pid)
    out["all_closed"] = {
        "instructor_count": last_count,
        "cpu_pct": round(cpu_pct(a, b), 1),
        "rss_mb": round(b.rss, 1),
        "tree_rss_mb": round(tree, 1),
        "threads": thread_count(pid),
    }
    say(
        f"all {len(tabs)} students closed: instructor shows {last_count} students; idle CPU "
        f"{cpu_pct(a, b):.1f} %, RSS {b.rss:.1f} MB ({tree:.1f} MB with children), "
        f"{thread_count(pid)} threads"
    )
    await teacher.close()
    sampler_task.cancel()
    with contextlib.suppress(asyncio.CancelledError):
        await sampler_task


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--students", type=int, default=60)
    parser.add_argument("--draggers", type=int, default=10)
    parser.add_argument("--seconds", type=float, default=20.0)
    parser.add_argument("--solo-seconds", type=float, default=6.0)
    parser.add_argument("--cycles", type=int, default=200)
    parser.add_argument("--vanishers", type=int, default=10)
    parser.add_argument("--vanish-seconds", type=float, default=6.0)
    parser.add_argument("--early", type=int, default=20)
    parser.add_argument(
        "--one-process",
        action="store_true",
        help="start the server with --one-process (the GUI in the server's process)",
    )
    args = parser.parse_args(argv)

    started = time.perf_counter()
    with open("/proc/loadavg", encoding="ascii") as f:
        load = f.read().split()[:3]
    out: dict[str, Any] = {
        "machine": {
            "python": platform.python_version(),
            "cores": len(os.sched_getaffinity(0)),
            "loadavg_at_start": [float(x) for x in load],
        }
    }
    print(
        f"SCARA Lab classroom benchmark: Python {platform.python_version()}, "
        f"{out['machine']['cores']} cores, load average {' '.join(load)} at start"
    )
    t = time.perf_counter()
    server = start_server(KEY, args=("--one-process",) if args.one_process else ())
    out["server_start_s"] = round(time.perf_counter() - t, 2)
    print(f"scara-lab --classroom ready in {out['server_start_s']} s (port {server.port})")
    try:
        asyncio.run(bench(server, args, out))
    finally:
        alive = server.alive()
        code = server.stop()
        log = server.output()
        out["server"] = {
            "alive_at_end": alive,
            "exit_code_on_sigterm": code,
            "tracebacks_in_output": log.count("Traceback"),
            "warnings_in_output": log.count("Warning"),
        }
        out["total_s"] = round(time.perf_counter() - started, 1)
        with open("/proc/loadavg", encoding="ascii") as f:
            out["machine"]["loadavg_at_end"] = [float(x) for x in f.read().split()[:3]]
        print(
            f"server: alive at the end {alive}, exit code {code} on SIGTERM, "
            f"{log.count('Traceback')} tracebacks and {log.count('Warning')} warnings in its "
            f"output; total {out['total_s']} s; load average at the end "
            f"{' '.join(str(x) for x in out['machine']['loadavg_at_end'])}"
        )
        for line in log.splitlines():
            if "Warning" in line or "Error" in line:
                print(f"  server said: {line.strip()[:160]}")
                break
        print(json.dumps(out, ensure_ascii=False))
    return 0


if __name__ == "__main__":
    sys.exit(main())
