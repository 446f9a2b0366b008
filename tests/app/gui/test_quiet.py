"""The server's own writes are quiet in the writing thread only: a move that another thread
brings meanwhile (a browser's message) is not dropped."""

from __future__ import annotations

import threading

from app.gui.quiet import Quiet


def test_quiet_nests_and_ends_on_an_exception() -> None:
    quiet = Quiet()
    try:
        with quiet():
            with quiet():
                assert quiet
            assert quiet
            raise RuntimeError
    except RuntimeError:
        pass
    assert not quiet


def test_another_thread_is_not_quiet_while_one_writes() -> None:
    quiet = Quiet()
    seen: list[bool] = []
    with quiet():
        assert quiet
        other = threading.Thread(target=lambda: seen.append(bool(quiet)))
        other.start()
        other.join(5)
    assert seen == [False]
