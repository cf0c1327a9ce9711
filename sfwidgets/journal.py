"""The answer journal beside a family file, the writer's lock, and the save sequence.

- One writer per family file: the family holds an advisory ``fcntl.flock`` on the file itself
  for as long as it journals there (a save locks the new file before renaming it into place,
  and a lock taken on a file that was replaced meanwhile is dropped and taken again). Another
  process gets `FamilyLockedError` naming the file; it can open the family read-only. Within one
  process the family loaded or saved last takes the lock over, and the earlier object stops journaling (its answers are
  refused with `JournalError`), so two objects never interleave one journal.
- Every journal line is written unbuffered at a known offset and fsync'd before `append`
  returns. A write or fsync that fails (disk full, I/O error) is cut back off the file, so a
  refused answer never reaches the disk later (a buffered file would keep it and write it
  with the next flush).
- `save_family` writes the new journal (its base line) to a temporary file first, then the
  family file (atomic), then renames the journal into place. A failure before the rename of
  the family file leaves the old file and journal in use (the family keeps journaling where it
  did); a failure after it makes the family refuse answers until a save succeeds.
- Links and non-regular files are never written through (`fileio.check_write_target`).
"""

from __future__ import annotations

import json
import os
import stat
import tempfile
import warnings
import weakref
from pathlib import Path

from .fileio import check_regular_file, check_write_target, flock_exclusive, fsync_dir, write_all
from .persistence import (
    FamilyFile,
    FamilyFileError,
    base_digest,
    events_digest,
    file_digest,
    journal_lines,
    journal_path,
    write_family_file,
)

_NOFOLLOW = getattr(os, "O_NOFOLLOW", 0) | getattr(os, "O_CLOEXEC", 0)


class FamilyLockedError(FamilyFileError):
    """Another process writes this family file (it holds ``<file>.lock``)."""


class JournalError(OSError):
    """The family does not record answers here: opened read-only, taken over, or its journal failed."""


def _key(path: Path) -> str:
    return os.path.realpath(path)


class _Lock:
    """An exclusive flock on the family file itself, held while the descriptor is open."""

    def __init__(self, fd: int):
        self.fd = fd

    @classmethod
    def acquire(cls, path: Path) -> _Lock:
        """Lock the file now at `path`; FamilyLockedError if another process holds it."""
        for _ in range(100):
            fd = os.open(path, os.O_RDONLY | _NOFOLLOW)
            if not flock_exclusive(fd):
                os.close(fd)
                raise FamilyLockedError(
                    f"{path}: is open for writing in another process (it holds a lock on the file); close it there "
                    "first, or open it read-only here with Family.load(path, read_only=True)"
                )
            try:
                now = os.stat(path)
            except FileNotFoundError:
                now = None
            st = os.fstat(fd)
            if now is not None and (now.st_ino, now.st_dev) == (st.st_ino, st.st_dev):
                return cls(fd)
            os.close(fd)  # a save elsewhere replaced the file while we locked it: lock the new one
        raise FamilyLockedError(f"{path}: is being replaced again and again by another process; try again later")

    def release(self) -> None:
        if self.fd is not None:
            os.close(self.fd)  # closing the descriptor releases the flock
            self.fd = None

    def __del__(self):
        try:
            self.release()
        except Exception:  # noqa: BLE001 - interpreter shutdown
            pass


_WRITERS: weakref.WeakValueDictionary[str, Journal] = weakref.WeakValueDictionary()


def _lock_for(path: Path) -> tuple[_Lock, Journal | None]:
    """The lock of the file at `path`: the one an earlier writer of this process holds (returned
    beside it, to be taken over once the new writer is set up), or a new one."""
    holder = _WRITERS.get(_key(path))
    if holder is not None and holder.lock is not None:
        return holder.lock, holder
    return _Lock.acquire(path), None


