"""The work one simulation may do, and why a run ends before its duration.

Every run carries a :class:`Budget`: a CPU-time allowance (:data:`DEFAULT_CPU_SECONDS`),
an optional wall-clock deadline and an optional ``should_stop`` hook (a server sets it when
the client has left, or when it shuts down). The integrators call :meth:`Budget.tick` once
per evaluation of the right-hand side; past the allowance it raises :class:`Stopped`,
which the integrator turns into a result: ``completed: false``, the time reached and the
reason. A diverging state raises :class:`Stopped` too (reason ``"diverged"``).
"""

from __future__ import annotations

import time
from collections.abc import Callable
from dataclasses import dataclass, field

#: CPU seconds one simulation request may use: the run, its error-estimate reruns and its
#: samples. CPU time of the calling thread, so that a loaded machine does not cut a run short.
DEFAULT_CPU_SECONDS = 2.0
#: Wall-clock seconds one request may take, whatever the load: on a busy machine the CPU
#: budget alone could stretch to many seconds of waiting.
DEFAULT_WALL_SECONDS = 10.0
#: Evaluations of the right-hand side between two reads of the clock (one read ≈ 0.5 µs).
CHECK_EVERY = 64

#: Why a run did not complete: out of budget, cancelled, or diverged.
REASONS: tuple[str, ...] = ("budget", "cancelled", "diverged")


class Stopped(Exception):
    """A run ends early: ``reason`` is one of :data:`REASONS`, ``message`` says what to do."""

    def __init__(self, reason: str, message: str) -> None:
        super().__init__(message)
        self.reason = reason
        self.message = message


@dataclass
class Budget:
    """How much work a run may do.

    Parameters
    ----------
    cpu_seconds : CPU time of the calling thread the run may use (s).
    should_stop : called every :data:`CHECK_EVERY` evaluations; ``True`` stops the run
        (reason ``"cancelled"``). A server passes ``event.is_set`` of a flag it sets when the
        client disconnects or the server shuts down.
    wall_seconds : wall-clock time the run may take from now (s); None (the default of a
        direct call) for no limit, :data:`DEFAULT_WALL_SECONDS` for a request.
    deadline : a ``time.monotonic()`` instant past which the run stops, for a caller with
        its own deadline (the earlier of the two holds).
    clock : the CPU clock (``time.thread_time``); tests may inject another.
    """

    cpu_seconds: float = DEFAULT_CPU_SECONDS
    should_stop: Callable[[], bool] | None = None
    wall_seconds: float | None = None
    deadline: float | None = None
    clock: Callable[[], float] = time.thread_time
    _start: float = field(init=False, default=0.0)
    _count: int = field(init=False, default=0)

    def __post_init__(self) -> None:
        self._start = self.clock()
        if self.wall_seconds is not None:
            limit = time.monotonic() + self.wall_seconds
            self.deadline = limit if self.deadline is None else min(self.deadline, limit)

    def spent(self) -> float:
        """CPU seconds used since the budget was made."""
        return self.clock() - self._start

    def left(self) -> float:
        """CPU seconds still allowed (may be negative)."""
        return self.cpu_seconds - self.spent()

    def tick(self) -> None:
        """Count one evaluation; check the clock and the hook every :data:`CHECK_EVERY`."""
        self._count += 1
        if self._count % CHECK_EVERY == 0:
            self.check()

    def check(self) -> None:
        """Raise :class:`Stopped` if the run must end now."""
        if self.should_stop is not None and self.should_stop():
            raise Stopped(
                "cancelled", "the run was cancelled (the client left, or the server stopped)"
            )
        if self.spent() > self.cpu_seconds:
            raise Stopped(
                "budget",
                f"the run used its budget of {self.cpu_seconds:g} s of CPU: ask for a shorter "
                "duration, slower motion or a longer step",
            )
        if self.deadline is not None and time.monotonic() > self.deadline:
            raise Stopped(
                "budget",
                "the run reached its wall-clock limit (the server is busy): ask again, or for a "
                "shorter duration",
            )
