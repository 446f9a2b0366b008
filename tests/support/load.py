"""What an honest student and a monitor see while someone loads the server.

:class:`HonestStudent` is a tab (from an address of its own) that moves θ1 every
``period`` seconds and times each move to its readout; :class:`HealthProbe` asks
``/api/health`` every ``period`` seconds and times each answer. Both record figures for
the tests to print; the tests assert behaviour (every move answered, health 200), never
a figure against a clock.
"""

from __future__ import annotations

import asyncio
import contextlib
import http.client
import json
import statistics
import threading
import time
from typing import Any

from tests.support.classroom_client import GuiClient, open_tab

THETA1 = "θ1 (°)"
#: A formula whose check takes the checker's whole CPU-time limit, or most of it.
SLOW_FORMULA = "(a1+a2+d4+m1+m2+m3+lG1+lG2+I4+g)**6*(c1+s1+c2+s2+c4+s4)**6 - a1*c1"


def figures(samples: list[float]) -> str:
    """``median / max`` in ms, and the count."""
    if not samples:
        return "no samples"
    return (
        f"median {statistics.median(samples) * 1000:.0f} ms, "
        f"max {max(samples) * 1000:.0f} ms ({len(samples)})"
    )


class HonestStudent:
    """A tab that keeps moving θ1 and times each move to its readout."""

    def __init__(self, url: str, address: str = "127.0.0.2", timeout: float = 30.0) -> None:
        self.url = url
        self.address = address
        self.timeout = timeout
        self.tab: GuiClient | None = None
        self.latencies: list[float] = []
        self.lost = 0  # moves whose readout did not come within ``timeout``
        self._stop = asyncio.Event()
        self._value = 0.0

    async def open(self) -> HonestStudent:
        self.tab = await open_tab(self.url, "honest", 60.0, local_address=self.address)
        return self

    async def move_once(self) -> float | None:
        tab = self.tab
        assert tab is not None
        self._value = 10.0 if self._value != 10.0 else 20.0
        value = self._value
        started = time.perf_counter()
        await tab.move(THETA1, value)
        if await tab.wait_until(lambda: tab.theta1() == value, self.timeout):
            elapsed = time.perf_counter() - started
            self.latencies.append(elapsed)
            return elapsed
        self.lost += 1
        return None

    async def keep_moving(self, period: float = 0.25) -> None:
        while not self._stop.is_set():
            await self.move_once()
            with contextlib.suppress(asyncio.TimeoutError):
                await asyncio.wait_for(self._stop.wait(), period)

    def stop(self) -> None:
        self._stop.set()

    async def close(self) -> None:
        if self.tab is not None:
            await self.tab.close()


class HealthProbe:
    """``GET /api/health`` every ``period`` s, in a thread: (status, seconds) each time."""

    def __init__(self, port: int, period: float = 0.2, timeout: float = 10.0) -> None:
        self.port = port
        self.period = period
        self.timeout = timeout
        self.answers: list[tuple[int, float]] = []
        self._stop = threading.Event()
        self._thread = threading.Thread(target=self._run, daemon=True, name="health-probe")

    def __enter__(self) -> HealthProbe:
        self._thread.start()
        return self

    def __exit__(self, *_exc: object) -> None:
        self._stop.set()
        self._thread.join(self.timeout + 2)

    def _run(self) -> None:
        while not self._stop.is_set():
            started = time.perf_counter()
            try:
                conn = http.client.HTTPConnection("127.0.0.1", self.port, timeout=self.timeout)
                conn.request("GET", "/api/health")
                status = conn.getresponse().status
                conn.close()
            except OSError:
                status = 0
            self.answers.append((status, time.perf_counter() - started))
            self._stop.wait(self.period)

    @property
    def statuses(self) -> set[int]:
        return {s for s, _ in self.answers}

    @property
    def latencies(self) -> list[float]:
        return [t for _, t in self.answers]


def post_json(
    port: int,
    path: str,
    body: Any,
    source: str = "127.0.0.66",
    timeout: float = 120.0,
    raw: bytes | None = None,
) -> tuple[int, dict[str, str], bytes]:
    """POST from the loopback address ``source`` (another machine of the class): status,
    headers (lower-case names), body."""
    conn = http.client.HTTPConnection(
        "127.0.0.1", port, timeout=timeout, source_address=(source, 0)
    )
    try:
        data = raw if raw is not None else json.dumps(body).encode()
        conn.request("POST", path, data, {"Content-Type": "application/json"})
        r = conn.getresponse()
        return r.status, {k.lower(): v for k, v in r.getheaders()}, r.read()
    finally:
        conn.close()
