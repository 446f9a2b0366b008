"""Classroom mode: one server for a whole class, led by an instructor who holds a key.

The instructor opens the private link printed at start (it carries a long random
token, so there is nothing to guess, and no student action can lock it out), or
types the key in the app. The key is compared in constant time; repeated wrong
keys slow down the tab *and the client address* that typed them, never anyone
else, and never the link.
Instructor actions — follow me, reveal an answer for everyone, reset everyone —
are methods of :class:`Classroom` that check, on the server, that the calling
session is an instructor; hiding the buttons in students' pages is only
cosmetic. "Follow me" sends the instructor's pose to every following student
from one background thread, at most :data:`BROADCAST_HZ` times a second, the
latest pose always winning; a student can leave and rejoin.
"""

from __future__ import annotations

import contextlib
import hmac
import math
import secrets
import threading
import time
from collections.abc import Callable, Iterator
from dataclasses import dataclass, field
from typing import NamedTuple, Protocol

from app.values.state import Joints

BROADCAST_HZ = 30.0
#: The class's budget, in tab updates per second, before any slowing down (see
#: :func:`round_plan`). The shared arm goes to every tab of the class at once: it is
#: redrawn at most STAGE_BUDGET / tabs times a second (30 up to 80 tabs, 12 for 200).
STAGE_BUDGET = 2400.0
#: A follower's sliders and readout: READOUT_BUDGET / followers times a second at most
#: (every pose up to 40 followers, 6 a second for 200), the followers in turn.
READOUT_BUDGET = 1200.0
#: A follower's live matrices, at most this often (Hz), the followers in turn.
LIVE_HZ = 1.0
#: How late the GUI's event loop may run a callback (s) before the class is served more
#: slowly (fewer poses, never stale ones), and below which it is served faster again:
#: the plan adapts to the machine (a round's messages are sent by that loop).
LAG_HIGH_S = 0.04
LAG_LOW_S = 0.012
#: The slowest the plan goes: this many times fewer rounds and readouts than the budget.
MAX_SLOWDOWN = 8.0
#: Longest a round of the broadcast waits, in all, for students' own moves being refreshed
#: (the students exploring go first; the class's round is that much later).
YIELD_PER_ROUND_S = 0.02
#: After this long without a new pose, followers' throttled panels are brought up to date.
FLUSH_AFTER_S = 0.3
#: After the n-th consecutive wrong key, a tab (and its client address) waits
#: min(2**(n-1), 60) s before trying again.
MAX_LOCKOUT_S = 60.0
#: Wrong keys from one client address, in a sliding minute, before that address waits a
#: minute (a student opening fresh tabs does not reset it; other addresses are not touched).
ADDRESS_FAILURES_PER_MINUTE = 10
#: Longest key compared; anything longer is wrong without being compared (and not stored).
MAX_KEY_LENGTH = 256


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


class Login(NamedTuple):
    """What a key typed in a tab gave: ``ok``, and ``kind``: ``"instructor"``, ``"wrong_key"``,
    ``"wait"`` (this tab or address is locked out for ``wait_s`` more seconds, rounded up)
    or ``"address_locked"`` (too many wrong keys from the address in the last minute)."""

    ok: bool
    kind: str
    wait_s: int = 0


class NotInstructor(PermissionError):
    """An instructor action asked by a session that is not an instructor."""


def new_token() -> str:
    """The secret of the private instructor link: 256 random bits."""
    return secrets.token_urlsafe(32)


def token_matches(secret: str, given: object) -> bool:
    """Is ``given`` the private link's ``secret``? (constant time; long texts are not compared)"""
    if not isinstance(given, str) or len(given) > MAX_KEY_LENGTH:
        return False
    return hmac.compare_digest(given.encode("utf-8"), secret.encode("utf-8"))


def new_key() -> str:
    """A fresh instructor key: 8 characters, easy to read aloud (no 0/O, 1/l)."""
    alphabet = "abcdefghjkmnpqrstuvwxyz23456789"
    return "".join(secrets.choice(alphabet) for _ in range(8))


@dataclass(frozen=True)
class RoundPlan:
    """How a class is served: a round every ``period`` s (the shared arm moves), and each
    follower's readout every ``readout_every`` rounds and live matrices every
    ``live_every`` rounds, the followers in turn (so that each round writes about as many)."""

    period: float
    readout_every: int
    live_every: int


