"""The classroom's shared arm: drawn once, in viser's server-wide scene, for every follower.

While follow-me is on, a following student's tab removes its own arm, and the arm of
the server-wide scene shows through in its place (viser draws a tab's own node of a
name over the server's node of that name, and the server's again once the tab's is
removed). So each pose of the instructor is written into the scene once, and viser
serialises it once for the whole class, instead of once per follower and node by node.
A student who leaves gets an arm of their own back, at the pose they were shown.
"""

from __future__ import annotations

import asyncio
import threading
import time
from collections.abc import Callable

import viser

from app.gui.scene import ArmScene, SceneGeometry, apply_scene, build_scene
from app.values.state import StudentState


class Stage:
    """The server-wide arm that followers see (built the first time it is shown)."""

    def __init__(
        self,
        scene: viser.SceneApi,
        geometry_of: Callable[[StudentState], SceneGeometry],
        loop: asyncio.AbstractEventLoop | None = None,
    ) -> None:
        self.scene = scene
        #: viser's event loop, which serialises and sends every tab's messages.
        self.loop = loop
        self.geometry_of = geometry_of
        self.arm: ArmScene | None = None
        self.shown = 0
        self._lock = threading.Lock()

    def show(self, q: tuple[float, ...], qd: tuple[float, ...], qdd: tuple[float, ...]) -> None:
        """Put the shared arm at the instructor's pose."""
        geometry = self.geometry_of(StudentState(q=q, qd=qd, qdd=qdd))  # type: ignore[arg-type]
        with self._lock:
            if self.arm is None:
                self.arm = build_scene(self.scene)
            apply_scene(self.arm, geometry)
            self.shown += 1

    def lag(self, timeout: float = 1.0) -> float:
        """How late (s) viser's event loop runs a callback scheduled now (``timeout`` at
        most): the time a message waits before it is sent."""
        if self.loop is None:
            return 0.0
        ran = threading.Event()
        started = time.perf_counter()
        self.loop.call_soon_threadsafe(ran.set)
        ran.wait(timeout)
        return time.perf_counter() - started
