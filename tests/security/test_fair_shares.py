"""No student can slow down the class: the heavy paths against the real server.

One student (the loopback address 127.0.0.66, another "machine" of the class) floods the
heavy paths: "check my answer" from 8 tabs at 4 clicks a second with a slow formula, then
simulations, batches of 10,000 states and graded sheets through the API, all at once.
Meanwhile an honest student (127.0.0.2) keeps moving a slider, another (127.0.0.3) checks
answers, and a monitor asks ``/api/health`` five times a second.

What is asserted is behaviour: the attacker gets "busy" beyond its share (in the tab, and
429 with ``Retry-After`` from the API), every honest move is answered, every honest check
gets a verdict, health stays 200 and every request is answered. The figures (the honest
readout's delay, health's) are printed, not compared with a clock: the machine is shared.
"""

from __future__ import annotations

import asyncio
import json
import threading
import time
from collections import Counter
from collections.abc import Iterator
from concurrent.futures import ThreadPoolExecutor

import pytest

from app.check import quantities
from app.check.texts import words
from tests.support.classroom_client import (
    GuiClient,
    LabServer,
    open_tab,
    run_in_thread,
    running_server,
)
from tests.support.grading_sheets import class_of_sheets
from tests.support.load import SLOW_FORMULA, HealthProbe, HonestStudent, figures, post_json

KEY = "ci-fair-shares-key-z3"
ATTACKER = "127.0.0.66"
CHECKER = "127.0.0.3"
#: What a check's result shows once answered (not "checking").
ANSWERED = ("right", "wrong", "invalid", "timeout", "busy", "busy_client", "error")


@pytest.fixture(scope="module")
def lab() -> Iterator[LabServer]:
    with running_server(KEY) as server:
        yield server


#: The result checked: one formula (⁰A₄'s entry (1, 4)), so that a slow text really takes a
#: worker's time (a whole matrix typed as one formula is refused at once for its size).
SCALAR_RESULT = "A04[0,3]"


async def check_controls(tab: GuiClient) -> tuple[str, str, str]:
    """The answer field, the button and the result of the first "check my answer" folder,
    its result set to :data:`SCALAR_RESULT`."""
    button = tab.find(words("fr")["check"], "GuiButtonMessage")
    folder = tab.gui[button]["container_uuid"]
    inside = [(u, e) for u, e in tab.gui.items() if e.get("container_uuid") == folder]
    answer = next(u for u, e in inside if e["type"] == "GuiTextMessage")
    out = next(u for u, e in inside if e["type"] == "GuiHtmlMessage" and not e.get("content"))
    choice = next(u for u, e in inside if e["type"] == "GuiDropdownMessage")
    label = next(
        it["label"]["text"]
        for it in quantities("fr")["questions"][1]["quantities"]
        if it["id"] == SCALAR_RESULT
    )
    await tab.set_value(choice, label)
    return answer, button, out


def verdict_of(tab: GuiClient, out: str) -> str | None:
    content = tab.gui[out].get("content") or ""
    marker = 'data-verdict="'
    return content.split(marker, 1)[1].split('"', 1)[0] if marker in content else None


async def honest_checks(url: str, until: float, seen: list[str], delays: list[float]) -> None:
    """Another honest student checking a quick answer again and again (one at a time)."""
    tab = await open_tab(url, "honest-checker", 60.0, local_address=CHECKER)
    try:
        answer, button, out = await check_controls(tab)
        await tab.set_value(answer, "0")
        while time.monotonic() < until:
            started = time.perf_counter()
            await tab.click(button)
            if await tab.wait_until(lambda: verdict_of(tab, out) in ANSWERED, 60.0):
                delays.append(time.perf_counter() - started)
            seen.append(str(verdict_of(tab, out)))
            tab.gui[out]["content"] = ""
            await asyncio.sleep(0.5)
    finally:
        await tab.close()


async def recovery(student: HonestStudent) -> float | None:
    """From the end of an attack to the honest student's next readout."""
    return await student.move_once()


