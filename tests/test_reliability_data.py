"""Data loss and corruption of family files (issue #20): a full disk, a save that fails half way,
links and devices, two writers, families that save but would not load, unbounded reads."""

from __future__ import annotations

import contextlib
import errno
import gc
import json
import os
import stat
import subprocess
import sys
import tempfile
import textwrap
import warnings
from pathlib import Path

import numpy as np
import pytest

import sfwidgets as sf
from sfwidgets import persistence
from sfwidgets.journal import JournalError
from sfwidgets.persistence import FamilyFileError, journal_path
from test_family import oracle, triangle_family
from test_reliability_files import history, same_session

TESTS = Path(__file__).resolve().parent


@contextlib.contextmanager
def small_tmpfs(size: str = "64k", inodes: int | None = None):
    """A tmpfs of `size` (and `inodes`) mounted on a new folder; skips where mounting is not allowed."""
    if not hasattr(os, "geteuid") or os.geteuid() != 0:
        pytest.skip("mounting a small tmpfs needs root (it is how a full disk is made for real)")
    folder = Path(tempfile.mkdtemp(prefix="sfw-tmpfs-"))
    opts = f"size={size}" + (f",nr_inodes={inodes}" if inodes else "")
    got = subprocess.run(["mount", "-t", "tmpfs", "-o", opts, "tmpfs", str(folder)], capture_output=True, text=True)
    if got.returncode != 0:
        folder.rmdir()
        pytest.skip(f"cannot mount a tmpfs here ({got.stderr.strip()})")
    try:
        yield folder
    finally:
        gc.collect()  # close the journals and locks of families still alive, so the folder can be unmounted
        subprocess.run(["umount", "-l", str(folder)], check=False)
        folder.rmdir()


def fill_disk(folder: Path) -> Path:
    """Write a file until the disk is full; returns it (delete it to free the space)."""
    filler = folder / "filler"
    fd = os.open(filler, os.O_WRONLY | os.O_CREAT)
    try:
        for size in (1 << 16, 4096, 512, 64, 1):
            with contextlib.suppress(OSError):
                while True:
                    os.write(fd, b"x" * size)
    finally:
        os.close(fd)
    return filler


def fill_inodes(folder: Path, leave: int = 0) -> list[Path]:
    """Create empty files until no inode is left, then delete `leave` of them."""
    made = []
    while True:
        try:
            p = folder / f"inode{len(made)}"
            p.touch()
            made.append(p)
        except OSError as exc:
            assert exc.errno == errno.ENOSPC
            break
    for p in made[len(made) - leave :]:
        p.unlink()
    return made[: len(made) - leave]


def undo_agrees_step_by_step(loaded, expected_history) -> None:
    """Undo walks back through exactly `expected_history` (the one in memory before the reload)."""
    hist = list(expected_history)
    while hist:
        assert loaded.undo() == hist.pop()
        assert history(loaded) == hist
    assert loaded.undo() is None


# ---------------------------------------------------------------------------- 1. disk full
def test_disk_full_never_resurrects_a_refused_answer():
    """Answer until ENOSPC, retry once, free the space, answer the same question the other way,
    reload: only acknowledged answers come back, in the same history, and undo agrees."""
    with small_tmpfs("64k") as mnt:
        fam = triangle_family(seed=2)
        path = fam.save(mnt / "fam.json")
        filler = fill_disk(mnt)
        refused = None
        for _ in range(5000):
            q = fam.pending
            try:
                fam.answer(q.id, oracle(q.drawing))
            except OSError as exc:
                assert exc.errno == errno.ENOSPC
                refused = q
                break
        assert refused is not None, "the disk never filled up"
        before = history(fam)
        with pytest.raises(OSError):
            fam.answer(refused.id, oracle(refused.drawing))  # retry once
        assert history(fam) == before
        filler.unlink()
        fam.answer(refused.id, not oracle(refused.drawing))  # the same question, the other way
        fam.classify_with(oracle, budget=3)
        fam.undo()
        expected = history(fam)
        loaded = sf.Family.load(path)
        same_session(loaded, fam)
        assert history(loaded).count((refused.id, oracle(refused.drawing))) == before.count(
            (refused.id, oracle(refused.drawing))
        )
        undo_agrees_step_by_step(loaded, expected)


