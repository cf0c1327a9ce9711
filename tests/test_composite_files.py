"""UnionFamily and ProductFamily save and load (issue #20, item 15): the family file's guarantees:
a journal of every answer, crash safety, locking and validation."""

from __future__ import annotations

import contextlib
import json
import re
import signal
import subprocess
import sys
import textwrap
import time
import warnings
from pathlib import Path

import numpy as np
import pytest

import sfwidgets as sf
from sfwidgets.composite.product import ProductFamily
from sfwidgets.composite.union import UnionFamily
from sfwidgets.journal import JournalError
from sfwidgets.persistence import FamilyFileError, journal_path
from test_product import EYE_RULE, EYES, MOUTH_RULE, MOUTHS
from test_union import DRAWINGS, LEVEL, RULE, SUBSETS

TESTS = Path(__file__).resolve().parent


def union_session():
    return UnionFamily(
        DRAWINGS, subsets=SUBSETS, max_level=LEVEL, oracle=RULE.check, names=[f"fish {i}" for i in range(9)]
    )


def product_session():
    return ProductFamily(
        [sf.Family(EYES, oracle=EYE_RULE.check, max_level=3), sf.Family(MOUTHS, oracle=MOUTH_RULE.check, max_level=3)],
        names=["eyes", "mouth"],
    )


def state(c) -> tuple:
    """Everything a session's future depends on: every member's full history, the composite's
    history (what undo takes back), whose turn it is, the next question."""
    return (
        [[tuple(e) for e in f.to_file_data().events] for f in c.families],
        [list(g) for g in c._history],
        c._turn,
        c.pending and c.pending.id,
        c.answers,
    )


def steps(c, n: int, seed: int) -> None:
    """n steps of a session: answers through the composite, undos, and direct answers to a member."""
    rng = np.random.default_rng(seed)
    for _ in range(n):
        r = rng.random()
        if r < 0.2 and c._history:
            try:
                c.undo()
            except RuntimeError as exc:  # a member was answered directly since: undo it there
                c.families[int(re.search(r"families\[(\d+)\]", str(exc)).group(1))].undo()
        elif r < 0.3:
            fam = c.families[int(rng.integers(len(c.families)))]
            if fam.pending is not None:
                fam.answer(fam.pending.id, bool(rng.random() < 0.5))
        elif c.pending is not None:
            c.answer(c.pending.id, bool(rng.random() < 0.6))


@pytest.mark.parametrize("make, cls", [(union_session, UnionFamily), (product_session, ProductFamily)])
def test_composites_save_load_and_journal_every_answer(tmp_path, make, cls):
    c = make()
    steps(c, 25, seed=1)
    path = c.save(tmp_path / "c.json")
    again = cls.load(path, read_only=True)
    assert state(again) == state(c)
    steps(c, 30, seed=2)  # journaled only: answers through the composite, undos, direct member answers
    lines = journal_path(path).read_text().splitlines()
    assert json.loads(lines[0])["op"] == "base" and len(lines) > 10
    loaded = cls.load(path)  # takes the journal over from c
    assert state(loaded) == state(c)
    np.testing.assert_array_equal(loaded.current, c.current)
    with pytest.raises(JournalError, match="another Family object"):
        c.answer(c.pending.id, True)
    # undo agrees step by step with an uninterrupted session (direct member answers undone on the member)
    while loaded._history:
        try:
            got = loaded.undo()
        except RuntimeError as exc:
            s = int(re.search(r"families\[(\d+)\]", str(exc)).group(1))
            with no_journal(c), pytest.raises(RuntimeError):
                c.undo()
            with no_journal(c):
                assert loaded.families[s].undo() == c.families[s].undo()
        else:
            with no_journal(c):
                assert got == c.undo()
        assert state(loaded)[:3] == state(c)[:3]
    loaded.build()


@contextlib.contextmanager
def no_journal(c):
    """Work on the session that was taken over (its journal is gone) in memory only."""
    journal, c._journal = c._journal, None
    try:
        yield
    finally:
        c._journal = journal


@pytest.mark.parametrize("make, cls", [(union_session, UnionFamily), (product_session, ProductFamily)])
def test_composite_files_are_validated(tmp_path, make, cls):
    c = make()
    steps(c, 10, seed=3)
    path = c.save(tmp_path / "c.json")
    raw = json.loads(path.read_text())
    del c
    edits = [
        (lambda r: r.update(format="sfwidgets.family"), "not a sfwidgets"),
        (lambda r: r.update(version=2), "unsupported"),
        (lambda r: r.pop("history"), "missing field 'history'"),
        (lambda r: r.update(turn=True), "field 'turn' should be a int"),
        (lambda r: r.update(turn=99), "turn should be a member index"),
        (lambda r: r["history"].append([[99, 0]]), "history entry"),
        (lambda r: r.update(history_sha256="0" * 64), "history_sha256 does not match"),
        (lambda r: r.update(current=[2.0] + r["current"][1:]), "current"),
    ]
    if cls is UnionFamily:
        edits += [
            (lambda r: r["members"][0]["events"].append([10**9, True]), "member 0: an event names a question"),
            (lambda r: r["members"].append(r["members"][0]), "members has 5 entries for 4 members"),
            (lambda r: r["members"][1]["events"].append(["x", True]), "subset 1: event"),
            (lambda r: r["subsets"].__setitem__(0, [0, 99]), "subset 0 should list drawings 0..8"),
            (lambda r: r["drawings"][3]["style"][0].update(fill=None), "drawing 3 curve 0: style"),
            (lambda r: r.update(max_level=13), "subset 0: max_level must be between 1 and 12"),
            (lambda r: r.update(strategy="greedy"), "unknown strategy"),
            (lambda r: r.update(surrogate="kernel"), "subset 0: unknown surrogate 'kernel'"),
        ]
    else:
        edits += [
            (
                lambda r: r["parts"][1].update(
                    events=r["parts"][1]["events"] + [[10**9, True]], n_events=r["parts"][1]["n_events"] + 1
                ),
                "member 1: an event names a question",
            ),
            (lambda r: r["parts"][1]["events"].append([1, True]), "part 1: n_events says"),
            (lambda r: r["parts"].append(r["parts"][0]), "names has 2 entries for 3 parts"),
            (lambda r: r["parts"][0].update(rendering={"name": "magic"}), "part 0: unknown rendering map"),
            (lambda r: r["parts"][1]["drawings"][0]["curves"][0].append([0, "x"]), "part 1: drawing 0 curve 0"),
            (lambda r: r["point_map"].pop(), "point_map has"),
            (lambda r: r["template"].update(curves=[]), "drawing 0 has no list of curves"),
        ]
    for edit, message in edits:
        broken = json.loads(json.dumps(raw))
        edit(broken)
        path.write_text(json.dumps(broken))
        journal_path(path).unlink(missing_ok=True)
        with pytest.raises(FamilyFileError, match=message):
            cls.load(path)
    path.write_text(json.dumps(raw))
    cls.load(path)


