"""Classroom mode: roles checked on the server, wrong keys slowed down, follow-me, isolation."""

from __future__ import annotations

import time
from collections import deque
from dataclasses import dataclass, field

import pytest
from hypothesis import given
from hypothesis import strategies as st

from app.classroom import (
    ADDRESS_FAILURES_PER_MINUTE,
    BROADCAST_HZ,
    LAG_HIGH_S,
    LAG_LOW_S,
    LAG_ROUNDS,
    LIVE_HZ,
    MAX_KEY_LENGTH,
    MAX_SLOWDOWN,
    READOUT_BUDGET,
    STAGE_BUDGET,
    Classroom,
    NotInstructor,
    new_key,
    next_slowdown,
    round_plan,
    sustained_lag,
)


@dataclass
class FakeTab:
    client_id: int
    following: bool = True
    peer: str = ""
    poses: list[tuple[float, ...]] = field(default_factory=list)
    #: (readout, live) of each pose received.
    written: list[tuple[bool, bool]] = field(default_factory=list)
    revealed: list[str] = field(default_factory=list)
    resets: int = 0
    changes: int = 0
    flushes: int = 0
    vanished: bool = False

    def receive_pose(self, q, qd, qdd, readout=True, live=True):
        if self.vanished:
            raise ConnectionError("the browser went away mid-update")
        self.poses.append(tuple(q))
        self.written.append((readout, live))

    def reveal(self, question):
        self.revealed.append(question)

    def flush(self):
        self.flushes += 1

    def reset(self):
        self.resets += 1

    def classroom_changed(self):
        if self.vanished:
            raise ConnectionError("gone")
        self.changes += 1


class Clock:
    def __init__(self):
        self.now = 1000.0

    def __call__(self):
        return self.now


def room_with(n_students: int, key: str = "k3y-for-test"):
    clock = Clock()
    room = Classroom(key, clock=clock)
    teacher = FakeTab(0)
    students = [FakeTab(i + 1) for i in range(n_students)]
    for tab in (teacher, *students):
        room.join(tab)
    return room, clock, teacher, students


def wait_for(predicate, timeout=3.0):
    end = time.monotonic() + timeout
    while time.monotonic() < end:
        if predicate():
            return True
        time.sleep(0.01)
    return False


def test_a_student_cannot_do_instructor_actions():
    room, _, _, students = room_with(3)
    for action in (
        lambda: room.set_follow(students[0], True),
        lambda: room.reveal_all(students[0], "3c"),
        lambda: room.reset_all(students[0]),
    ):
        with pytest.raises(NotInstructor):
            action()
    assert all(s.resets == 0 and s.revealed == [] for s in students)
    assert room.follow is False


def test_the_right_key_makes_an_instructor_who_can_lead():
    room, _, teacher, students = room_with(3)
    assert room.login(teacher, "k3y-for-test") == (True, "instructor", 0)
    assert room.student_count() == 3
    assert room.reveal_all(teacher, "3c") == 3
    assert all(s.revealed == ["3c"] for s in students)
    assert room.reset_all(teacher) == 3
    assert all(s.resets == 1 for s in students)


def test_wrong_keys_are_slowed_down_per_tab():
    room, clock, _, students = room_with(1)
    s = students[0]
    assert room.login(s, "wrong") == (False, "wrong_key", 0)
    result = room.login(s, "k3y-for-test")  # even the right key must wait now
    assert not result.ok and result.kind == "wait" and result.wait_s == 1
    clock.now += 1.01
    assert room.login(s, "wrong")[0] is False
    clock.now += 1.01  # the second failure locks for 2 s
    assert room.login(s, "k3y-for-test")[1] == "wait"
    clock.now += 1.0
    assert room.login(s, "k3y-for-test") == (True, "instructor", 0)


def test_the_lockout_wait_is_rounded_up():
    """0.3 s left reads "wait 1 s", never "wait 0 s"."""
    room, clock, _, students = room_with(1)
    room.login(students[0], "wrong")  # locked for 1 s
    clock.now += 0.7
    assert room.login(students[0], "k3y-for-test") == (False, "wait", 1)
    clock.now += 0.29  # 0.01 s left
    assert room.login(students[0], "k3y-for-test") == (False, "wait", 1)


