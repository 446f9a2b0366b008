"""The answer checker is shared fairly: one client flooding checks does not hold the others up.

A flooding client (eight threads sending slow checks back to back) and a normal client
(one check at a time) share a pool of two workers. The flooder gets "busy" beyond its
share (:data:`app.check.CLIENT_LIMIT` checks running or waiting); the normal client's checks
all come back "checked", and each waits for at most one of the flooder's checks, not for
its whole queue. The same scenario without per-client turns (every call anonymous) shows
what fairness buys; the delays are printed (not asserted against a clock, but against each
other: the fair waits are shorter than the unfair ones).
"""

from __future__ import annotations

import dataclasses
import statistics
import threading
import time
from collections import Counter
from collections.abc import Iterator

import pytest
from fastapi.testclient import TestClient

import app.check as check
from app.api.main import create_app
from app.check.pool import WorkerPool

SLOW_S = 0.6  # one flooding check (a worker job that sleeps, then answers)
FLOOD_S = 4.0  # how long the flood lasts
FLOODERS = 8  # threads of the flooding client
NORMAL_CHECKS = 4


@pytest.fixture(scope="module")
def small_pool() -> Iterator[WorkerPool]:
    pool = WorkerPool(size=2)
    assert pool.wait_ready(), "the check workers did not start"
    yield pool
    pool.shutdown()


def _scenario(
    pool: WorkerPool, flooder: str | None, normal: str | None, slow: float = SLOW_S
) -> dict[str, object]:
    """Flood with ``flooder``'s key (checks of ``slow`` seconds) while ``normal`` checks
    answers one at a time (with the app's time limit)."""
    outcomes: Counter[str] = Counter()
    lock = threading.Lock()
    stop = time.monotonic() + FLOOD_S

    def flood() -> None:
        while time.monotonic() < stop:
            status, _ = pool.call("sleep", (slow,), timeout=slow + 2.0, client=flooder)
            with lock:
                outcomes[status] += 1
            if status == "limit":
                time.sleep(0.01)  # a script retrying at once, politely enough for the test

    threads = [threading.Thread(target=flood, daemon=True) for _ in range(FLOODERS)]
    for t in threads:
        t.start()
    time.sleep(0.8)  # the flood is under way
    delays, results = [], []
    for k in range(NORMAL_CHECKS):
        answer = "a1*c1 + a2*c12" if k % 2 == 0 else "a1*c1 - a2*c12"
        started = time.monotonic()
        status, result = pool.call("check", ("A04[0,3]", answer), client=normal)
        delays.append(time.monotonic() - started)
        results.append((status, result))
    normal_done = time.monotonic()
    for t in threads:
        t.join()
    flood_done = time.monotonic()
    return {
        "outcomes": outcomes,
        "delays": delays,
        "results": results,
        "served_before_flood_ended": normal_done < flood_done,
    }


def _report(name: str, run: dict[str, object]) -> None:
    delays = run["delays"]
    assert isinstance(delays, list)
    print(
        f"\n{name}: normal client's checks: median {statistics.median(delays) * 1000:.0f} ms, "
        f"max {max(delays) * 1000:.0f} ms; flooder's calls: {dict(run['outcomes'])}"  # type: ignore[arg-type]
    )


def test_a_flooding_client_does_not_hold_up_the_others(small_pool: WorkerPool) -> None:
    fair = _scenario(small_pool, flooder="api:10.0.0.66", normal="tab:student")
    _report("fair (per-client turns and limit)", fair)
    unfair = _scenario(small_pool, flooder=None, normal=None)
    _report("anonymous (one queue, no limit)", unfair)

    outcomes = fair["outcomes"]
    assert isinstance(outcomes, Counter)
    assert outcomes["limit"] > 0  # the flooder is told "busy" beyond its share
    assert outcomes["ok"] > 0  # and still gets its share
    for status, result in fair["results"]:  # type: ignore[attr-defined]
        assert status == "ok" and result["status"] == "checked"
    assert fair["served_before_flood_ended"]
    # Each fair check waits for at most one flooding check; anonymous ones wait behind the
    # flooder's queue (six waiting calls for two workers): longer, on any machine.
    fair_delays, unfair_delays = fair["delays"], unfair["delays"]
    assert isinstance(fair_delays, list) and isinstance(unfair_delays, list)
    assert max(fair_delays) < statistics.median(unfair_delays)


def test_the_app_pool_size_serves_the_others_at_once() -> None:
    """With the app's pool size (two workers per core, at most 4), a flooder holds at most
    :data:`app.check.CLIENT_LIMIT` workers: the others are served without waiting for it."""
    pool = WorkerPool(size=max(check.POOL_SIZE, check.CLIENT_LIMIT + 1))
    try:
        assert pool.wait_ready()
        run = _scenario(pool, flooder="api:10.0.0.66", normal="tab:student", slow=2.0)
    finally:
        pool.shutdown()
    _report(f"fair, {pool.size} workers", run)
    for status, result in run["results"]:  # type: ignore[attr-defined]
        assert status == "ok" and result["status"] == "checked"
    delays = run["delays"]
    assert isinstance(delays, list)
    assert max(delays) < 2.0  # never behind one of the flooder's 2 s checks


def test_a_client_over_its_share_is_busy_at_once(small_pool: WorkerPool) -> None:
    done = threading.Event()

    def hold() -> None:
        small_pool.call("sleep", (1.0,), timeout=3.0, client="tab:a")
        done.set()

    holders = [threading.Thread(target=hold) for _ in range(check.CLIENT_LIMIT)]
    for t in holders:
        t.start()
    time.sleep(0.2)
    refused = small_pool.refused
    assert small_pool.call("ping", (), client="tab:a") == ("limit", None)
    assert small_pool.refused == refused + 1
    status, result = small_pool.call("ping", (), client="tab:b")  # another tab is served
    assert status == "ok" and result["status"] == "pong"
    for t in holders:
        t.join()
    assert small_pool.call("ping", (), client="tab:a")[0] == "ok"  # its share is back


def test_the_api_keys_clients_by_address(monkeypatch: pytest.MonkeyPatch) -> None:
    seen: list[str | None] = []

    def fake(request, on_done):  # type: ignore[no-untyped-def]
        seen.append(request.client)
        return real(dataclasses.replace(request, answer="1", client="unit-test"), on_done)

    real = check.submit_check
    with TestClient(create_app()) as c:
        assert check.pool().wait_ready()
        monkeypatch.setattr(check, "submit_check", fake)
        r = c.post("/api/check", json={"question": "1b", "quantity": "A04[3,3]", "answer": "1"})
    assert r.status_code == 200 and r.json()["verdict"] == "right"
    assert seen == ["addr:testclient"]


def test_busy_answer_says_why() -> None:
    for lang, words in (("fr", "encore en cours"), ("en", "still running")):
        body: dict[str, object] = {}
        # A client already at its limit (held by sleeping checks), asking once more.
        holders = [
            threading.Thread(
                target=check.pool().call, args=("sleep", (1.0,)), kwargs={"client": "tab:busy"}
            )
            for _ in range(check.CLIENT_LIMIT)
        ]
        assert check.pool().wait_ready()
        for t in holders:
            t.start()
        time.sleep(0.2)
        body = check.check_answer("1b", "A04[0,3]", "a1", lang, client="tab:busy")
        for t in holders:
            t.join()
        assert body["status"] == "busy" and body["verdict"] is None
        assert words in str(body["message"])
