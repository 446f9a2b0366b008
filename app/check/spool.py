"""A job's large answer as a file: written by the worker, read in chunks by the main
process, so that neither the pipe nor the main process ever holds it whole.

A job returns ``(status, spooled(data))``; the worker sends ``(status, Spooled(size))``
and then the file's descriptor (``SCM_RIGHTS`` over the pipe's socket). The file is
anonymous (unlinked at creation): it goes away when the last descriptor closes, even if a
process is killed.
"""

from __future__ import annotations

import os
import tempfile
from collections.abc import Iterator
from dataclasses import dataclass
from multiprocessing import reduction
from multiprocessing.connection import Connection
from typing import Any

#: Bytes read from a spooled answer at a time.
CHUNK_BYTES = 256 * 1024


@dataclass
class Spooled:
    """An answer of ``size`` bytes in the file ``fd`` (None while it crosses the pipe)."""

    size: int
    fd: int | None = None

    def chunks(self, chunk: int = CHUNK_BYTES) -> Iterator[bytes]:
        """The answer from its start, ``chunk`` bytes at a time; the file is closed at the
        end (or when the reader stops)."""
        try:
            offset = 0
            while self.fd is not None and offset < self.size:
                data = os.pread(self.fd, min(chunk, self.size - offset), offset)
                if not data:
                    return
                offset += len(data)
                yield data
        finally:
            self.close()

    def read(self) -> bytes:
        """The whole answer (for callers that need it in memory: tests, small answers)."""
        return b"".join(self.chunks())

    def close(self) -> None:
        fd, self.fd = self.fd, None
        if fd is not None:
            os.close(fd)

    def __del__(self) -> None:  # an answer nobody read: its file still goes
        self.close()

    def __getstate__(self) -> dict[str, Any]:  # the descriptor crosses apart (see send)
        return {"size": self.size, "fd": None}


def spooled(data: bytes) -> Spooled:
    """``data`` written to an anonymous file (in the worker)."""
    with tempfile.TemporaryFile() as f:
        f.write(data)
        f.flush()
        return Spooled(len(data), os.dup(f.fileno()))


def _spooled_in(result: Any) -> Spooled | None:
    if isinstance(result, tuple) and len(result) == 2 and isinstance(result[1], Spooled):
        return result[1]
    return None


def send(conn: Connection, result: Any) -> None:
    """Send a job's result (in the worker); a spooled answer's descriptor after it."""
    conn.send(result)
    answer = _spooled_in(result)
    if answer is not None and answer.fd is not None:
        reduction.send_handle(conn, answer.fd, os.getppid())
        answer.close()


def receive(conn: Connection, result: Any) -> Any:
    """A result as :func:`send` sent it (in the main process), its file received."""
    answer = _spooled_in(result)
    if answer is not None:
        answer.fd = reduction.recv_handle(conn)
    return result