# ---------------------------------------------------------------------------- 2. a failed save
def test_a_failed_save_keeps_journaling_where_it_did():
    """A save that fails (no inode for the new files, or no space) leaves the family journaling
    beside its old file: later answers are on disk and a reload matches memory."""
    with small_tmpfs("64k", inodes=24) as mnt:
        fam = triangle_family(seed=2)
        fam.classify_with(oracle, budget=4)
        path = fam.save(mnt / "a.json")
        fam.classify_with(oracle, budget=2)
        kept = fill_inodes(mnt, leave=1)  # one inode: the new family file fits, its journal does not
        with pytest.raises(OSError):
            fam.save(mnt / "b.json")
        assert fam.path == path
        fam.classify_with(oracle, budget=3)  # was: ValueError: write to closed file, counted in memory only
        fam.undo()
        for p in kept:
            p.unlink()
        filler = fill_disk(mnt)  # now no space: the new file does not fit
        with pytest.raises(OSError):
            fam.save(mnt / "c.json")
        filler.unlink()
        fam.classify_with(oracle, budget=2)
        expected = history(fam)
        loaded = sf.Family.load(path)
        same_session(loaded, fam)
        undo_agrees_step_by_step(loaded, expected)


# ---------------------------------------------------------------------------- 3. links and devices
def test_save_never_writes_through_a_link_or_over_a_device(tmp_path):
    fam = triangle_family(seed=2)
    fam.classify_with(oracle, budget=3)
    notes = tmp_path / "notes.txt"
    notes.write_text("my notes")
    journal_link = tmp_path / "fam.json.journal"
    journal_link.symlink_to(notes)
    with pytest.raises(FamilyFileError, match=r"fam\.json\.journal: is a symbolic link .*does not write through"):
        fam.save(tmp_path / "fam.json")
    assert notes.read_text() == "my notes" and journal_link.is_symlink()
    assert not (tmp_path / "fam.json").exists()

    link = tmp_path / "link.json"
    link.symlink_to(notes)
    with pytest.raises(FamilyFileError, match=r"link\.json: is a symbolic link"):
        fam.save(link)
    assert link.is_symlink() and notes.read_text() == "my notes"
    assert not journal_path(link).exists()

    fifo = tmp_path / "fifo.json"
    os.mkfifo(fifo)
    with pytest.raises(FamilyFileError, match=r"fifo\.json: is a FIFO \(named pipe\), not a regular file"):
        fam.save(fifo)
    assert stat.S_ISFIFO(os.lstat(fifo).st_mode)
    try:
        os.mknod(tmp_path / "null", stat.S_IFCHR | 0o666, os.makedev(1, 3))  # a /dev/null of our own
    except PermissionError:
        pass
    else:
        with pytest.raises(FamilyFileError, match=r"null: is a character device, not a regular file"):
            fam.save(tmp_path / "null")
        assert stat.S_ISCHR(os.lstat(tmp_path / "null").st_mode)
    fam.save(tmp_path / "real.json")  # and a plain file is written as ever
    same_session(sf.Family.load(tmp_path / "real.json", read_only=True), fam)


# ---------------------------------------------------------------------------- 4. two writers
OTHER_PROCESS = textwrap.dedent("""
    import json, sys, warnings
    sys.path.insert(0, {tests!r})
    import sfwidgets as sf
    out = {{}}
    try:
        sf.Family.load({path!r})
        out["writer"] = "loaded"
    except Exception as exc:
        out["writer"] = type(exc).__name__ + ": " + str(exc)
    try:
        from test_family import triangle_family
        triangle_family().save({path!r})
        out["save"] = "saved"
    except Exception as exc:
        out["save"] = type(exc).__name__ + ": " + str(exc)
    try:
        fam = sf.Family.load({path!r}, read_only=True)
        out["answers"] = [list(a) for a in fam.answers]
        fam.answer(fam.pending.id, True)
        out["answer"] = "accepted"
    except Exception as exc:
        out["answer"] = type(exc).__name__ + ": " + str(exc)
    print(json.dumps(out))
""")


def run_other_process(path: Path) -> dict:
    code = OTHER_PROCESS.format(tests=str(TESTS), path=str(path))
    got = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=120)
    assert got.returncode == 0, got.stderr
    return json.loads(got.stdout.splitlines()[-1])


