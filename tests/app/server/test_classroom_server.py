"""Classroom mode against the real server: ``scara-lab --classroom`` and raw websocket tabs.

Every tab is a :class:`tests.support.classroom_client.GuiClient`, which speaks viser's protocol as
the browser does (see that module). The server is the installed ``scara-lab`` command in a
subprocess, started once for the module; each test opens its own tabs and closes them.

Checked here, through what the tabs receive (no hook in the app):

* a student's instructor actions are refused on the server, even when the student sends
  GUI updates for the hidden instructor widgets of its own tab, or for the uuids of the
  instructor's tab: the other tabs receive nothing (no pose, no reset);
* follow-me delivers the instructor's pose (readout and sliders) to every student;
* a student who leaves (button, or by moving a slider) stops receiving, and can rejoin;
* connect/disconnect cycles leave the instructor's "N students connected" where it was;
* tabs vanishing (TCP reset, no close frame) in the middle of updates leave the server up
  (``/api/health`` 200) and the other tabs served.
"""

from __future__ import annotations

import asyncio
import contextlib
import time
from collections.abc import Awaitable, Callable, Iterator
from typing import Any

import pytest

from tests.support.classroom_client import (
    FOLLOW_LABELS,
    FORBIDDEN_TITLES,
    LEAVE_LABELS,
    LOGOUT_LABELS,
    REJOIN_LABELS,
    RESET_ALL_LABELS,
    REVEAL_LABELS,
    GuiClient,
    LabServer,
    click_any,
    open_tab,
    run_in_thread,
    running_server,
    set_follow,
)

KEY = "ci-classroom-key-7f3k"
THETA1 = "θ1 (°)"
THETA2 = "θ2 (°)"
N_STUDENTS = 5
WAIT = 20.0  # seconds for one expected update: two shared cores, other workers
QUIET = 1.0  # seconds during which an update that must not come does not come


@pytest.fixture(scope="module")
def lab() -> Iterator[LabServer]:
    with running_server(KEY) as server:
        yield server


def run(lab: LabServer, scenario: Callable[[LabServer], Awaitable[None]]) -> None:
    run_in_thread(lambda: scenario(lab), 50.0, name="classroom-scenario")


async def students(lab: LabServer, n: int, prefix: str = "student") -> list[GuiClient]:
    return list(await asyncio.gather(*(open_tab(lab.ws, f"{prefix}{i}") for i in range(n))))


async def instructor(lab: LabServer, follow: bool) -> GuiClient:
    """The instructor's tab, opened through the private link (its cookie)."""
    tab = await open_tab(lab.ws, "instructor", headers={"Cookie": lab.instructor_cookie()})
    assert await tab.wait_until(lambda: tab.role() == "instructor", WAIT), tab.status_text()
    if follow:
        await set_follow(tab, True)
    return tab


async def close_all(tabs: list[GuiClient], teacher: GuiClient | None = None) -> None:
    if teacher is not None and not teacher.closed:
        with contextlib.suppress(Exception):
            await set_follow(teacher, False)
            await click_any(teacher, LOGOUT_LABELS)
            await teacher.wait_until(lambda: teacher.role() != "instructor", 5.0)
    await asyncio.gather(*(t.close() for t in [*tabs, *([teacher] if teacher else [])]))


async def all_until(tabs: list[GuiClient], predicate: Callable[[GuiClient], bool]) -> bool:
    results = await asyncio.gather(*(t.wait_until(lambda t=t: predicate(t), WAIT) for t in tabs))
    return all(results)


def slider_value(tab: GuiClient, label: str) -> Any:
    return tab.gui[tab.find(label, "GuiSliderMessage")]["value"]


def moves_something(tab: GuiClient, message: dict[str, Any]) -> bool:
    """A message that would change a tab's pose or rebuild its GUI."""
    kind = message.get("type")
    if kind == "GuiRemoveMessage" or (kind or "").endswith("SliderMessage"):
        return True
    if kind == "GuiUpdateMessage":
        element = tab.gui.get(message["uuid"], {})
        return element.get("type") == "GuiSliderMessage" and "value" in message["updates"]
    return False


async def quiet(tabs: list[GuiClient], seconds: float = 0.5, limit: float = WAIT) -> None:
    """Until none of the tabs has received anything for ``seconds``."""
    deadline = time.monotonic() + limit
    while time.monotonic() < deadline:
        frames = [t.frames_in for t in tabs]
        await asyncio.sleep(seconds)
        if frames == [t.frames_in for t in tabs]:
            return


def forbidden(tab: GuiClient) -> list[dict[str, Any]]:
    return [n for n in tab.notifications if n.get("title") in FORBIDDEN_TITLES]


