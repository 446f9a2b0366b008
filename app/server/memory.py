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

In the GUI's own process it also keeps the open tabs' objects out of the garbage
collector's scans (``freeze_open_tabs`` of :func:`return_freed_memory_on_disconnect`). A
class of 200 tabs holds about 600,000 objects that live as long as their tab; CPython's full
collections walked them all every 6-12 s under load, each time finding nothing to free, and
held the GIL 400-700 ms while doing it: every tab's messages waited. ``gc.freeze()`` moves
the objects alive at that moment out of the collector's generations (they are still freed
by reference counting); it runs a moment after tabs open. When a tab closes,
``gc.unfreeze()`` gives its cycles back to the full collection that frees them, and the
survivors are frozen again.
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
    """Collect and trim once, :data:`DELAY_S` after the first of a burst of :meth:`poke`.

    Parameters
    ----------
    delay : float
        Seconds from the first poke of a burst to the run.
    trim, collect : callable
        Give free pages back to the system (glibc's ``malloc_trim``; none elsewhere), and
        run a full garbage collection.
    freeze, unfreeze : callable or None
        With both: the objects alive after each run, and a moment after each
        :meth:`joined`, are kept out of later collections (``gc.freeze``), and given back
        to the collection (``gc.unfreeze``) before each run. None: nothing is frozen.
    """

    def __init__(
        self,
        delay: float = DELAY_S,
        trim: Callable[[], object] | None = None,
        collect: Callable[[], object] = gc.collect,
        freeze: Callable[[], object] | None = None,
        unfreeze: Callable[[], object] | None = None,
    ) -> None:
        self.delay = delay
        self.trim = trim if trim is not None else _glibc_trim()
        self.collect = collect
        self.freeze = freeze
        self.unfreeze = unfreeze
        #: How many times memory was given back.
        self.runs = 0
        self._poked = threading.Event()
        self._closed = False  # a tab closed since the last run
        self._stopped = threading.Event()
        self._thread: threading.Thread | None = None
        self._lock = threading.Lock()

    def poke(self) -> None:
        """A tab went: give memory back soon."""
        self._wake(closed=True)

    def joined(self) -> None:
        """A tab opened: freeze its objects soon (when freezing)."""
        if self.freeze is not None:
            self._wake(closed=False)

    def _wake(self, closed: bool) -> None:
        with self._lock:
            self._closed = self._closed or closed
            if self._thread is None and not self._stopped.is_set():
                self._thread = start_daemon(self._loop, "scara-free-memory")
        self._poked.set()

    def _loop(self) -> None:
        while not self._stopped.is_set():
            self._poked.wait()
            if self._stopped.wait(self.delay):
                return
            with self._lock:
                self._poked.clear()
                closed, self._closed = self._closed, False
            if closed:
                if self.unfreeze is not None:
                    self.unfreeze()
                self.collect()
                if self.trim is not None:
                    self.trim()
                self.runs += 1
            if self.freeze is not None:
                self.freeze()

    def stop(self) -> None:
        self._stopped.set()
        self._poked.set()


def return_freed_memory_on_disconnect(
    server: viser.ViserServer, freeze_open_tabs: bool = False
) -> ReturnFreedMemory:
    """Give freed memory back to the system a moment after each tab of ``server`` closes.

    Parameters
    ----------
    server : viser.ViserServer
        The server whose connections are watched.
    freeze_open_tabs : bool
        Also keep the open tabs' objects out of the garbage collector's scans (see the
        module's docstring). The freezing is process-wide: only for a process that is the
        GUI's alone.

    Returns
    -------
    ReturnFreedMemory
        The callback installed (it counts how often memory was given back).
    """
    returner = (
        ReturnFreedMemory(freeze=gc.freeze, unfreeze=gc.unfreeze)
        if freeze_open_tabs
        else ReturnFreedMemory()
    )

    @server.on_client_connect
    def _(_client: viser.ClientHandle) -> None:
        returner.joined()

    @server.on_client_disconnect
    def _(_client: viser.ClientHandle) -> None:
        returner.poke()

    return returner