def test_a_union_gives_every_subset_its_surrogate_and_saves_it(tmp_path):
    """UnionFamily(surrogate=...) reaches every subset's Family, is saved and comes back on load; a
    union file written before the field existed loads with the default it was authored with."""
    u = UnionFamily(DRAWINGS, subsets=SUBSETS, max_level=LEVEL, oracle=RULE.check, surrogate="auto")
    assert [f.surrogate for f in u.families] == ["auto"] * len(SUBSETS)
    assert all(len(f._state.bases) == 2 for f in u.families)  # the simplex's and the drawings' metric
    path = u.save(tmp_path / "u.json")
    assert json.loads(path.read_text())["surrogate"] == "auto"
    del u
    assert [f.surrogate for f in UnionFamily.load(path).families] == ["auto"] * len(SUBSETS)
    raw = json.loads(path.read_text())
    raw.pop("surrogate")
    path.write_text(json.dumps(raw))
    journal_path(path).unlink(missing_ok=True)
    assert {f.surrogate for f in UnionFamily.load(path).families} == {"simplex"}
    with pytest.raises(ValueError, match="surrogate"):
        UnionFamily(DRAWINGS, subsets=SUBSETS, max_level=LEVEL, surrogate="kernel")


def test_a_failed_journal_write_takes_the_composite_answer_back(tmp_path):
    """A read-only composite refuses answers (through it or to a member) without counting them."""
    c = union_session()
    steps(c, 10, seed=4)
    path = c.save(tmp_path / "u.json")
    ro = UnionFamily.load(path, read_only=True)
    before = state(ro)
    with pytest.raises(JournalError, match="opened read-only"):
        ro.answer(ro.pending.id, True)
    with pytest.raises(JournalError):
        ro.families[0].answer(ro.families[0].pending.id, True)
    with pytest.raises(JournalError):
        ro.undo()
    assert state(ro) == before and ro.read_only
    with pytest.raises(ValueError, match="member of a composite saved at .*save the composite instead"):
        c.families[0].save(tmp_path / "member.json")


UNION_LOOP = textwrap.dedent("""
    import sys
    sys.path.insert(0, {tests!r})
    from test_composite_files import union_session, UnionFamily, loop_steps
    import os
    c = union_session() if not os.path.exists({path!r}) else UnionFamily.load({path!r})
    if not os.path.exists({path!r}):
        c.save({path!r})
    print("ready", flush=True)
    for n in loop_steps(c):
        print(n, flush=True)
""")


def loop_steps(c):
    n = 0
    while True:
        steps(c, 1, seed=n)
        n += 1
        if n % 7 == 0:
            c.save(c.path)
        yield n


@pytest.mark.timeout(300)
def test_sigkilled_union_loses_no_acknowledged_answer(tmp_path):
    """Kill a process answering, undoing and saving a union at random moments; every load holds
    the acknowledged session or the step after it."""
    path = tmp_path / "u.json"
    rng = np.random.default_rng(5)
    for trial in range(3):
        start = sf_state(path)  # where this run starts (before it writes anything)
        proc = subprocess.Popen(
            [sys.executable, "-c", UNION_LOOP.format(tests=str(TESTS), path=str(path))],
            stdout=subprocess.PIPE,
            text=True,
        )
        assert proc.stdout.readline().strip() == "ready"
        target, last = int(rng.integers(3, 15)), 0
        for line in proc.stdout:
            last = int(line)
            if last >= target:
                break
        time.sleep(rng.uniform(0, 0.05))
        proc.send_signal(signal.SIGKILL)
        proc.wait()
        acked = int(([last] + proc.stdout.read().split())[-1])
        proc.stdout.close()
        expected = expected_after(start, acked)  # the same steps in memory, from where the run started
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")
            got = state(UnionFamily.load(path, read_only=True))
        assert got[:3] in (expected[0][:3], expected[1][:3]), (trial, acked)


def sf_state(path: Path):
    """The session a run starts from (a fresh union, or the file), as a live object with no journal."""
    if not path.exists():
        return union_session()
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        c = UnionFamily.load(path, read_only=True)
    c._journal = None
    for f in c.families:
        f._journal = None
    return c


def expected_after(start, acked: int):
    """States after `acked` and `acked + 1` steps of `loop_steps` from `start` (saves do not change them)."""
    states = [state(start)]
    for n in range(acked + 1):
        steps(start, 1, seed=n)
        states.append(state(start))
    return states[acked], states[acked + 1]
