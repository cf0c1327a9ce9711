"""Journal and save behaviour that mutation testing found unchecked (scripts/mutation.sh journal
fileio): temporary files only in the family's own folder, none left when a write fails."""

from __future__ import annotations

import errno
import gc
import os
import re
import subprocess
import tempfile

import pytest

import sfwidgets as sf
import sfwidgets.fileio
import sfwidgets.journal
from sfwidgets.journal import JournalError
from sfwidgets.persistence import FamilyFileError, journal_path
from test_family import oracle, triangle_family
from test_reliability_data import fill_disk, small_tmpfs


def test_saving_and_journalling_need_no_system_temporary_folder(tmp_path, monkeypatch):
    """The new file and journal are written next to the family and renamed into place (a rename is
    atomic only within one file system): a missing system temporary folder (TMPDIR) is no obstacle."""
    monkeypatch.setattr(tempfile, "tempdir", str(tmp_path / "no-such-tmp"))
    folder = tmp_path / "work"
    folder.mkdir()
    fam = triangle_family(seed=2)
    fam.classify_with(oracle, budget=4)
    path = fam.save(folder / "fam.json")
    fam.classify_with(oracle, budget=2)
    fam.save(path)  # a second save replaces both the file and its journal
    fam.classify_with(oracle, budget=1)
    assert sorted(p.name for p in folder.iterdir()) == ["fam.json", "fam.json.journal"]
    assert sf.Family.load(path).answers == fam.answers
    assert not (tmp_path / "no-such-tmp").exists()


@pytest.mark.parametrize("module", [sfwidgets.journal, sfwidgets.fileio])
def test_a_full_disk_during_a_save_leaves_no_temporary_file(tmp_path, monkeypatch, module):
    """The disk fills up while the new journal's base line (journal) or the file itself (fileio) is
    written: the save fails with the OSError, no temporary file is left in the folder and later
    answers are still journalled."""
    fam = triangle_family(seed=2)
    fam.classify_with(oracle, budget=4)
    path = fam.save(tmp_path / "fam.json")
    before = sorted(p.name for p in tmp_path.iterdir())

    def full(fd, data):
        raise OSError(errno.ENOSPC, "No space left on device")

    monkeypatch.setattr(module, "write_all", full)
    with pytest.raises(OSError, match="No space left"):
        fam.save(path)
    monkeypatch.undo()
    assert sorted(p.name for p in tmp_path.iterdir()) == before
    assert journal_path(path).exists()
    fam.classify_with(oracle, budget=1)  # the old journal still takes the answers after the failed save
    assert sf.Family.load(path).answers == fam.answers


def test_a_journal_that_cannot_be_started_warns_at_the_users_load(tmp_path):
    """Loading on a full disk where the journal must be started afresh: loaded read-only, with a
    warning that points at the caller's line (not at sfwidgets' internals)."""
    with small_tmpfs("256k") as mnt:
        fam = triangle_family(seed=2)
        fam.classify_with(oracle, budget=4)
        path = fam.save(mnt / "fam.json")
        expected = fam.answers
        del fam
        gc.collect()
        journal_path(path).unlink()  # so the load must write a new journal's base line
        fill_disk(mnt)
        with pytest.warns(UserWarning, match="cannot write its journal") as caught:
            loaded = sf.Family.load(path)
        assert caught[0].filename == __file__
        assert loaded.read_only and loaded.answers == expected
        del loaded


def test_a_new_family_saved_over_a_file_another_one_journals_takes_it_over(tmp_path):
    """Family b (never saved) saves over the file family a journals: b journals there from then on,
    a refuses answers instead of writing into b's journal."""
    a = triangle_family(seed=2)
    a.classify_with(oracle, budget=4)
    path = a.save(tmp_path / "fam.json")
    b = triangle_family(seed=3)
    b.classify_with(oracle, budget=2)
    b.save(path)
    b.classify_with(oracle, budget=1)
    with pytest.raises(sf.JournalError, match="another Family object in this process"):
        a.answer(a.pending.id, True)
    assert sf.Family.load(path).answers == b.answers


