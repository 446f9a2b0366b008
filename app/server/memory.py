"""Giving the memory of closed tabs back to the operating system.

A tab's :class:`~app.gui.session.Session` is freed when the tab goes (the tests check that
none is kept), but the C allocator (glibc's malloc) keeps the freed memory in its arenas,
one per thread that allocated: building a tab's GUI allocates megabytes of HTML, msgpack
and zstd buffers in viser's worker threads. Measured over 2,000 connect/disconnect cycles,
the memory in use grew by about 1.6 KB a cycle while the free memory held by malloc grew to
tens of MB: the resident size (RSS) rose by 25 MB, most of it in the first 500 cycles.

:class:`ReturnFreedMemory` asks malloc to give its free pages back (``malloc_trim``) a
moment after tabs close: one full garbage collection (a tab's objects form reference
cycles through its callbacks) then one trim, at most once per :data:`DELAY_S`, in a
background thread. Where there is no glibc (macOS, musl) it does nothing.
"""

from __future__ import annotations

import ctypes
import gc
import threading
from collections.abc import Callable

import viser

from app.threads import start_daemon

#: Seconds between a tab closing and the trim (later closes in that time share the trim).
DELAY_S = 2.0


def _glibc_trim() -> Callable[[], object] | None:
    try:
        libc = ctypes.CDLL(None)
        trim = libc.malloc_trim
    except (OSError, AttributeError):
        return None
    trim.argtypes = [ctypes.c_size_t]
    trim.restype = ctypes.c_int
    return lambda: trim(0)


class ReturnFreedMemory:
    """Collect and trim once, :data:`DELAY_S` after the first of a burst of :meth:`poke`."""

    def __init__(
        self,
        delay: float = DELAY_S,
        trim: Callable[[], object] | None = None,
        collect: Callable[[], object] = gc.collect,
    ) -> None:
        self.delay = delay
        self.trim = trim if trim is not None else _glibc_trim()
        self.collect = collect
        #: How many times memory was given back.
        self.runs = 0
        self._poked = threading.Event()
        self._stopped = threading.Event()
        self._thread: threading.Thread | None = None
        self._lock = threading.Lock()

    def poke(self) -> None:
        """A tab went: give memory back soon."""
        with self._lock:
            if self._thread is None and not self._stopped.is_set():
                self._thread = start_daemon(self._loop, "scara-free-memory")
        self._poked.set()

    def _loop(self) -> None:
        while not self._stopped.is_set():
            self._poked.wait()
            if self._stopped.wait(self.delay):
                return
            self._poked.clear()
            self.collect()
            if self.trim is not None:
                self.trim()
            self.runs += 1

    def stop(self) -> None:
        self._stopped.set()
        self._poked.set()


def return_freed_memory_on_disconnect(server: viser.ViserServer) -> ReturnFreedMemory:
    """Give freed memory back to the system a moment after each tab of ``server`` closes.

    Parameters
    ----------
    server : viser.ViserServer
        The server whose disconnections are watched.

    Returns
    -------
    ReturnFreedMemory
        The callback installed (it counts how often memory was given back).
    """
    returner = ReturnFreedMemory()

    @server.on_client_disconnect
    def _(_client: viser.ClientHandle) -> None:
        returner.poke()

    return returner