def test_a_check_flood_from_many_tabs_is_busy_and_the_class_is_not_slowed(lab: LabServer) -> None:
    result: dict[str, object] = {}

    async def scenario() -> None:
        student = await HonestStudent(lab.ws).open()
        baseline = HonestStudent(lab.ws)
        baseline.tab = student.tab
        for _ in range(8):
            await baseline.move_once()
        attackers = [
            await open_tab(lab.ws, f"flood-{k}", 60.0, local_address=ATTACKER) for k in range(8)
        ]
        shown: Counter[str] = Counter()
        stop = time.monotonic() + 15.0

        async def flood(tab: GuiClient) -> None:
            answer, button, out = await check_controls(tab)
            await tab.set_value(answer, SLOW_FORMULA)
            while time.monotonic() < stop:
                await tab.click(button)
                await asyncio.sleep(0.25)
                shown[str(verdict_of(tab, out))] += 1

        checks: list[str] = []
        check_delays: list[float] = []
        with HealthProbe(lab.port) as health:
            moving = asyncio.create_task(student.keep_moving())
            await asyncio.gather(
                *(flood(t) for t in attackers), honest_checks(lab.ws, stop, checks, check_delays)
            )
            student.stop()
            await moving
            ended = time.perf_counter()
            back = await recovery(student)
        result.update(
            baseline=baseline.latencies,
            during=student.latencies,
            lost=student.lost,
            recovery=(time.perf_counter() - ended) if back is not None else None,
            health=health.answers,
            shown=dict(shown),
            checks=checks,
            check_delays=check_delays,
        )
        for tab in attackers:
            await tab.close()
        await student.close()

    run_in_thread(scenario, limit=180.0)
    print(
        "\ncheck flood (8 tabs of one student, 4 clicks/s each, a slow formula, 15 s):"
        f"\n  honest readout before: {figures(result['baseline'])}"  # type: ignore[arg-type]
        f"\n  honest readout during: {figures(result['during'])}, lost {result['lost']}"  # type: ignore[arg-type]
        f"\n  back after the attack: {result['recovery']}"
        f"\n  health during: {figures([t for _, t in result['health']])}, statuses "  # type: ignore[union-attr]
        f"{sorted({s for s, _ in result['health']})}"  # type: ignore[union-attr]
        f"\n  honest checks: {Counter(result['checks'])}, {figures(result['check_delays'])}"  # type: ignore[arg-type]
        f"\n  the attacker's tabs showed: {result['shown']}"
    )
    assert result["lost"] == 0  # every honest move was answered
    assert result["recovery"] is not None
    assert {s for s, _ in result["health"]} == {200}  # type: ignore[union-attr]
    assert result["checks"] and set(result["checks"]) <= {"right", "wrong"}  # type: ignore[arg-type]
    # Over the student's share, a click is refused at once: by the tab (its own check still
    # runs: "busy_client") or by the pool (the address's share is used: "busy").
    refused = result["shown"].get("busy_client", 0) + result["shown"].get("busy", 0)  # type: ignore[union-attr]
    assert refused > 0


def _simulate_body() -> dict[str, object]:
    return {"scenario": "free", "duration": 2.0, "samples": 201}


def _batch_body() -> bytes:
    states = [{"q": [0.1 * (k % 30), 0.5, 0.1, 0.2]} for k in range(10_000)]
    return json.dumps(states).encode()


