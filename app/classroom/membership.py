"""Who is in a class, who leads it, who follows, and the follow-me broadcast.

Instructor actions (follow me, reveal an answer for everyone, reset everyone) are
methods of :class:`Classroom` that check, on the server, that the calling session is
an instructor; hiding the buttons in students' pages is only cosmetic. "Follow me"
sends the instructor's pose to every following student from one background thread,
at most :data:`~app.classroom.plan.BROADCAST_HZ` times a second, the latest pose
always winning; a student can leave and rejoin.
"""

from __future__ import annotations

import contextlib
import threading
import time
from collections import deque
from collections.abc import Callable, Iterator
from dataclasses import dataclass, field
from typing import Protocol

from app.classroom.access import KeyGuard, Login, NotInstructor, new_token, token_matches
from app.classroom.plan import (
    FLUSH_AFTER_S,
    LAG_ROUNDS,
    YIELD_PER_ROUND_S,
    RoundPlan,
    next_slowdown,
    round_plan,
    sustained_lag,
)
from app.threads import start_daemon
from app.values.state import Joints

__all__ = ["Classroom", "Member", "Stage"]


class Member(Protocol):
    """What the classroom needs of a session (a browser tab)."""

    client_id: int
    following: bool
    #: The client's address as the relay saw it ("" when unknown).
    peer: str

    def receive_pose(
        self, q: Joints, qd: Joints, qdd: Joints, readout: bool = True, live: bool = True
    ) -> None:
        """The instructor's pose; ``readout``/``live``: also write the sliders and
        readout / the live matrices now (else keep the pose, for :meth:`flush`)."""

    def reveal(self, question: str) -> None: ...

    def flush(self) -> None:
        """Write what the last poses left behind (the instructor paused)."""

    def reset(self) -> None: ...

    def classroom_changed(self) -> None: ...


class Stage(Protocol):
    """Where the followers see the instructor's arm (drawn once for the whole class)."""

    def show(self, q: tuple[float, ...], qd: tuple[float, ...], qdd: tuple[float, ...]) -> None: ...

    def lag(self) -> float:
        """How late (s) the GUI's event loop, which sends every tab's messages, runs a
        callback now."""
        ...