def test_wrong_keys_from_fresh_tabs_slow_down_that_address_only():
    """A student opening fresh tabs and guessing is slowed down by address (a reconnect
    does not reset it); a student elsewhere and the instructor's link are untouched."""
    room, clock, _, _ = room_with(0)
    for i in range(ADDRESS_FAILURES_PER_MINUTE + 5):
        tab = FakeTab(100 + i, peer="10.0.0.66")
        room.join(tab)
        room.login(tab, "guess")
        clock.now += 0.01
    fresh = FakeTab(999, peer="10.0.0.66")
    room.join(fresh)
    ok, kind, _ = room.login(fresh, "k3y-for-test")
    assert not ok and kind in ("wait", "address_locked")
    other = FakeTab(1000, peer="10.0.0.7")
    room.join(other)
    assert room.login(other, "k3y-for-test") == (True, "instructor", 0)
    teacher = FakeTab(1001, peer="10.0.0.66")  # even from the guessing address
    room.join(teacher)
    assert room.token_ok(room.token)
    room.grant(teacher)
    assert room.is_instructor(teacher)
    clock.now += 61
    assert room.login(fresh, "k3y-for-test")[0] is True


def test_the_link_token_is_long_random_and_checked_exactly():
    room, _, _, _ = room_with(0)
    assert len(room.token) >= 43  # 256 bits, url-safe base64
    assert Classroom("k").token != room.token
    assert not room.token_ok(room.token[:-1])
    assert not room.token_ok(room.token + "x")
    assert not room.token_ok("")
    assert not room.token_ok("x" * 1_000_000)


def test_a_huge_or_non_text_key_is_wrong_and_the_server_survives():
    room, _, _, students = room_with(2)
    assert room.login(students[0], "x" * 1_000_000) == (False, "wrong_key", 0)
    assert room.login(students[1], None) == (False, "wrong_key", 0)
    assert len("x" * (MAX_KEY_LENGTH + 1)) > MAX_KEY_LENGTH
    assert not any(room.is_instructor(s) for s in students)


def test_keys_are_compared_in_constant_time(monkeypatch):
    import hmac

    calls = []
    real = hmac.compare_digest
    monkeypatch.setattr(hmac, "compare_digest", lambda a, b: calls.append((a, b)) or real(a, b))
    room, _, teacher, _ = room_with(0)
    room.login(teacher, "k3y-for-test")
    assert calls == [(b"k3y-for-test", b"k3y-for-test")]


def test_follow_me_sends_the_latest_pose_to_following_students_only():
    room, _, teacher, students = room_with(3)
    room.login(teacher, "k3y-for-test")
    room.set_follow(teacher, True)
    room.set_following(students[2], False)  # this one explores on their own
    for k in range(5):
        room.instructor_moved(teacher, (0.1 * k, 0.2, 0.0, 0.0), (0.0,) * 4, (0.0,) * 4)
    assert wait_for(lambda: students[0].poses and students[0].poses[-1][0] == pytest.approx(0.4))
    assert students[1].poses[-1][0] == pytest.approx(0.4)
    assert students[2].poses == []
    assert teacher.poses == []
    room.set_following(students[2], True)
    room.instructor_moved(teacher, (0.9, 0.2, 0.0, 0.0), (0.0,) * 4, (0.0,) * 4)
    assert wait_for(lambda: students[2].poses and students[2].poses[-1][0] == pytest.approx(0.9))
    room.stop()


def test_a_student_moving_never_reaches_the_others():
    room, _, teacher, students = room_with(2)
    room.login(teacher, "k3y-for-test")
    room.set_follow(teacher, True)
    room.instructor_moved(students[0], (1.0, 0, 0, 0), (0,) * 4, (0,) * 4)
    time.sleep(0.1)
    assert students[1].poses == [] and teacher.poses == []
    room.stop()


def test_a_tab_that_vanishes_mid_update_does_not_stop_the_class():
    room, _, teacher, students = room_with(3)
    room.login(teacher, "k3y-for-test")
    room.set_follow(teacher, True)
    students[0].vanished = True
    room.instructor_moved(teacher, (0.5, 0, 0, 0), (0,) * 4, (0,) * 4)
    assert wait_for(lambda: students[1].poses and students[2].poses)
    room.leave(students[0].client_id)
    assert room.student_count() == 2
    room.stop()


def test_connect_disconnect_cycles_leave_nothing_behind():
    room, _, teacher, _ = room_with(0)
    room.login(teacher, "k3y-for-test")
    for i in range(200):
        tab = FakeTab(10_000 + i)
        room.join(tab)
        room.login(tab, "wrong")
        room.leave(tab.client_id)
    assert set(room.members) == {0}
    assert room.instructors == {0}
    assert room.keys.tabs_counted() <= {0}


def test_generated_keys_are_readable_and_random():
    keys = {new_key() for _ in range(50)}
    assert len(keys) == 50
    assert all(len(k) == 8 and not set(k) & set("0O1lI") for k in keys)


def test_follow_me_ends_when_the_last_instructor_leaves():
    room, _, teacher, students = room_with(2)
    room.login(teacher, "k3y-for-test")
    room.set_follow(teacher, True)
    room.leave(teacher.client_id)
    assert room.follow is False and room.instructors == set()
    room.instructor_moved(teacher, (1.0, 0, 0, 0), (0,) * 4, (0,) * 4)
    time.sleep(0.1)
    assert all(s.poses == [] for s in students)


