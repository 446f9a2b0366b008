"""Ready means ready: what the server warms up before it says it is running.

Without a warm-up, the first request after a cold start would wait seconds: the answer
checker derives its catalogue (sympy, about 3 s) and starts its worker processes; the panels
load the typeset derivation and typeset their labels. :class:`WarmUp` runs those steps once,
in a background thread, while uvicorn already listens: ``GET /api/health`` answers 503
``{"status": "starting"}`` meanwhile (a probe can tell "starting" from "down"), and 200
``{"status": "ok"}`` once every step is done; the "running" line is printed then. A step
that fails is reported on standard error and tried again after :attr:`WarmUp.RETRY_AFTER_S`,
health staying 503.

The process-wide instance is :func:`current`, also the dependency of ``/api/health`` (tests
override it through ``dependency_overrides``)."""

from __future__ import annotations

import sys
import threading
import time
from collections.abc import Callable, Sequence

from app.threads import start_daemon


def warm_panels() -> None:
    """The derivation, typeset, for both θ3 choices, and the panels of the default state."""
    from app.values.panels import panel_values
    from app.values.state import THETA3_CHOICES, StudentState

    for theta3 in THETA3_CHOICES:
        panel_values(StudentState(theta3=theta3))


def warm_checker() -> None:
    """The answer checker's catalogue and every worker process, each having run a check."""
    from app import check

    check.warm_up_now()


#: What is warmed, in order: (name, step).
STEPS: tuple[tuple[str, Callable[[], None]], ...] = (
    ("derivation", warm_panels),
    ("answer checker", warm_checker),
)


class WarmUp:
    """Steps run once, in order, in a background thread; :attr:`ready` once all are done."""

    #: Seconds before a failed step is tried again.
    RETRY_AFTER_S = 5.0

    def __init__(self, steps: Sequence[tuple[str, Callable[[], object]]] = STEPS) -> None:
        self.steps: tuple[tuple[str, Callable[[], object]], ...] = tuple(steps)
        self._cond = threading.Condition()
        self._ready = False
        self._generation = 0
        self._thread: threading.Thread | None = None
        #: Seconds each step took in the last warm-up (name → s).
        self.timings: dict[str, float] = {}
        #: Once warm, what can still keep students out (each returns a reason, or None).
        self.probes: list[Callable[[], str | None]] = []

    @property
    def ready(self) -> bool:
        with self._cond:
            return self._ready

    def problem(self) -> str | None:
        """Why students cannot use the app now although it warmed up (the GUI process is
        down, say), else None."""
        for probe in self.probes:
            reason = probe()
            if reason:
                return reason
        return None

    def add_step(self, name: str, step: Callable[[], object]) -> None:
        """Warm up ``step`` too, after the others (e.g. waiting for the GUI process)."""
        with self._cond:
            self.steps = (*self.steps, (name, step))

    def start(self) -> None:
        """Start warming up in the background (nothing if warm or already warming)."""
        with self._cond:
            if self._ready or self._thread is not None:
                return
            self._thread = start_daemon(self._run, "scara-warm-up", self._generation)

    def wait(self, timeout: float | None = None) -> bool:
        """Start if needed and wait until warm; False if ``timeout`` (s) passed first."""
        self.start()
        with self._cond:
            return self._cond.wait_for(lambda: self._ready, timeout)

    def reset(self) -> None:
        """Not warm any more (the check workers were stopped): the next :meth:`start` warms
        up again. A warm-up still running finishes without saying ready."""
        with self._cond:
            self._generation += 1
            self._ready = False
            self._thread = None

    def _run(self, generation: int) -> None:
        for name, step in self.steps:
            while True:
                started = time.perf_counter()
                try:
                    step()
                except Exception as exc:  # report, retry: health stays "starting"
                    print(
                        f"scara-lab: warm-up of the {name} failed ({exc!r:.200}); "
                        f"trying again in {self.RETRY_AFTER_S:g} s",
                        file=sys.stderr,
                        flush=True,
                    )
                    time.sleep(self.RETRY_AFTER_S)
                    if not self._current(generation):
                        return
                    continue
                self.timings[name] = time.perf_counter() - started
                break
            if not self._current(generation):
                return
        with self._cond:
            if generation == self._generation:
                self._ready = True
                self._cond.notify_all()

    def _current(self, generation: int) -> bool:
        with self._cond:
            return generation == self._generation


_WARM_UP = WarmUp()


def current() -> WarmUp:
    """The process-wide warm-up (the dependency of ``GET /api/health``)."""
    return _WARM_UP