def test_heavy_api_calls_from_one_address_are_shared_and_the_class_is_not_slowed(
    lab: LabServer,
) -> None:
    """16 simulations, 4 batches of 10,000 states and 2 graded sheets at once from one
    address, each sent again after ``Retry-After`` while refused: it gets its share (429
    beyond), each kind is served in turn, and the others are not slowed."""
    sheet = class_of_sheets(1, 60, distinct=True)[0]
    calls = (
        [("/api/simulate", _simulate_body(), None)] * 16
        + [("/api/panels/batch", None, _batch_body())] * 4
        + [("/api/grade", sheet, None)] * 2
    )
    answers: list[tuple[str, int, dict[str, str], bytes]] = []
    lock = threading.Lock()

    give_up = time.monotonic() + 150.0

    def attack(call: tuple[str, object, bytes | None]) -> None:
        """Send, and send again after ``Retry-After`` while busy (a persistent script)."""
        path, body, raw = call
        while True:
            code, headers, data = post_json(lab.port, path, body, ATTACKER, 300.0, raw)
            with lock:
                answers.append((path, code, headers, data))
            if code not in (429, 503) or time.monotonic() > give_up:
                return
            time.sleep(float(headers.get("retry-after", "1")))

    result: dict[str, object] = {}

    async def scenario() -> None:
        student = await HonestStudent(lab.ws).open()
        with HealthProbe(lab.port) as health, ThreadPoolExecutor(len(calls)) as pool:
            moving = asyncio.create_task(student.keep_moving())
            futures = [pool.submit(attack, c) for c in calls]
            checks = []
            while not all(f.done() for f in futures):
                started = time.perf_counter()
                code, _h, data = await asyncio.to_thread(
                    post_json,
                    lab.port,
                    "/api/check",
                    {"question": "1b", "quantity": "A04[0,3]", "answer": "a1*c1 + a2*c12"},
                    CHECKER,
                )
                checks.append(
                    (code, json.loads(data).get("verdict"), time.perf_counter() - started)
                )
                await asyncio.sleep(0.5)
            student.stop()
            await moving
            for f in futures:
                f.result()
        result.update(
            during=student.latencies, lost=student.lost, health=health.answers, checks=checks
        )
        await student.close()

    run_in_thread(scenario, limit=400.0)
    codes = Counter((path, code) for path, code, _h, _d in answers)
    batches = [d for p, c, _h, d in answers if p == "/api/panels/batch" and c == 200]
    graded = [json.loads(d) for p, c, _h, d in answers if p == "/api/grade" and c == 200]
    print(
        "\nheavy API calls from one address (16 simulate, 4 batches of 10,000, 2 sheets of 60):"
        f"\n  answers: {dict(codes)}"
        f"\n  honest readout during: {figures(result['during'])}, lost {result['lost']}"  # type: ignore[arg-type]
        f"\n  health during: {figures([t for _, t in result['health']])}, statuses "  # type: ignore[union-attr]
        f"{sorted({s for s, _ in result['health']})}"  # type: ignore[union-attr]
        f"\n  honest API checks: {Counter((c, v) for c, v, _ in result['checks'])}, "  # type: ignore[union-attr]
        f"{figures([t for _c, _v, t in result['checks']])}"  # type: ignore[union-attr]
        f"\n  graded sheets: {[g['counts'] for g in graded]}"
        f"\n  batch responses: {[round(len(b) / 1e6, 1) for b in batches]} MB"
    )
    for path in ("/api/simulate", "/api/panels/batch", "/api/grade"):
        assert codes[(path, 200)] > 0, path  # the attacker gets its share of each
    assert {code for _p, code, _h, _d in answers} <= {200, 429, 503}
    refused = [h for _p, code, h, _d in answers if code in (429, 503)]
    assert refused and all(h.get("retry-after") for h in refused)
    for g in graded:  # a sheet is marked completely: every answer has its verdict
        assert sum(g["counts"].values()) == 60 and g["counts"]["unchecked"] == 0, g["counts"]
    assert result["lost"] == 0
    assert {s for s, _ in result["health"]} == {200}  # type: ignore[union-attr]
    assert result["checks"] and all(c == 200 and v == "right" for c, v, _ in result["checks"])  # type: ignore[union-attr]


def _status_kb(pid: int, field: str) -> int:
    with open(f"/proc/{pid}/status", encoding="ascii") as f:
        for line in f:
            if line.startswith(field + ":"):
                return int(line.split()[1])
    raise AssertionError(f"no {field} in /proc/{pid}/status")


