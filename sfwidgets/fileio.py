"""Safe file access shared by every reader and writer of the package (no sfwidgets imports).

- `read_regular_file`: the bytes of a regular file, read with a bound. A FIFO, a device
  (``/dev/zero``), a socket or a folder is refused before any byte is read (opening a FIFO
  does not block: O_NONBLOCK), and a file that grows past the bound while it is read is
  refused too (the size check alone is bypassed by files whose size is not known, such as
  those under /proc).
- `check_write_target`: refuses to write through a symbolic link or over anything that is
  not a regular file (``/dev/null``), so a save never truncates or replaces what a link
  points to.
- `atomic_write`: temporary file in the same folder, fsync, rename over the target, fsync
  the folder; keeps an existing file's permissions.

Errors are raised as the caller's own error class (``error=``), with the file named.
"""

from __future__ import annotations

import os
import stat
import tempfile
from pathlib import Path

try:
    import fcntl
except ImportError:  # pragma: no cover - not POSIX: nothing is locked (see docs/reliability.md)
    fcntl = None  # type: ignore[assignment]

_KINDS = (
    (stat.S_ISDIR, "a folder"),
    (stat.S_ISFIFO, "a FIFO (named pipe)"),
    (stat.S_ISCHR, "a character device"),
    (stat.S_ISBLK, "a block device"),
    (stat.S_ISSOCK, "a socket"),
    (stat.S_ISLNK, "a symbolic link"),
)


def file_kind(mode: int) -> str:
    """What a non-regular file is, in words ("a FIFO (named pipe)", "a character device", ...)."""
    return next((word for test, word in _KINDS if test(mode)), "not a regular file")


def _not_regular(path, mode: int) -> str:
    return f"{path}: is {file_kind(mode)}, not a regular file; only regular files are read"


def check_regular_file(path, error: type[Exception] = ValueError) -> None:
    """Raise FileNotFoundError, or `error` naming the file when `path` (links followed) is not a regular file."""
    st = os.stat(path)
    if not stat.S_ISREG(st.st_mode):
        raise error(_not_regular(path, st.st_mode))


def read_regular_file(path, max_bytes: int, error: type[Exception] = ValueError) -> bytes:
    """The bytes of the regular file at `path` (links are followed), at most `max_bytes` of them.

    Raises FileNotFoundError when nothing is there, and `error` naming the file when it is not
    a regular file or holds more than `max_bytes` bytes (checked before reading and while reading).
    """
    path = Path(path)
    try:
        fd = os.open(path, os.O_RDONLY | getattr(os, "O_NONBLOCK", 0) | getattr(os, "O_NOCTTY", 0))
    except IsADirectoryError:
        raise error(f"{path}: is a folder, not a file") from None
    try:
        st = os.fstat(fd)
        if not stat.S_ISREG(st.st_mode):
            raise error(_not_regular(path, st.st_mode))
        if st.st_size > max_bytes:
            raise error(f"{path}: file is {st.st_size} bytes, larger than the {max_bytes} bytes allowed")
        chunks, total = [], 0
        while True:
            chunk = os.read(fd, min(max_bytes + 1 - total, 1 << 24))
            if not chunk:
                break
            chunks.append(chunk)
            total += len(chunk)
            if total > max_bytes:
                raise error(f"{path}: file holds more than the {max_bytes} bytes allowed (it grew while read)")
        return b"".join(chunks)
    finally:
        os.close(fd)


def check_write_target(path, error: type[Exception] = ValueError) -> None:
    """Refuse to write `path` when it is a symbolic link or exists and is not a regular file.

    Writing through a link would replace or truncate the file it points to (a user's notes, a
    device): sfwidgets writes only the regular file it is given. Pass `os.path.realpath(path)`
    to write where a link points, deliberately.
    """
    path = Path(path)
    try:
        st = os.lstat(path)
    except FileNotFoundError:
        return
    if stat.S_ISLNK(st.st_mode):
        raise error(
            f"{path}: is a symbolic link (to {os.readlink(path)}); sfwidgets does not write through links: "
            f"save to the real path ({os.path.realpath(path)}) if that is what you mean"
        )
    if not stat.S_ISREG(st.st_mode):
        raise error(f"{path}: is {file_kind(st.st_mode)}, not a regular file; sfwidgets writes only regular files")


def fsync_dir(folder) -> None:
    """Make a rename or a new file in `folder` durable (POSIX); a no-op where folders cannot be opened."""
    try:
        fd = os.open(folder, os.O_RDONLY | getattr(os, "O_DIRECTORY", 0))
    except OSError:
        return
    try:
        os.fsync(fd)
    except OSError:
        pass
    finally:
        os.close(fd)


def atomic_write(path, data: bytes, error: type[Exception] = ValueError, lock: bool = False) -> int | None:
    """Write `data` to `path` atomically: a kill at any moment leaves the old file or the new one.

    A temporary ``.<name>.*.tmp`` file in the same folder is written, fsync'd and renamed over
    the target, then the folder is fsync'd (the rename survives a power cut). An existing file's
    permissions are kept. Links and non-regular targets are refused (`check_write_target`).
    With ``lock=True`` the new file is flock'ed before the rename and its descriptor returned,
    held open (the lock lasts until it is closed): no other process can lock it in between.
    """
    path = Path(path)
    check_write_target(path, error)
    folder = path.parent if str(path.parent) else Path(".")
    fd, tmp = tempfile.mkstemp(prefix=f".{path.name}.", suffix=".tmp", dir=folder)
    try:
        write_all(fd, data)
        if lock:
            flock_exclusive(fd)
        if path.exists():
            os.chmod(tmp, stat.S_IMODE(path.stat().st_mode))
        os.replace(tmp, path)
    except BaseException:
        os.close(fd)
        if os.path.exists(tmp):
            os.unlink(tmp)
        raise
    fsync_dir(folder)
    if lock:
        return fd
    os.close(fd)
    return None


def write_all(fd: int, data: bytes, offset: int | None = None) -> None:
    """Write all of `data` to the open file `fd` (at `offset` when given) and fsync it: os.write
    may write less than it is given."""
    done = 0
    while done < len(data):
        done += os.write(fd, data[done:]) if offset is None else os.pwrite(fd, data[done:], offset + done)
    os.fsync(fd)


def flock_exclusive(fd: int) -> bool:
    """Take an exclusive advisory lock on an open file without waiting; False if another holds it.

    Where flock does not exist (not POSIX) nothing is locked and True is returned.
    """
    if fcntl is None:  # pragma: no cover
        return True
    try:
        fcntl.flock(fd, fcntl.LOCK_EX | fcntl.LOCK_NB)
    except BlockingIOError:
        return False
    return True