def round_plan(tabs: int, followers: int, slowdown: float = 1.0) -> RoundPlan:
    """The plan for a class of ``tabs`` tabs, ``followers`` of them following (see
    :data:`STAGE_BUDGET`, :data:`READOUT_BUDGET`, :data:`LIVE_HZ`), served ``slowdown``
    times more slowly than the budget allows (:func:`next_slowdown`)."""
    period = max(1.0 / BROADCAST_HZ, tabs / STAGE_BUDGET * slowdown)
    readout_period = followers / READOUT_BUDGET * slowdown
    return RoundPlan(
        period=period,
        readout_every=max(1, math.ceil(readout_period / period - 1e-9)),
        live_every=max(1, math.ceil(1.0 / (LIVE_HZ * period) - 1e-9)),
    )


def next_slowdown(slowdown: float, lag: float) -> float:
    """The plan's next slowdown, from the event loop's ``lag`` (s) after a round: more
    slowly as soon as the loop falls behind, faster again, gently, once it keeps up."""
    if lag > LAG_HIGH_S:
        return min(MAX_SLOWDOWN, slowdown * 1.25)
    if lag < LAG_LOW_S:
        return max(1.0, slowdown / 1.05)
    return slowdown


@dataclass
class _Attempts:
    failures: int = 0
    locked_until: float = 0.0


@dataclass
class Classroom:
    """The shared state of a class: members, instructors, the key, follow-me."""

    key: str
    token: str = field(default_factory=new_token)
    clock: Callable[[], float] = time.monotonic
    members: dict[int, Member] = field(default_factory=dict)
    instructors: set[int] = field(default_factory=set)
    follow: bool = False
    _attempts: dict[int, _Attempts] = field(default_factory=dict)
    _address_failures: dict[str, list[float]] = field(default_factory=dict)
    _address_attempts: dict[str, _Attempts] = field(default_factory=dict)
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

    # ---- membership ------------------------------------------------------------------------
    def join(self, member: Member) -> None:
        with self._lock:
            self.members[member.client_id] = member
        self._notify_all()

    def leave(self, client_id: int) -> None:
        with self._lock:
            self.members.pop(client_id, None)
            was_instructor = client_id in self.instructors
            self.instructors.discard(client_id)
            self._attempts.pop(client_id, None)
            if was_instructor and not self.instructors:
                self.follow = False  # nobody left to follow
        self._notify_all()

    def student_count(self) -> int:
        with self._lock:
            return sum(1 for cid in self.members if cid not in self.instructors)

    def is_instructor(self, member: Member) -> bool:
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
        """Try ``key``. Wrong keys slow down this tab and its client address, nobody else."""
        now = self.clock()
        text = key.strip() if isinstance(key, str) else ""
        with self._lock:
            attempts = self._attempts.setdefault(member.client_id, _Attempts())
            address = member.peer or f"tab-{member.client_id}"
            by_address = self._address_attempts.setdefault(address, _Attempts())
            locked_until = max(attempts.locked_until, by_address.locked_until)
            if now < locked_until:
                return Login(False, "wait", max(1, math.ceil(locked_until - now)))
            recent = [t for t in self._address_failures.get(address, []) if now - t < 60.0]
            self._address_failures[address] = recent
            if len(recent) >= ADDRESS_FAILURES_PER_MINUTE:
                return Login(False, "address_locked")
            ok = len(text) <= MAX_KEY_LENGTH and hmac.compare_digest(
                text.encode("utf-8"), self.key.encode("utf-8")
            )
            if ok:
                attempts.failures = 0
                self.instructors.add(member.client_id)
            else:
                for a in (attempts, by_address):
                    a.failures += 1
                    a.locked_until = now + min(2.0 ** (a.failures - 1), MAX_LOCKOUT_S)
                recent.append(now)
        self._notify_all()
        if ok:
            return Login(True, "instructor")
        return Login(False, "wrong_key")

    def logout(self, member: Member) -> None:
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
        self._require(member)
        targets = self._others(member)
        for m in targets:
            m.reveal(question)
        return len(targets)

    def reset_all(self, member: Member) -> int:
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
                self._thread = threading.Thread(
                    target=self._broadcast_loop, daemon=True, name="scara-lab-follow-me"
                )
                self._thread.start()

    def _broadcast_loop(self) -> None:
        last_source: int | None = None
        rounds = 0
        last_round = 0.0
        slowdown = 1.0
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
                    slowdown = next_slowdown(slowdown, self.stage.lag())
                except Exception:  # no loop to ask (stopping): keep the plan
                    pass
            self.slowdown = slowdown
            last_round = self.clock()
            time.sleep(max(0.0, plan.period - (self.clock() - started)))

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
        with self._wake:
            self._stopped = True
            self._wake.notify_all()