def test_bodies_of_400000_unknown_keys_are_refused_early_and_small(lab: LabServer) -> None:
    """4 bodies of 4.7 MB, each an object of 400,000 unknown keys, at once to /api/panels,
    then 4 batches of 10,000 states: the main process's peak memory is printed; each body
    is refused with one short error, and the batches are answered."""
    keys = ",".join(f'"k{k}":0' for k in range(400_000))
    body = ('{"q":[0,0,0,0],' + keys + "}").encode()
    pid = lab.pid
    peak_before, rss_before = _status_kb(pid, "VmHWM"), _status_kb(pid, "VmRSS")
    started = time.perf_counter()
    with ThreadPoolExecutor(4) as pool:
        answers = list(
            pool.map(
                lambda k: post_json(lab.port, "/api/panels", None, f"127.0.0.{20 + k}", raw=body),
                range(4),
            )
        )
    took = time.perf_counter() - started
    peak_keys = _status_kb(pid, "VmHWM")
    with ThreadPoolExecutor(4) as pool:
        batches = list(
            pool.map(
                lambda k: post_json(
                    lab.port, "/api/panels/batch", None, f"127.0.0.{30 + k}", raw=_batch_body()
                ),
                range(4),
            )
        )
    peak_batches = _status_kb(pid, "VmHWM")
    time.sleep(3.0)  # the server gives memory back a moment after
    rss_after = _status_kb(pid, "VmRSS")
    print(
        f"\n4 bodies of {len(body) / 1e6:.1f} MB (400,000 unknown keys) at once: {took:.1f} s, "
        f"answers of {[len(d) for _c, _h, d in answers]} bytes"
        f"\n  main process peak RSS: {peak_before / 1024:.0f} MB before, "
        f"{peak_keys / 1024:.0f} MB after the 4 bodies, {peak_batches / 1024:.0f} MB after "
        f"4 batches of 10,000 ({[round(len(d) / 1e6, 1) for _c, _h, d in batches]} MB each)"
        f"\n  RSS {rss_before / 1024:.0f} MB before, {rss_after / 1024:.0f} MB 3 s after"
    )
    for code, _h, data in answers:
        assert code == 422
        detail = json.loads(data)["detail"]
        assert len(detail) == 1 and "at most 64" in detail[0]["msg"], detail
        assert detail[0]["loc"] == ["body"]
    assert [code for code, _h, _d in batches] == [200] * 4


def _reset_peak(pid: int) -> bool:
    """Reset the process's peak RSS (``VmHWM``) to its current RSS (Linux, as its owner)."""
    try:
        with open(f"/proc/{pid}/clear_refs", "w", encoding="ascii") as f:
            f.write("5")
        return True
    except OSError:
        return False


def test_four_largest_batches_at_once_are_streamed_not_held_by_the_main_process(
    lab: LabServer,
) -> None:
    """4 batches of 10,000 states at once (the largest): each answer is whole and right, and
    the main process, which only passes the workers' answers on in chunks, never holds one
    whole: its peak RSS rises by less than one answer's size (printed, with the answers')."""
    body = _batch_body()
    pid = lab.pid
    time.sleep(3.0)  # what earlier tests freed is given back
    rss_before = _status_kb(pid, "VmRSS")
    reset = _reset_peak(pid)
    with ThreadPoolExecutor(4) as pool:
        batches = list(
            pool.map(
                lambda k: post_json(
                    lab.port, "/api/panels/batch", None, f"127.0.0.{40 + k}", raw=body
                ),
                range(4),
            )
        )
    peak = _status_kb(pid, "VmHWM")
    sizes = [len(d) for _c, _h, d in batches]
    print(
        f"\n4 batches of 10,000 states at once ({[round(s / 1e6, 1) for s in sizes]} MB each): "
        f"main process RSS {rss_before / 1024:.0f} MB before, peak {peak / 1024:.0f} MB "
        f"(+{(peak - rss_before) / 1024:.0f} MB)" + ("" if reset else " (peak not reset)")
    )
    assert [code for code, _h, _d in batches] == [200] * 4
    one = json.loads(batches[0][2])
    assert len(one) == 10_000 and all(d == batches[0][2] for _c, _h, d in batches)
    _code, _h, single = post_json(lab.port, "/api/panels", json.loads(body)[7], "127.0.0.44")
    assert one[7] == json.loads(single)  # the batch's item is the single request's answer
    if reset:
        assert (peak - rss_before) * 1024 < min(sizes), "the main process held a whole answer"