def test_svg_writers_write_atomically_and_never_through_a_link(tmp_path, monkeypatch):
    """Drawing.save_svg, SVGFigure.save and the HTML export share fileio.atomic_write: a link is
    refused and left as it was, and a write that fails midway leaves the old file whole."""
    from sfwidgets import fileio
    from sfwidgets.figures import strip
    from sfwidgets.widgets.html_export import _write_page

    drawing = sf.examples.load("hands").drawings[0]
    notes = tmp_path / "notes.txt"
    notes.write_text("my notes")
    writers = {
        "drawing": lambda p: drawing.save_svg(p),
        "figure": lambda p: strip([drawing], cell=60).save(p),
        "page": lambda p: _write_page("<html></html>", p, "page"),
    }
    for name, write in writers.items():
        link = tmp_path / f"{name}-link.svg"
        link.symlink_to(notes)
        with pytest.raises(OSError, match="symbolic link"):
            write(link)
        assert link.is_symlink() and notes.read_text() == "my notes", name

        target = tmp_path / f"{name}.svg"
        target.write_text("the old file")

        def fail(*args, **kwargs):
            raise OSError(errno.ENOSPC, "No space left on device")

        with monkeypatch.context() as m:
            m.setattr(fileio, "write_all", fail)
            with pytest.raises(OSError):
                write(target)
        assert target.read_text() == "the old file", name
        assert [p.name for p in tmp_path.iterdir() if p.name.endswith(".tmp")] == [], name
        write(target)
        assert target.read_text() != "the old file", name


def test_a_second_process_cannot_write_the_family_but_can_read_it(tmp_path):
    fam = triangle_family(seed=2)
    fam.classify_with(oracle, budget=4)
    path = fam.save(tmp_path / "fam.json")
    fam.classify_with(oracle, budget=2)
    other = run_other_process(path)
    assert other["writer"].startswith("FamilyLockedError: ") and str(path) in other["writer"]
    assert "is open for writing in another process" in other["writer"] and "read_only=True" in other["writer"]
    assert other["save"].startswith("FamilyLockedError: ") and str(path) in other["save"]
    assert other["answer"].startswith("JournalError: ") and "opened read-only" in other["answer"]
    assert [tuple(a) for a in other["answers"]] == fam.answers  # the read-only copy sees the journal too
    fam.classify_with(oracle, budget=2)  # the writer goes on, alone: nothing of it was lost
    same_session(sf.Family.load(path, read_only=True), fam)
    fam.close()  # releases the lock
    assert run_other_process(path)["writer"] == "loaded"
    with pytest.raises(JournalError, match="closed with close"):
        fam.answer(fam.pending.id, True)
    fam.save(path)  # takes it again
    assert run_other_process(path)["writer"].startswith("FamilyLockedError")
    del fam
    gc.collect()  # a family's lock is released with it too
    assert run_other_process(path)["writer"] == "loaded"


def test_a_family_loaded_again_in_this_process_takes_the_journal_over(tmp_path):
    fam = triangle_family(seed=2)
    fam.classify_with(oracle, budget=4)
    path = fam.save(tmp_path / "fam.json")
    again = sf.Family.load(path)
    with pytest.raises(JournalError, match="loaded or saved again by another Family object"):
        fam.answer(fam.pending.id, True)
    with pytest.raises(JournalError):
        fam.undo()
    assert fam.read_only and not again.read_only
    again.classify_with(oracle, budget=3)
    again.undo()
    expected = history(again)
    with warnings.catch_warnings():
        warnings.simplefilter("error")  # no misleading "undo does not match" or damaged journal
        undo_agrees_step_by_step(sf.Family.load(path), expected)


def test_loading_from_a_read_only_place_works_read_only():
    with small_tmpfs("1m") as mnt:
        fam = triangle_family(seed=2)
        fam.classify_with(oracle, budget=4)
        path = fam.save(mnt / "fam.json")
        fam.classify_with(oracle, budget=2)
        expected = fam.answers
        del fam
        gc.collect()
        got = subprocess.run(["mount", "-o", "remount,ro", str(mnt)], capture_output=True, text=True)
        if got.returncode != 0:
            pytest.skip(f"cannot remount read-only ({got.stderr.strip()})")
        with pytest.warns(UserWarning, match="loaded read-only"):
            loaded = sf.Family.load(path)
        assert loaded.answers == expected and loaded.read_only
        with pytest.raises(JournalError, match="save\\(path\\) to a writable file"):
            loaded.answer(loaded.pending.id, True)
        assert loaded.answers == expected
        quiet = sf.Family.load(path, read_only=True)  # asked for: no warning
        assert quiet.answers == expected