async def stable_count(teacher: GuiClient, expected: int | None = None) -> int | None:
    """The instructor's student count once it stops changing (or reaches ``expected``)."""
    if expected is not None:
        await teacher.wait_until(lambda: teacher.student_count() == expected, WAIT)
        return teacher.student_count()
    last, since = teacher.student_count(), time.monotonic()
    while time.monotonic() - since < QUIET:
        await asyncio.sleep(0.1)
        if teacher.student_count() != last:
            last, since = teacher.student_count(), time.monotonic()
    return last


# ---- roles ----------------------------------------------------------------------------------
def test_student_cannot_act_as_instructor(lab: LabServer) -> None:
    async def scenario(lab: LabServer) -> None:
        teacher = await instructor(lab, follow=False)
        tabs = await students(lab, N_STUDENTS)
        intruder, others = tabs[0], tabs[1:]
        try:
            assert all(t.role() == "student" for t in tabs)
            await quiet(tabs)  # the tail of the initial GUIs has arrived
            before = {t.name: (set(t.gui), t.theta1()) for t in others}
            seen: dict[str, list[dict[str, Any]]] = {t.name: [] for t in others}
            for t in others:
                t.on_frame = lambda _at, messages, t=t: seen[t.name].extend(messages)
            teacher_theta1 = teacher.theta1()
            # The hidden instructor widgets of the intruder's own tab...
            await intruder.set_value(intruder.find_any(FOLLOW_LABELS, "GuiCheckboxMessage"), True)
            await click_any(intruder, REVEAL_LABELS)
            await click_any(intruder, RESET_ALL_LABELS)
            # ...and the instructor tab's own widgets, by their uuids, from the intruder's socket.
            await intruder.set_value(teacher.find_any(FOLLOW_LABELS, "GuiCheckboxMessage"), True)
            await intruder.set_value(teacher.find(THETA1, "GuiSliderMessage"), 55.0)
            await intruder.click(teacher.find_any(RESET_ALL_LABELS, "GuiButtonMessage"))
            # Then it moves its own arm: that must stay in its tab.
            await intruder.move(THETA1, 40.0)

            assert await intruder.wait_until(lambda: intruder.theta1() == 40.0, WAIT)
            assert await intruder.wait_until(lambda: len(forbidden(intruder)) >= 3, WAIT), (
                intruder.notifications
            )
            assert intruder.role() == "student"
            await asyncio.sleep(QUIET)
            for t in others:
                uuids, theta1 = before[t.name]
                assert t.role() == "student", (t.name, t.status_text())
                assert t.theta1() == theta1 == 0.0, t.name  # no pose
                assert set(t.gui) == uuids, t.name  # no reset (a reset rebuilds the GUI)
                moved = [m for m in seen[t.name] if moves_something(t, m)]
                assert not moved, f"{t.name} received {moved}"
            assert teacher.role() == "instructor"
            assert teacher.theta1() == teacher_theta1  # the intruder did not move the teacher

            # A wrong key is refused, and says so.
            key_uuid = intruder.find_any(("Clé de l'enseignant", "Instructor passcode"))
            await intruder.set_value(key_uuid, "not-the-key")
            await click_any(intruder, ("Connexion enseignant", "Instructor login"))
            refused = ("Clé refusée", "Key refused")
            assert await intruder.wait_until(
                lambda: any(n.get("title") in refused for n in intruder.notifications), WAIT
            )
            assert intruder.role() == "student"
        finally:
            await close_all(tabs, teacher)

    run(lab, scenario)


# ---- follow-me --------------------------------------------------------------------------------
def test_follow_me_delivers_the_instructors_pose(lab: LabServer) -> None:
    async def scenario(lab: LabServer) -> None:
        teacher = await instructor(lab, follow=True)
        tabs = await students(lab, N_STUDENTS)
        try:
            assert await all_until(tabs, lambda t: t.role() == "following")
            delays: list[float] = []
            for value in (-20.0, 35.5, 71.0):
                sent = time.perf_counter()
                await teacher.move(THETA1, value)
                assert await all_until(tabs, lambda t, v=value: t.theta1() == v), [
                    (t.name, t.theta1()) for t in tabs
                ]
                delays.append(time.perf_counter() - sent)
                # The sliders follow too, not only the readout.
                assert all(slider_value(t, THETA1) == value for t in tabs)
            print(f"follow-me, slowest student per move: {[f'{d * 1000:.0f} ms' for d in delays]}")

            # Follow-me off: the students are on their own, and receive nothing.
            await set_follow(teacher, False)
            assert await all_until(tabs, lambda t: t.role() == "student")
            await teacher.move(THETA1, -44.0)
            assert await teacher.wait_until(lambda: teacher.theta1() == -44.0, WAIT)
            await asyncio.sleep(QUIET)
            assert all(t.theta1() == 71.0 for t in tabs), [(t.name, t.theta1()) for t in tabs]
        finally:
            await close_all(tabs, teacher)

    run(lab, scenario)


