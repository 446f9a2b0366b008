"""The private viser server: on a free loopback port, never on a public address (every tab
reaches it through the relay). Used by the one-process server and by the GUI process."""

from __future__ import annotations

import contextlib
import io

import viser


def start_viser() -> viser.ViserServer:
    """A viser server on a free loopback port (its banner is swallowed: it is not the URL)."""
    with contextlib.redirect_stdout(io.StringIO()), contextlib.redirect_stderr(io.StringIO()):
        server = viser.ViserServer(host="127.0.0.1", port=0, verbose=False)
    return server
