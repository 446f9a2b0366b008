"""What a panel needs of its browser tab: a narrow interface, not the whole Session.

The panels (check, motion, simulation, classroom, exercise) are given an object of
one of these shapes; :class:`app.gui.session.Session` is the one that has them all.
"""

from __future__ import annotations

from typing import Any, Protocol

import viser

from app.check import Checker
from app.classroom import Member
from app.values.state import StudentState


class Tab(Protocol):
    """The tab's browser client, its state and its panel values, and a way to move."""

    client: viser.ClientHandle
    #: "Check my answer" (:data:`app.check.Checker`).
    checker: Checker
    #: The page prefers reduced motion: nothing plays by itself.
    reduced_motion: bool

    @property
    def state(self) -> StudentState: ...

    def values(self) -> dict[str, Any]: ...

    def set_pose(
        self,
        q: tuple[float, ...],
        qd: tuple[float, ...] | None = None,
        qdd: tuple[float, ...] | None = None,
    ) -> None: ...


class ClassroomTab(Tab, Member, Protocol):
    """A tab in a class: a classroom member (:class:`app.classroom.Member`) that can
    broadcast its pose."""

    def broadcast_pose(self) -> None: ...