def _take_over(holder: Journal | None, new: Journal) -> None:
    """Make `new` the writer of its file; an earlier writer of this process stops journaling."""
    if holder is not None and holder is not new:
        if holder.lock is new.lock:
            holder.lock = None  # handed over, not released
        holder.refuse(
            f"{holder.family_path}: was loaded or saved again by another Family object in this process, "
            "which journals there now; this one no longer records answers (so none is lost silently)"
        )
    _WRITERS[_key(new.family_path)] = new


class Journal:
    """Append-only answer journal of one family file; every line is fsync'd as written.

    Make one with `resume_journal` (after a load), `save_family` (a save) or `read_only_journal`.
    """

    def __init__(self, family_path: Path, fd: int | None, size: int, lock: _Lock | None, refusal: str | None = None):
        self.family_path = Path(family_path)
        self.path = journal_path(self.family_path)
        self._fd = fd
        self._size = size
        self.lock = lock
        self._refusal = refusal

    @property
    def writable(self) -> bool:
        return self._refusal is None and self._fd is not None

    def append(self, event: dict) -> None:
        """Write one event line and fsync it; on failure the file is cut back and JournalError/OSError raised."""
        if not self.writable:
            raise JournalError(self._refusal or f"{self.path}: the journal is closed")
        line = json.dumps(event, separators=(",", ":")).encode("utf-8") + b"\n"
        try:
            write_all(self._fd, line, self._size)
        except OSError as exc:
            try:
                os.ftruncate(self._fd, self._size)
                os.fsync(self._fd)
            except OSError as cut:
                self.refuse(
                    f"{self.path}: a failed write ({exc.strerror}) could not be cut back ({cut.strerror}); "
                    "answers are refused so the journal is not damaged: free the space and save again"
                )
            raise
        self._size += len(line)

    def refuse(self, reason: str) -> None:
        """Stop journaling: every later append raises JournalError(reason)."""
        self._refusal = reason
        self.close()

    def close(self) -> None:
        if self._fd is not None:
            os.close(self._fd)
            self._fd = None
        if self.lock is not None:
            self.lock.release()
            self.lock = None

    def __del__(self):
        try:
            self.close()
        except Exception:  # noqa: BLE001 - interpreter shutdown
            pass


def read_only_journal(path: Path, why: str) -> Journal:
    return Journal(
        path,
        None,
        0,
        None,
        refusal=f"{path}: {why}; answers here are not recorded, so they are refused "
        f"(save(path) to a writable file to go on answering)",
    )


def _new_journal_file(path: Path, digest: str) -> tuple[int, str, int]:
    """A temporary journal holding only its base line, fsync'd: (fd, its path, its size)."""
    folder = path.parent if str(path.parent) else Path(".")
    fd, tmp = tempfile.mkstemp(prefix=f".{journal_path(path).name}.", suffix=".tmp", dir=folder)
    line = json.dumps({"op": "base", "events_sha256": digest}, separators=(",", ":")).encode("utf-8") + b"\n"
    try:
        write_all(fd, line)
    except BaseException:
        os.close(fd)
        os.unlink(tmp)
        raise
    return fd, tmp, len(line)


def _install(path: Path, fd: int, tmp: str) -> None:
    """Rename a temporary journal into place (with the family file's permissions)."""
    try:
        if path.exists():
            os.chmod(tmp, stat.S_IMODE(path.stat().st_mode))
        os.replace(tmp, journal_path(path))
    except BaseException:
        os.close(fd)
        if os.path.exists(tmp):
            os.unlink(tmp)
        raise
    fsync_dir(path.parent if str(path.parent) else Path("."))