def test_followers_panels_are_flushed_when_the_instructor_pauses():
    room, _, teacher, students = room_with(2)
    room.login(teacher, "k3y-for-test")
    room.set_follow(teacher, True)
    room.instructor_moved(teacher, (0.3, 0, 0, 0), (0,) * 4, (0,) * 4)
    assert wait_for(lambda: all(s.flushes >= 1 for s in students), timeout=3.0)
    assert all(s.poses[-1][0] == pytest.approx(0.3) for s in students)
    room.stop()


def test_a_student_who_rejoins_is_put_where_the_instructor_is_at_once():
    room, _, teacher, students = room_with(1)
    room.login(teacher, "k3y-for-test")
    room.set_follow(teacher, True)
    room.set_following(students[0], False)
    room.instructor_moved(teacher, (0.7, 0.1, 0.0, 0.0), (0.0,) * 4, (0.0,) * 4)
    time.sleep(0.1)
    assert students[0].poses == []
    room.set_following(students[0], True)
    assert students[0].poses[-1][0] == pytest.approx(0.7)
    room.stop()


# ---- a large class: the round plan ---------------------------------------------------------------
@given(
    st.integers(min_value=1, max_value=2000),
    st.data(),
    st.floats(min_value=1.0, max_value=MAX_SLOWDOWN),
)
def test_the_round_plan_keeps_to_the_budgets(tabs, data, slowdown):
    followers = data.draw(st.integers(min_value=0, max_value=tabs))
    plan = round_plan(tabs, followers, slowdown)
    stage_budget, readout_budget = STAGE_BUDGET / slowdown, READOUT_BUDGET / slowdown
    assert plan.period >= 1.0 / BROADCAST_HZ - 1e-12
    assert tabs / plan.period <= stage_budget + 1e-6 or plan.period == 1.0 / BROADCAST_HZ
    readouts_per_s = followers / (plan.period * plan.readout_every)
    if followers / plan.period > readout_budget:  # over budget at one readout a round
        assert readouts_per_s <= readout_budget + 1e-6
    assert 1.0 / (plan.period * plan.live_every) <= LIVE_HZ + 1e-9
    # Not slower than needed: one round fewer between readouts would break the budget.
    if plan.readout_every > 1:
        assert followers / (plan.period * (plan.readout_every - 1)) > readout_budget


def test_a_small_class_gets_every_pose_and_a_lecture_hall_fewer():
    small = round_plan(21, 20)
    assert small.period == pytest.approx(1.0 / BROADCAST_HZ) and small.readout_every == 1
    hall = round_plan(201, 200)
    assert 1.0 / hall.period == pytest.approx(STAGE_BUDGET / 201)  # the arm: 12 poses a second
    assert hall.readout_every == 2
    slowed = round_plan(201, 200, 2.0)
    assert slowed.period == pytest.approx(2 * hall.period)


@given(st.floats(min_value=1.0, max_value=MAX_SLOWDOWN), st.floats(min_value=0.0, max_value=5.0))
def test_the_plan_slows_down_when_the_loop_lags_and_recovers_when_it_keeps_up(slowdown, lag):
    after = next_slowdown(slowdown, lag)
    assert 1.0 <= after <= MAX_SLOWDOWN
    if lag > LAG_HIGH_S:
        assert after >= slowdown and (after > slowdown or slowdown == MAX_SLOWDOWN)
    elif lag < LAG_LOW_S:
        assert after <= slowdown and (after < slowdown or slowdown == 1.0)
    else:
        assert after == slowdown


def test_a_lagging_loop_slows_the_class_and_a_free_one_brings_it_back():
    slowdown = 1.0
    for _ in range(50):  # the loop 200 ms late, round after round
        slowdown = next_slowdown(slowdown, 0.2)
    assert slowdown == MAX_SLOWDOWN
    for _ in range(200):  # then keeping up
        slowdown = next_slowdown(slowdown, 0.001)
    assert slowdown == 1.0


@given(st.lists(st.floats(min_value=0.0, max_value=5.0), min_size=1, max_size=10))
def test_the_plan_follows_the_least_lag_of_the_last_rounds(lags):
    assert sustained_lag(lags) == min(lags[-LAG_ROUNDS:])
    assert sustained_lag(deque(lags, maxlen=LAG_ROUNDS)) == min(lags[-LAG_ROUNDS:])


class ScriptedStage:
    """The shared arm's stand-in: the event loop's lag after each round, as scripted; it
    notes the plan's slowdown as each round begins (the last round's has been set)."""

    def __init__(self, room, lags):
        self.room, self.lags = room, iter(lags)
        self.slowdowns = []

    def show(self, q, qd, qdd):
        self.slowdowns.append(self.room.slowdown)

    def lag(self):
        return next(self.lags, 0.001)


