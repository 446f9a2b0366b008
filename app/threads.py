"""The app's background threads: each a named daemon, so that a stuck one never keeps the
process from stopping and a thread dump says what each is."""

from __future__ import annotations

import threading
from collections.abc import Callable
from typing import Any


def start_daemon(target: Callable[..., object], name: str, *args: Any) -> threading.Thread:
    """Start ``target(*args)`` in a daemon thread called ``name``, and return the thread."""
    thread = threading.Thread(target=target, args=args, daemon=True, name=name)
    thread.start()
    return thread