# ---------------------------------------------------------------------------- 5. what saves, loads
def test_families_that_construct_also_save_and_load(tmp_path):
    tri = triangle_family()
    d = tri.drawings[0]
    for bad, where in (
        ({"stroke": None}, "None"),
        ({"stroke-width": True}, "True"),
        ({"fill": {"a": 1}}, "'a'"),
        ({"opacity": float("nan")}, "nan"),
        ({3: "red"}, "3"),
    ):
        with pytest.raises(ValueError, match=f"curve 0: style should map names to strings or numbers, got .*{where}"):
            sf.Drawing(d.curves, closed=d.closed, style=[bad] + d.style[1:])
    with pytest.raises(ValueError, match="names should be 3 strings, one per drawing"):
        sf.Family(tri.drawings, names=[1, 2, 3])
    with pytest.raises(ValueError, match="names should be 3 strings"):
        sf.Family(tri.drawings, names=["a", "b"])
    # numpy numbers (what arithmetic on styles gives) are kept as plain numbers: they save and load
    styled = [
        dd.__class__(
            dd.curves,
            closed=dd.closed,
            style=[{**s, "stroke-width": np.float32(1.5), "opacity": np.int64(1)} for s in dd.style],
        )
        for dd in tri.drawings
    ]
    fam = sf.Family(styled, names=("one", "two", "three"))
    fam.save(tmp_path / "fam.json")
    loaded = sf.Family.load(tmp_path / "fam.json", read_only=True)
    assert loaded.drawings == fam.drawings and loaded.names == ["one", "two", "three"]


# ---------------------------------------------------------------------------- 12. unbounded reads
REFUSALS = textwrap.dedent("""
    import json, resource, sys, time, warnings
    resource.setrlimit(resource.RLIMIT_AS, (3 << 29, 3 << 29))  # a runaway read fails here, not the machine
    import sfwidgets as sf
    path = sys.argv[1]
    Family = sf.Family  # imported before the clock starts
    base = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss
    t = time.perf_counter()
    try:
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")
            Family.load(path, read_only=True) if len(sys.argv) > 2 else Family.load(path)
        out = "loaded"
    except Exception as exc:
        out = type(exc).__name__ + ": " + str(exc)
    print(json.dumps({"out": out, "ms": 1000 * (time.perf_counter() - t),
                      "peak_mib": (resource.getrusage(resource.RUSAGE_SELF).ru_maxrss - base) / 1024}))
""")


def refuse_in_a_process(path, *extra) -> dict:
    try:
        got = subprocess.run(
            [sys.executable, "-c", REFUSALS, str(path), *extra], capture_output=True, text=True, timeout=60
        )
    except subprocess.TimeoutExpired:
        pytest.fail(f"Family.load({path}) did not return within 60 s (it blocks or reads without bound)")
    assert got.returncode == 0, got.stderr[-2000:]
    return json.loads(got.stdout.splitlines()[-1])


@pytest.mark.timeout(300)
def test_load_reads_only_regular_files_with_a_bound(tmp_path):
    fifo = tmp_path / "fifo.json"
    os.mkfifo(fifo)
    fam = triangle_family(seed=2)
    fam.classify_with(oracle, budget=3)
    good = fam.save(tmp_path / "fam.json")
    del fam
    gc.collect()
    journal_path(good).unlink()
    os.mkfifo(journal_path(good))  # a FIFO where the journal should be
    cases = [
        ("/dev/zero", (), "is a character device, not a regular file; only regular files are read"),
        (fifo, (), "is a FIFO (named pipe), not a regular file"),
        (tmp_path, (), "is a folder"),
        (good, (), "fam.json.journal: is a FIFO (named pipe), not a regular file"),
        (good, ("read-only",), "fam.json.journal: is a FIFO (named pipe), not a regular file"),
    ]
    for path, extra, message in cases:
        got = refuse_in_a_process(path, *extra)
        assert got["out"].startswith("FamilyFileError: ") and message in got["out"], got
        print(f"\nrefused {path} {' '.join(extra)}: {got['ms']:.1f} ms, peak RSS +{got['peak_mib']:.1f} MiB")


def test_a_file_that_holds_more_than_it_says_is_cut_at_the_bound(monkeypatch):
    """/proc files say they are 0 bytes long: the size check alone lets them through."""
    monkeypatch.setattr(persistence, "MAX_FILE_BYTES", 100)
    with pytest.raises(FamilyFileError, match=r"/proc/self/maps: file holds more than the 100 bytes allowed"):
        sf.Family.load("/proc/self/maps")
