"""A large answer crosses from a worker as a file's descriptor, and is read back whole, in
chunks; a result that is not spooled crosses as it is."""

from __future__ import annotations

import multiprocessing
import os

from app.check import spool


def test_a_spooled_answer_crosses_as_a_descriptor_and_reads_back_whole() -> None:
    data = bytes(range(256)) * 5000  # 1.28 MB, not a multiple of the chunk
    worker_end, main_end = multiprocessing.Pipe(duplex=True)
    try:
        sent = ("ok", spool.spooled(data))
        spool.send(worker_end, sent)
        assert sent[1].fd is None  # the sender's descriptor is closed once sent
        status, answer = spool.receive(main_end, main_end.recv())
        assert status == "ok" and isinstance(answer, spool.Spooled)
        assert answer.size == len(data) and answer.fd is not None
        fd = answer.fd
        chunks = list(answer.chunks(100_000))
        assert b"".join(chunks) == data
        assert [len(c) for c in chunks[:-1]] == [100_000] * (len(chunks) - 1)
        assert answer.fd is None  # read to the end: closed
        try:
            os.fstat(fd)
            closed = False
        except OSError:
            closed = True
        assert closed
    finally:
        worker_end.close()
        main_end.close()


def test_a_plain_result_crosses_unchanged() -> None:
    worker_end, main_end = multiprocessing.Pipe(duplex=True)
    try:
        spool.send(worker_end, ("ok", b"[1,2]"))
        assert spool.receive(main_end, main_end.recv()) == ("ok", b"[1,2]")
        spool.send(worker_end, {"status": "checked"})
        assert spool.receive(main_end, main_end.recv()) == {"status": "checked"}
    finally:
        worker_end.close()
        main_end.close()


def test_a_reader_that_stops_early_closes_the_file() -> None:
    answer = spool.spooled(b"x" * 1000)
    chunks = answer.chunks(10)
    assert next(chunks) == b"x" * 10
    chunks.close()
    assert answer.fd is None
