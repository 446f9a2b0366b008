"""The player of a timeline: it shows each frame, writes the time slider quietly, and stops
(or loops) at the end."""

from __future__ import annotations

import threading

from app.gui.player import Player
from app.gui.quiet import Quiet
from tests.support.waiting import wait_until

END_S = 0.5
WAIT_S = 10.0


def _player(loop: bool) -> tuple[Player, list[float], list[tuple[float, bool]], threading.Event]:
    shown: list[float] = []
    written: list[tuple[float, bool]] = []
    quiet = Quiet()
    stopped = threading.Event()

    def write_time(t: float) -> None:
        written.append((t, bool(quiet)))
        if t >= END_S:
            stopped.set()

    player = Player(
        "test",
        duration=lambda: END_S,
        show=shown.append,
        write_time=write_time,
        speed=lambda: 50.0,  # 0.5 s of motion in about a frame
        loop=loop,
        quiet=quiet,
    )
    return player, shown, written, stopped


def test_a_player_that_does_not_loop_stops_at_the_end_and_plays_again_from_the_start() -> None:
    player, shown, written, stopped = _player(loop=False)
    player.play()
    assert stopped.wait(WAIT_S)
    assert wait_until(lambda: not player.playing)  # the thread sets it last
    assert shown[0] < END_S / 2 and player.t == END_S and shown[-1] == END_S
    assert all(q for _, q in written)  # every write of the slider is the server's own
    before = len(shown)
    stopped.clear()
    player.play()  # Play at the end: from the beginning again
    assert stopped.wait(WAIT_S)
    assert shown[before] < END_S / 2 and shown[-1] == END_S


def test_seek_shows_the_time_and_writes_the_slider_quietly() -> None:
    player, shown, written, _ = _player(loop=True)
    player.seek(0.25)
    assert player.t == 0.25 and shown == [0.25] and written == [(0.25, True)]
    assert not player.playing


def test_a_looping_player_keeps_its_time_within_the_timeline() -> None:
    player, shown, _, _ = _player(loop=True)
    player.play()
    assert wait_until(lambda: len(shown) >= 5)
    player.pause()
    assert all(0.0 <= t < END_S for t in shown)
