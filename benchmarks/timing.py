"""How the benchmarks time a call: the median of several runs, on a loaded machine."""

from __future__ import annotations

import statistics
import time
import timeit
from collections.abc import Callable
from typing import Any

#: Runs a timing takes the median of.
REPEAT = 7


def per_call(func: Callable[[], Any], repeat: int = REPEAT) -> dict[str, float]:
    """Median over ``repeat`` runs of one call's time (s); loop size from autorange (≥ 0.2 s)."""
    timer = timeit.Timer(func)
    number, _ = timer.autorange()
    times = [t / number for t in timer.repeat(repeat=repeat, number=number)]
    return {"median_s": statistics.median(times), "min_s": min(times), "number": number}


def wall(func: Callable[[], Any], repeat: int = REPEAT) -> tuple[float, Any]:
    """Median wall time (s) of ``repeat`` calls, and the last call's result."""
    times, out = [], None
    for _ in range(repeat):
        start = time.perf_counter()
        out = func()
        times.append(time.perf_counter() - start)
    return statistics.median(times), out


def cpu_and_wall(func: Callable[[], Any], repeat: int = 3) -> tuple[float, float, Any]:
    """Medians of (wall, process CPU) seconds: the CPU time is what a loaded machine changes
    least (the wall time of a run waits for the other jobs on the shared cores)."""
    walls, cpus, out = [], [], None
    for _ in range(repeat):
        start, cpu = time.perf_counter(), time.process_time()
        out = func()
        cpus.append(time.process_time() - cpu)
        walls.append(time.perf_counter() - start)
    return statistics.median(walls), statistics.median(cpus), out