def lock_family(path: Path, read_only: bool = False):
    """The lock for loading `path` (None when read-only): FamilyLockedError if another process
    writes it; on a folder where nothing can be written, None and a warning (load read-only)."""
    try:
        check_regular_file(path, FamilyFileError)  # before a lock file is made beside it
    except FileNotFoundError:
        raise FileNotFoundError(f"no family file at {path}") from None
    if read_only:
        return None
    check_write_target(path, FamilyFileError)
    check_write_target(journal_path(path), FamilyFileError)
    try:
        return _lock_for(path)
    except OSError as exc:  # no lock file can be made: read-only folder, full disk, /proc
        warnings.warn(
            f"{path}: cannot write beside the file ({exc.strerror}); loaded read-only: answers are refused "
            "until you save to a writable place",
            stacklevel=3,
        )
        return None


def resume_journal(path: Path, locked) -> Journal:
    """The journal to go on with after a load (`locked` from `lock_family`, None: read-only).

    A torn last line is cut off first (so the next line does not join it); a journal that is
    missing, empty or belongs to an earlier history of the file is started afresh.
    """
    if locked is None:
        return read_only_journal(path, "opened read-only")
    lock, holder = locked
    jp = journal_path(path)
    digest = file_digest(path)
    lines, end, size = journal_lines(jp) if jp.exists() else ([], 0, 0)
    base = base_digest(lines[0]) if lines else None
    try:
        if lines and (base is None or base == digest):  # a journal without a base line predates them
            fd = os.open(jp, os.O_WRONLY | _NOFOLLOW)
            if end < size:
                os.ftruncate(fd, end)
            journal = Journal(path, fd, end, lock)
        else:
            fd, tmp, size = _new_journal_file(path, digest)
            _install(path, fd, tmp)
            journal = Journal(path, fd, size, lock)
    except OSError as exc:
        release_lock(locked)
        warnings.warn(
            f"{path}: cannot write its journal ({exc.strerror}); loaded read-only: answers are refused "
            "until you save to a writable place",
            stacklevel=3,
        )
        return read_only_journal(path, f"its journal cannot be written ({exc.strerror})")
    _take_over(holder, journal)
    return journal


def release_lock(locked) -> None:
    """Give back a lock taken by `lock_family` for a load that failed."""
    if locked is not None and locked[1] is None:
        locked[0].release()


def save_family(path: Path, data: FamilyFile, previous: Journal | None) -> Journal:
    """Write a family's `data` to `path` and start its journal (see `save_file`)."""
    path = Path(path)
    return save_file(path, events_digest(data.events), lambda: write_family_file(path, data, lock=True), previous)


def save_file(path: Path, digest: str, write, previous: Journal | None) -> Journal:
    """Write a file with `write()` (atomic; returns the new file's locked descriptor) and start its
    journal, whose base line is `digest`; returns the journal to use from now on.

    On failure `previous` is left as it was (it still journals for the file it belongs to),
    unless the family file was already replaced: then `previous` (now stale) refuses answers.
    """
    path = Path(path)
    check_write_target(path, FamilyFileError)
    check_write_target(journal_path(path), FamilyFileError)
    if previous is not None and previous.lock is not None and _key(previous.family_path) == _key(path):
        old_lock, holder = previous.lock, previous
    elif path.exists():
        old_lock, holder = _lock_for(path)  # FamilyLockedError when another process writes it
    else:
        old_lock, holder = None, None
    fresh = old_lock is not None and holder is None

    def give_back():
        if fresh:
            old_lock.release()

    try:
        fd, tmp, size = _new_journal_file(path, digest)
    except BaseException:
        give_back()
        raise
    try:
        lock = _Lock(write())  # the new file is locked before it is in place
    except BaseException:
        os.close(fd)
        os.unlink(tmp)
        give_back()
        raise
    give_back()  # the old file is gone; the new one is locked
    try:
        _install(path, fd, tmp)
    except BaseException as exc:
        lock.release()
        for stale in {id(j): j for j in (previous, holder) if j is not None}.values():
            stale.refuse(
                f"{path}: saved, but its journal could not be started ({exc}); answers are refused "
                "until a save succeeds"
            )
        raise
    journal = Journal(path, fd, size, lock)
    _take_over(holder, journal)
    if previous is not None and previous is not holder:
        previous.close()
    return journal
