"""Tests that kill the surviving mutants of fileio.py (scripts/mutation.sh fileio): each names the
mutant it kills; each was seen to fail with that mutant planted."""

from __future__ import annotations

import os
import threading

import pytest

from sfwidgets import fileio


def test_a_fifo_without_a_writer_is_refused_at_once_in_process(tmp_path):
    """Opening a FIFO blocks until a writer comes, unless O_NONBLOCK: the refusal must come
    without waiting. (test_reliability_data checks it through Family.load in a child process,
    which a mutation run cannot see.) Kills read_regular_file__mutmut_10 (no O_NONBLOCK: the
    read hangs until someone writes to the pipe)."""
    fifo = tmp_path / "pipe.json"
    os.mkfifo(fifo)
    outcome = []

    def read():
        try:
            fileio.read_regular_file(fifo, 1000)
        except ValueError as exc:
            outcome.append(str(exc))

    reader = threading.Thread(target=read, daemon=True)
    reader.start()
    reader.join(timeout=5)
    hung = reader.is_alive()
    if hung:  # release the blocked open: a writer arrives, then leaves
        os.close(os.open(fifo, os.O_WRONLY))
        reader.join(timeout=5)
    assert not hung, "read_regular_file blocked on a FIFO with no writer"
    assert outcome == [f"{fifo}: is a FIFO (named pipe), not a regular file; only regular files are read"]


@pytest.mark.parametrize("limit", [0, 5])
def test_a_file_is_read_whole_up_to_its_bound(tmp_path, limit):
    """The bound is inclusive: a file of exactly `max_bytes` bytes is read, one more is refused."""
    exact = tmp_path / "exact.json"
    exact.write_bytes(b"x" * limit)
    assert fileio.read_regular_file(exact, limit) == b"x" * limit
    exact.write_bytes(b"x" * (limit + 1))
    with pytest.raises(ValueError, match=f"file is {limit + 1} bytes, larger than the {limit} bytes allowed"):
        fileio.read_regular_file(exact, limit)