def test_a_student_who_leaves_stops_receiving_and_can_rejoin(lab: LabServer) -> None:
    async def scenario(lab: LabServer) -> None:
        teacher = await instructor(lab, follow=True)
        tabs = await students(lab, N_STUDENTS)
        leaver, mover, rest = tabs[0], tabs[1], tabs[2:]
        try:
            assert await all_until(tabs, lambda t: t.role() == "following")
            await teacher.move(THETA1, 10.0)
            assert await all_until(tabs, lambda t: t.theta1() == 10.0)

            # One leaves with the button, one by moving a slider of its own.
            await click_any(leaver, LEAVE_LABELS)
            await mover.move(THETA2, 30.0)
            assert await all_until([leaver, mover], lambda t: t.role() == "student")
            assert leaver.gui[leaver.find_any(REJOIN_LABELS)]["visible"] is True

            await teacher.move(THETA1, 20.0)
            assert await all_until(rest, lambda t: t.theta1() == 20.0)
            await asyncio.sleep(QUIET)
            assert leaver.theta1() == 10.0 and mover.theta1() == 10.0
            assert slider_value(mover, THETA2) == 30.0  # its own pose, kept

            # The leaver rejoins and receives the next move; the mover still does not.
            await click_any(leaver, REJOIN_LABELS)
            assert await leaver.wait_until(lambda: leaver.role() == "following", WAIT)
            await teacher.move(THETA1, 30.0)
            assert await all_until([leaver, *rest], lambda t: t.theta1() == 30.0)
            await asyncio.sleep(QUIET)
            assert mover.theta1() == 10.0
        finally:
            await close_all(tabs, teacher)

    run(lab, scenario)


# ---- connections --------------------------------------------------------------------------------
def test_connect_disconnect_cycles_leave_no_student_behind(lab: LabServer) -> None:
    async def scenario(lab: LabServer) -> None:
        teacher = await instructor(lab, follow=True)
        tabs = await students(lab, 2)
        try:
            baseline = await stable_count(teacher)
            assert baseline is not None and baseline >= 2
            for i in range(30):
                tab = await open_tab(lab.ws, f"cycle{i}")  # the whole GUI arrived
                # ...and the tab has joined the class (a tab that goes before that is the
                # next test's case).
                assert await stable_count(teacher, baseline + 1) == baseline + 1
                if i % 2:
                    tab.abort()  # vanished: no close frame
                await tab.close()
            assert await stable_count(teacher, baseline) == baseline, teacher.status_text()
            # The class still works after the churn.
            await teacher.move(THETA1, -12.5)
            assert await all_until(tabs, lambda t: t.theta1() == -12.5)
        finally:
            await close_all(tabs, teacher)

    run(lab, scenario)


def test_tabs_vanishing_mid_update_leave_the_server_up(lab: LabServer) -> None:
    async def scenario(lab: LabServer) -> None:
        teacher = await instructor(lab, follow=True)
        stayers = await students(lab, 4, "stayer")
        vanishers = await students(lab, 4, "vanisher")
        try:
            assert await all_until([*stayers, *vanishers], lambda t: t.role() == "following")
            before = await stable_count(teacher)
            assert before is not None
            # The instructor drags θ1 at 30 Hz; the vanishers drop one after another while the
            # server is sending them poses (one of them right after moving a slider of its own).
            value = -60.0
            for step in range(45):
                value = -60.0 + step
                await teacher.move(THETA1, value)
                if step in (5, 15, 25):
                    vanishers[step // 10].abort()
                if step == 35:
                    await vanishers[3].move(THETA2, 12.0)
                    vanishers[3].abort()
                await asyncio.sleep(1 / 30)
            assert lab.alive()
            assert lab.health() == 200
            assert await all_until(stayers, lambda t, v=value: t.theta1() == v), [
                (t.name, t.theta1()) for t in stayers
            ]
            assert await stable_count(teacher, before - 4) == before - 4, teacher.status_text()
            await teacher.move(THETA1, 5.0)
            assert await all_until(stayers, lambda t: t.theta1() == 5.0)
            assert lab.health() == 200
        finally:
            await close_all([*stayers, *vanishers], teacher)

    run(lab, scenario)


def test_tabs_closed_while_loading_leave_no_student_behind(lab: LabServer) -> None:
    async def scenario(lab: LabServer) -> None:
        teacher = await instructor(lab, follow=False)
        try:
            baseline = await stable_count(teacher)
            for i in range(15):
                # A reload or a flaky network: the tab goes before its GUI has arrived.
                tab = await GuiClient(lab.ws, f"early{i}").connect()
                await tab.close()
            await asyncio.sleep(2.0)
            count = await stable_count(teacher)
            assert count == baseline, f"{count} students counted, {baseline} before the cycles"
        finally:
            await close_all([], teacher)

    run(lab, scenario)