def test_loading_through_a_link_is_refused_unless_read_only(tmp_path):
    """A load would journal (write) beside the file, so a link is refused as a save refuses it,
    with the real path to use; read-only, nothing is written and the link is followed."""
    fam = triangle_family(seed=2)
    fam.classify_with(oracle, budget=4)
    path = fam.save(tmp_path / "fam.json")
    expected = fam.answers
    del fam
    gc.collect()
    link = tmp_path / "link.json"
    link.symlink_to(path)
    with pytest.raises(
        FamilyFileError, match=rf"link\.json: is a symbolic link .*save to the real path \({re.escape(str(path))}\)"
    ):
        sf.Family.load(link)
    assert sf.Family.load(link, read_only=True).answers == expected


def test_loading_from_a_read_only_place_warns_at_the_users_load():
    with small_tmpfs("1m") as mnt:
        fam = triangle_family(seed=2)
        fam.classify_with(oracle, budget=4)
        path = fam.save(mnt / "fam.json")
        del fam
        gc.collect()
        got = subprocess.run(["mount", "-o", "remount,ro", str(mnt)], capture_output=True, text=True, check=False)
        if got.returncode != 0:
            pytest.skip(f"cannot remount read-only ({got.stderr.strip()})")
        with pytest.warns(UserWarning, match="loaded read-only") as caught:
            loaded = sf.Family.load(path)
        assert caught[0].filename == __file__ and loaded.read_only
        del loaded


def test_answers_only_in_the_journal_survive_two_loads(tmp_path):
    """A load replays the journal and goes on writing it (its base line names this file), so the
    answers given after the last save are still there at the next load, and the one after.
    Kills resume_journal__mutmut_25 (`and` for `or`: every load started a fresh journal, and the
    second load lost the answers the first had replayed)."""
    fam = triangle_family(seed=2)
    fam.classify_with(oracle, budget=4)
    path = fam.save(tmp_path / "fam.json")
    fam.classify_with(oracle, budget=2)  # journalled, not saved
    answers = fam.answers
    del fam
    gc.collect()
    for _ in range(2):
        again = sf.Family.load(path)
        assert again.answers == answers
        del again
        gc.collect()


def test_a_folder_or_a_fifo_is_refused_as_a_family_file_error(tmp_path):
    """In process (test_reliability_data checks the messages in a child process): the refusal is
    the package's FamilyFileError, which callers catch. Kills lock_family__mutmut_5 (a plain
    ValueError)."""
    fifo = tmp_path / "pipe.json"
    os.mkfifo(fifo)
    for path, kind in ((fifo, "a FIFO \\(named pipe\\)"), (tmp_path, "a folder")):
        with pytest.raises(FamilyFileError, match=f"is {kind}, not a regular file"):
            sf.Family.load(path)


def test_temporary_files_are_named_as_documented(tmp_path, monkeypatch):
    """While a save writes, the new file and the new journal are temporary `.<name>.*.tmp` files
    in the family's folder (docs/reliability.md: the stray file a kill may leave, safe to delete).
    Kills _new_journal_file__mutmut_15 (suffix `XX.tmpXX`)."""
    fam = triangle_family(seed=2)
    fam.classify_with(oracle, budget=2)
    seen = []
    for module in (sfwidgets.journal, sfwidgets.fileio):
        real = module.write_all

        def spy(fd, data, *args, real=real):
            seen.extend(p.name for p in tmp_path.iterdir() if p.name.startswith("."))
            return real(fd, data, *args)

        monkeypatch.setattr(module, "write_all", spy)
    fam.save(tmp_path / "fam.json")
    assert {re.sub(r"\.[^.]+\.tmp$", ".*.tmp", name) for name in seen} == {".fam.json.*.tmp", ".fam.json.journal.*.tmp"}