def _slowdowns_after(lags):
    """Run one round per lag of ``lags`` and return the room's slowdown after each."""
    room, _, teacher, _ = room_with(3)
    stage = room.stage = ScriptedStage(room, lags)  # type: ignore[assignment]
    room.login(teacher, "k3y-for-test")
    room.set_follow(teacher, True)
    for k in range(len(lags) + 1):  # one more round, to note the last lag's slowdown
        room.instructor_moved(teacher, (0.01 * k, 0, 0, 0), (0,) * 4, (0,) * 4)
        assert wait_for(lambda n=k + 1: len(stage.slowdowns) == n)
    room.stop()
    return stage.slowdowns[1:]


def test_one_late_round_does_not_slow_the_class_but_a_loop_that_stays_behind_does():
    # A garbage collection holding the GIL for 450 ms, once: the class keeps its pace.
    assert _slowdowns_after([0.001, 0.001, 0.45, 0.001, 0.001]) == [1.0] * 5
    # Behind round after round (every round so far): slower after each.
    behind = _slowdowns_after([0.2] * 5)
    assert 1.0 < behind[0] < behind[1] < behind[2] < behind[3] < behind[4] <= MAX_SLOWDOWN
    # Behind three rounds running: slowed, and only starting to recover a round later.
    assert _slowdowns_after([0.001, 0.2, 0.2, 0.2, 0.001])[-1] > 1.0


def test_in_a_large_class_followers_are_written_in_turn_and_all_after_a_pause():
    room, _, teacher, students = room_with(200)
    room.login(teacher, "k3y-for-test")
    room.set_follow(teacher, True)
    plan = round_plan(201, 200)
    # A first move after a pause: everyone's readout at once.
    room.instructor_moved(teacher, (0.1, 0, 0, 0), (0,) * 4, (0,) * 4)
    assert wait_for(lambda: all(len(s.written) >= 1 for s in students))
    assert all(s.written[0] == (True, True) for s in students)
    # A stream: each round writes about 1/readout_every of the followers' readouts.
    for k in range(12):
        room.instructor_moved(teacher, (0.2 + 0.01 * k, 0, 0, 0), (0,) * 4, (0,) * 4)
        time.sleep(plan.period / 2)
    assert wait_for(lambda: all(s.flushes >= 1 for s in students), timeout=5.0)
    rounds = min(len(s.written) for s in students)
    assert rounds >= 3
    for r in range(1, rounds):
        shown = sum(1 for s in students if s.written[r][0])
        assert abs(shown - 200 / plan.readout_every) <= 1, (r, shown)
    room.stop()


# ---- the broadcast runs on the classroom's clock -----------------------------------------------
class SlowTab(FakeTab):
    """A follower whose pose takes ``cost`` seconds of the fake clock to write."""

    def __init__(self, client_id, clock, cost):
        super().__init__(client_id)
        self.clock, self.cost = clock, cost

    def receive_pose(self, q, qd, qdd, readout=True, live=True):
        self.clock.now += self.cost
        super().receive_pose(q, qd, qdd, readout, live)


def test_the_broadcast_is_timed_by_the_injected_clock_and_sleep():
    """Rounds are paced and pauses detected on the classroom's clock, never the wall clock:
    a fake clock that moves only when a tab is written or the loop sleeps drives it all."""
    clock = Clock()
    sleeps: list[float] = []

    def fake_sleep(seconds):
        sleeps.append(seconds)
        clock.now += seconds

    room = Classroom("k3y-for-test", clock=clock, sleep=fake_sleep)
    teacher = FakeTab(0)
    students = [SlowTab(1, clock, 0.004), SlowTab(2, clock, 0.006)]
    for tab in (teacher, *students):
        room.join(tab)
    room.login(teacher, "k3y-for-test")
    room.set_follow(teacher, True)
    plan = round_plan(3, 2)

    def move_and_wait(x, rounds):
        room.instructor_moved(teacher, (x, 0.0, 0.0, 0.0), (0.0,) * 4, (0.0,) * 4)
        assert wait_for(lambda: len(sleeps) == rounds)

    move_and_wait(0.1, 1)
    move_and_wait(0.2, 2)  # at once, on the fake clock: not a pause
    clock.now += 10.0  # a pause of 10 s on the fake clock only
    move_and_wait(0.3, 3)
    room.stop()
    # Each round sleeps what is left of its period after the 10 ms its tabs took.
    assert sleeps == [pytest.approx(plan.period - 0.010)] * 3
    # The first round and the one after the pause write everyone's live matrices; the one
    # in between writes them only on a follower's turn (every live_every rounds).
    assert plan.live_every > 2
    for s in students:
        assert [w[1] for w in s.written] == [True, False, True]
        assert [p[0] for p in s.poses] == pytest.approx([0.1, 0.2, 0.3])
