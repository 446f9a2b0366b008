"""Playing a motion in time: one loop for the cycle and for a simulation's result.

A :class:`Player` advances its time at ``speed()`` seconds of motion per second, shows each
frame (``show(t)``) and writes the time slider, at most :data:`FPS` frames a second, in a
thread of its own. At the end it loops (the cycle) or stops (a simulation); Play pressed at
the end starts again from the beginning. The time slider's own callback must ignore the
player's writes: they are made inside ``quiet()``.
"""

from __future__ import annotations

import time
from collections.abc import Callable
from dataclasses import dataclass, field
from typing import Any

import viser

from app.gui.guard import clamp
from app.gui.quiet import Quiet
from app.threads import start_daemon

#: Frames shown per second while playing.
FPS = 30.0


@dataclass(eq=False)
class Player:
    """Play, pause and seek one timeline (see the module's docstring).

    ``name`` names its thread; ``duration()`` is the timeline's length (s; None: nothing to
    play); ``show(t)`` shows a time and ``write_time(t)`` writes it into the time slider;
    ``speed()`` is the seconds of motion per second; ``loop``: start again at the end.
    """

    name: str
    duration: Callable[[], float | None]
    show: Callable[[float], None]
    write_time: Callable[[float], None]
    speed: Callable[[], float]
    loop: bool
    quiet: Quiet
    #: The time shown (s), and whether the thread is playing.
    t: float = field(default=0.0, init=False)
    playing: bool = field(default=False, init=False)

    def play(self) -> None:
        """Start playing (from the beginning if the time is at the end); no-op if playing."""
        end = self.duration()
        if self.playing or end is None:
            return
        if not self.loop and self.t >= end:
            self.t = 0.0
        self.playing = True
        start_daemon(self._run, f"scara-lab-{self.name}")

    def pause(self) -> None:
        self.playing = False

    def seek(self, t: float) -> None:
        """Show the time ``t`` (s), and write it into the time slider."""
        self.t = t
        self.show(t)
        with self.quiet():
            self.write_time(t)

    def scrubbed(self, handle: Any, end: float) -> float:
        """The time a time slider (``handle``) was moved to, checked: the browser's word is
        not trusted, so a value outside ``[0, end]`` (or not a number) is clamped and written
        back. The player's time becomes it; the caller shows it."""
        checked = clamp(handle.value, 0.0, end, self.t)
        if checked.changed:
            with self.quiet():
                handle.value = round(checked.value, 3)
        self.t = checked.value
        return checked.value

    def _run(self) -> None:
        period = 1.0 / FPS
        last = time.monotonic()
        while self.playing:
            now = time.monotonic()
            end = self.duration()
            if end is None or end <= 0:
                break
            t = self.t + (now - last) * self.speed()
            last = now
            at_end = not self.loop and t >= end
            t = t % end if self.loop else min(t, end)
            try:
                self.seek(t)
            except Exception:  # the tab closed while playing
                break
            if at_end:
                break
            time.sleep(max(0.0, period - (time.monotonic() - now)))
        self.playing = False


class Plays:
    """Play, Pause and whether it plays, for an owner of a :class:`Player` (``self.player``):
    the cycle's controls and the simulation's."""

    player: Player

    def play(self) -> None:
        self.player.play()

    def pause(self) -> None:
        self.player.pause()

    @property
    def playing(self) -> bool:
        return self.player.playing


def add_timeline(
    gui: viser.GuiApi,
    player: Player,
    words: tuple[str, str, str],
    end: float,
    scrubbed: Callable[[Any], None],
    group_label: str = "",
) -> tuple[Any, Any]:
    """Play and Pause buttons and a time slider over ``[0, end]`` (s) for ``player``; the
    slider's moves (not the player's own writes) call ``scrubbed(slider)``. ``words`` are
    the Play, Pause and time labels. Returns (buttons, slider)."""
    play, pause, label = words
    buttons = gui.add_button_group(group_label, (play, pause))
    buttons.on_click(lambda e: player.play() if e.target.value == play else player.pause())
    slider = gui.add_slider(label, 0.0, round(max(end, 0.001), 3), 0.001, round(player.t, 3))
    slider.on_update(lambda _: None if player.quiet else scrubbed(slider))
    return buttons, slider