def test_a_file_replaced_while_it_is_locked_is_locked_again(tmp_path, monkeypatch):
    """Another process's save renames a new file over the family between our open and our lock:
    the lock then holds the old inode, so the load locks the file now at the path instead, and
    loads it. (The replacement is real; only its moment is forced, at the first lock.) Kills
    the inode check dropped (planted by hand: the lock stayed on the replaced file) and
    _Lock.acquire__mutmut_25 (`os.close(None)`: a TypeError instead of the second try)."""
    fam = triangle_family(seed=2)
    fam.classify_with(oracle, budget=3)
    path = fam.save(tmp_path / "fam.json")
    answers = fam.answers
    del fam
    gc.collect()
    real = sfwidgets.journal.flock_exclusive
    replaced = []

    def replace_first(fd):
        if not replaced:
            copy = tmp_path / "copy.json"
            copy.write_bytes(path.read_bytes())
            os.replace(copy, path)  # a new inode at the path, same content
            replaced.append(True)
        return real(fd)

    monkeypatch.setattr(sfwidgets.journal, "flock_exclusive", replace_first)
    again = sf.Family.load(path)
    assert replaced and again.answers == answers
    fd = os.open(path, os.O_RDONLY)  # the lock is on the file now at the path: no one else gets it
    try:
        assert not real(fd)
    finally:
        os.close(fd)


def test_a_journal_that_cannot_be_installed_after_the_save_refuses_answers_until_a_save(tmp_path, monkeypatch):
    """The new file is in place but renaming its new journal into place fails (a full disk): the
    old journal belongs to a file that is gone, so answers are refused, with a message that says
    until when, and a later save that succeeds takes them again. Kills save_file__mutmut_45 (the
    message's "until a save succeeds")."""
    fam = triangle_family(seed=2)
    fam.classify_with(oracle, budget=3)
    path = fam.save(tmp_path / "fam.json")

    def full(path, fd, tmp):
        os.close(fd)
        os.unlink(tmp)
        raise OSError(errno.ENOSPC, "No space left on device")

    monkeypatch.setattr(sfwidgets.journal, "_install", full)
    with pytest.raises(OSError, match="No space left"):
        fam.save(path)
    monkeypatch.undo()
    with pytest.raises(
        JournalError, match=r"saved, but its journal could not be started .*answers are refused until a save succeeds"
    ):
        fam.classify_with(oracle, budget=1)
    fam.save(path)
    fam.classify_with(oracle, budget=1)
    assert sf.Family.load(path).answers == fam.answers


def test_a_save_makes_its_renames_durable_in_the_familys_folder(tmp_path, monkeypatch):
    """A rename is durable (survives a power cut) once its folder is fsync'd: both renames of a
    save, the file's and the journal's, fsync the family's folder, not the current directory.
    Kills _install__mutmut_15 (the journal's rename fsync'd `.` instead)."""
    fam = triangle_family(seed=2)
    fam.classify_with(oracle, budget=2)
    folder = tmp_path / "work"
    folder.mkdir()
    synced = []
    for module in (sfwidgets.journal, sfwidgets.fileio):
        real = module.fsync_dir

        def spy(where, real=real):
            synced.append(os.path.realpath(where))
            return real(where)

        monkeypatch.setattr(module, "fsync_dir", spy)
    monkeypatch.chdir(tmp_path)
    fam.save(folder / "fam.json")
    assert synced == [str(folder.resolve())] * 2


def test_a_family_that_lost_its_file_takes_it_back_by_saving_again(tmp_path):
    """a saves, b saves over a's file (b journals there, a refuses), then a saves there again:
    now a journals and b refuses, and the file holds a's answers. Kills save_file__mutmut_15
    (`previous.lock is None`: a's second save reused its own lost place without taking the
    file over, so b went on journalling into a journal that was no longer the file's)."""
    a = triangle_family(seed=2)
    a.classify_with(oracle, budget=4)
    path = a.save(tmp_path / "fam.json")
    b = triangle_family(seed=3)
    b.classify_with(oracle, budget=2)
    b.save(path)
    a.save(path)
    a.classify_with(oracle, budget=1)
    with pytest.raises(sf.JournalError, match="another Family object in this process"):
        b.answer(b.pending.id, True)
    assert sf.Family.load(path).answers == a.answers