@dataclass
class Classroom:
    """The shared state of a class: members, instructors, the key, follow-me.

    Parameters
    ----------
    key : str
        The instructor's key, typed in the app.
    token : str
        The private instructor link's secret.
    clock : callable
        Seconds, monotonic: the lockouts and the broadcast's rounds are timed by it.
    sleep : callable
        Waits that many seconds between the broadcast's rounds (a test passes a fake
        one that moves its fake ``clock``).
    """

    key: str
    token: str = field(default_factory=new_token)
    clock: Callable[[], float] = time.monotonic
    sleep: Callable[[float], None] = time.sleep
    members: dict[int, Member] = field(default_factory=dict)
    instructors: set[int] = field(default_factory=set)
    follow: bool = False
    keys: KeyGuard = field(init=False)
    _lock: threading.RLock = field(default_factory=threading.RLock)
    _pending: tuple[int, tuple[float, ...], tuple[float, ...], tuple[float, ...]] | None = None
    _last_pose: tuple[tuple[float, ...], tuple[float, ...], tuple[float, ...]] | None = None
    _wake: threading.Condition = field(default_factory=threading.Condition)
    _thread: threading.Thread | None = None
    _stopped: bool = False
    broadcasts: int = 0
    #: The plan's slowdown after the last round (1: the budget; see :func:`next_slowdown`).
    slowdown: float = 1.0
    #: Students' own moves being refreshed now (see :meth:`exploring`).
    _exploring: int = 0
    _calm: threading.Condition = field(default_factory=threading.Condition)
    #: The shared arm the followers see (None: each follower's own arm is moved).
    stage: Stage | None = None

    def __post_init__(self) -> None:
        self.keys = KeyGuard(self.key)

    # ---- membership ------------------------------------------------------------------------
    def join(self, member: Member) -> None:
        """Add ``member``'s tab to the class (every tab is told)."""
        with self._lock:
            self.members[member.client_id] = member
        self._notify_all()

    def leave(self, client_id: int) -> None:
        """Remove tab ``client_id``; follow-me ends when the last instructor leaves."""
        with self._lock:
            self.members.pop(client_id, None)
            was_instructor = client_id in self.instructors
            self.instructors.discard(client_id)
            self.keys.forget(client_id)
            if was_instructor and not self.instructors:
                self.follow = False  # nobody left to follow
        self._notify_all()

    def student_count(self) -> int:
        """Return how many tabs of the class are not an instructor's."""
        with self._lock:
            return sum(1 for cid in self.members if cid not in self.instructors)

    def is_instructor(self, member: Member) -> bool:
        """Tell whether ``member`` leads the class."""
        with self._lock:
            return member.client_id in self.instructors

    # ---- the key -----------------------------------------------------------------------------
    def token_ok(self, token: str) -> bool:
        """Is ``token`` the private link's secret? (constant time)"""
        return token_matches(self.token, token)

    def grant(self, member: Member) -> None:
        """Make ``member`` an instructor: its connection carried the private link's token
        (checked by the relay with :meth:`token_ok`)."""
        with self._lock:
            self.instructors.add(member.client_id)
        self._notify_all()

    def login(self, member: Member, key: object) -> Login:
        """Try ``key`` typed in ``member``'s tab (see :meth:`KeyGuard.try_key`).

        Wrong keys slow down this tab and its client address, nobody else.
        """
        now = self.clock()
        with self._lock:
            result = self.keys.try_key(member.client_id, member.peer, key, now)
            if result.ok:
                self.instructors.add(member.client_id)
        if result.kind in ("instructor", "wrong_key"):
            self._notify_all()
        return result

    def logout(self, member: Member) -> None:
        """``member`` is a student again; follow-me ends with the last instructor."""
        with self._lock:
            self.instructors.discard(member.client_id)
            if not self.instructors:
                self.follow = False
        self._notify_all()

    def _require(self, member: Member) -> None:
        if not self.is_instructor(member):
            raise NotInstructor("only the instructor can do that")

    # ---- instructor actions -----------------------------------------------------------------
    def set_follow(self, member: Member, on: bool) -> None:
        """Turn follow-me ``on`` or off (an instructor only); on, every student follows."""
        self._require(member)
        with self._lock:
            self.follow = on
            if on:
                for cid, m in self.members.items():
                    if cid not in self.instructors:
                        m.following = True
        self._notify_all()

    def instructor_moved(
        self, member: Member, q: tuple[float, ...], qd: tuple[float, ...], qdd: tuple[float, ...]
    ) -> None:
        """The instructor's pose changed: queue it for the followers (latest wins)."""
        if not self.follow or not self.is_instructor(member):
            return
        with self._wake:
            self._pending = (member.client_id, q, qd, qdd)
            self._last_pose = (q, qd, qdd)
            self._wake.notify()
        self._ensure_thread()

    def reveal_all(self, member: Member, question: str) -> int:
        """Reveal ``question``'s answer in every other tab (an instructor only); return how many."""
        self._require(member)
        targets = self._others(member)
        for m in targets:
            m.reveal(question)
        return len(targets)

    def reset_all(self, member: Member) -> int:
        """Reset every other tab (an instructor only); return how many."""
        self._require(member)
        targets = self._others(member)
        for m in targets:
            m.reset()
        return len(targets)

    # ---- student actions ---------------------------------------------------------------------
    def set_following(self, member: Member, on: bool) -> None:
        """A student leaves ("explore on my own") or rejoins the instructor, who is then
        where the instructor last was at once."""
        member.following = on
        member.classroom_changed()
        last = self._last_pose
        if on and self.follow and last is not None and not self.is_instructor(member):
            member.receive_pose(*last)

    @contextlib.contextmanager
    def exploring(self) -> Iterator[None]:
        """A tab refreshes its student's own move: meanwhile the follow-me broadcast waits
        (at most :data:`YIELD_PER_ROUND_S` a round), so that a student dragging a slider
        sees it soon even while the instructor leads a hall (one process, one core)."""
        with self._calm:
            self._exploring += 1
        try:
            yield
        finally:
            with self._calm:
                self._exploring -= 1
                if self._exploring == 0:
                    self._calm.notify_all()

    def _yield_to_explorers(self, until: float) -> None:
        """Wait while students' own moves are refreshed, until ``until`` at most."""
        with self._calm:
            left = until - self.clock()
            if self._exploring and left > 0:
                self._calm.wait_for(lambda: self._exploring == 0, left)

    # ---- internals ---------------------------------------------------------------------------
    def _others(self, member: Member) -> list[Member]:
        with self._lock:
            return [m for cid, m in self.members.items() if cid != member.client_id]

    def _followers(self, source: int) -> list[Member]:
        with self._lock:
            return [
                m
                for cid, m in self.members.items()
                if cid != source and cid not in self.instructors and m.following
            ]

    def _notify_all(self) -> None:
        with self._lock:
            members = list(self.members.values())
        for m in members:
            try:
                m.classroom_changed()
            except Exception:  # a tab that vanished mid-update must not stop the others
                continue

    def _ensure_thread(self) -> None:
        with self._lock:
            if self._thread is None or not self._thread.is_alive():
                self._thread = start_daemon(self._broadcast_loop, "scara-lab-follow-me")

    def _broadcast_loop(self) -> None:
        last_source: int | None = None
        rounds = 0
        last_round = 0.0
        slowdown = 1.0
        lags: deque[float] = deque(maxlen=LAG_ROUNDS)
        while not self._stopped:
            with self._wake:
                if self._pending is None:
                    self._wake.wait(timeout=FLUSH_AFTER_S)
                if self._stopped:
                    return
                pending, self._pending = self._pending, None
            if pending is None:
                # The instructor paused: bring every follower's panels up to date.
                if last_source is not None:
                    self._flush_followers(last_source)
                    last_source = None
                continue
            source, q, qd, qdd = pending
            last_source = source
            started = self.clock()
            followers = self._followers(source)
            tabs = len(self.members)
            plan = round_plan(tabs, len(followers), slowdown)
            # After a pause (a pose typed, a first move) every follower is written at once.
            everyone = started - last_round > 2.0 * plan.period
            if self.stage is not None:
                try:
                    self.stage.show(q, qd, qdd)
                except Exception:  # the scene must not stop the class
                    pass
            self._send_round(followers, (q, qd, qdd), plan, rounds, everyone, started)
            # The loop then waits: it keeps no reference to a tab (a closed one is freed).
            del followers
            self.broadcasts += 1
            rounds += 1
            if self.stage is not None:
                try:
                    lags.append(self.stage.lag())
                    slowdown = next_slowdown(slowdown, sustained_lag(lags))
                except Exception:  # no loop to ask (stopping): keep the plan
                    pass
            self.slowdown = slowdown
            last_round = self.clock()
            self.sleep(max(0.0, plan.period - (self.clock() - started)))

    def _send_round(
        self,
        followers: list[Member],
        pose: tuple[tuple[float, ...], tuple[float, ...], tuple[float, ...]],
        plan: RoundPlan,
        rounds: int,
        everyone: bool,
        started: float,
    ) -> None:
        """One round of the broadcast: the pose to each follower, its readout and live
        matrices on its turn (every follower's when ``everyone``)."""
        yield_until = started + YIELD_PER_ROUND_S
        for i, m in enumerate(followers):
            self._yield_to_explorers(yield_until)
            try:
                m.receive_pose(
                    *pose,
                    readout=everyone or (i + rounds) % plan.readout_every == 0,
                    live=everyone or (i + rounds) % plan.live_every == 0,
                )
            except Exception:  # a vanished tab: skip it, keep serving the class
                continue

    def _flush_followers(self, source: int) -> None:
        """The instructor paused: bring every follower's panels up to date."""
        for m in self._followers(source):
            try:
                m.flush()
            except Exception:  # a vanished tab
                continue

    def stop(self) -> None:
        """Stop the follow-me broadcast (the server stops)."""
        with self._wake:
            self._stopped = True
            self._wake.notify_all()
