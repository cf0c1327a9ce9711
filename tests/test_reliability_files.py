"""Family files under damage: schema validation, journal faults, the crash windows of a save,
kills during a loop of saves, no unsafe deserialisation, and a hypothesis fuzzer of the loader."""

from __future__ import annotations

import atexit
import copy
import json
import os
import re
import shutil
import signal
import stat
import subprocess
import sys
import tempfile
import textwrap
import time
import warnings
from functools import cache
from pathlib import Path

import numpy as np
import pytest
from hypothesis import HealthCheck, given, note, settings
from hypothesis import strategies as st

import sfwidgets as sf
from sfwidgets import persistence
from sfwidgets.persistence import FamilyFile, FamilyFileError, journal_path, read_family_file, write_family_file
from test_family import oracle, triangle_family

ROOT = Path(__file__).resolve().parents[1]


def saved_family(folder: Path, budget: int = 8, after: int = 3, **kwargs):
    """A family saved with `budget` answers and one undo, then `after` answers in the journal only."""
    kwargs.setdefault("seed", 2)
    fam = triangle_family(**kwargs)
    fam.classify_with(oracle, budget=budget)
    fam.undo()
    path = fam.save(folder / "fam.json")
    fam.classify_with(oracle, budget=after)
    return fam, path


def history(fam) -> list:
    """The full answer history (re-answers and all): what undo walks back through."""
    return [(pid, legal) for pid, legal, _ in fam._state.events]


def same_session(a, b) -> None:
    """Same answers, same next question, and undo walks back through the same history."""
    assert a.answers == b.answers
    assert history(a) == history(b)
    assert (a.next_question() and a.next_question().id) == (b.next_question() and b.next_question().id)


# ---------------------------------------------------------------------------- schema validation
def _edit_curve(r, value):
    r["drawings"][0]["curves"][0][1] = value


EDITS = [
    ("wrong version", lambda r: r.update(version=2), "unsupported family file version 2"),
    ("version as text", lambda r: r.update(version="1"), "unsupported family file version 1"),
    ("no version", lambda r: r.pop("version"), "unsupported family file version None"),
    ("another format", lambda r: r.update(format="something.else"), "not a family file"),
    ("missing events", lambda r: r.pop("events"), "missing field 'events'"),
    ("missing names", lambda r: r.pop("names"), "missing field 'names'"),
    ("missing seed", lambda r: r.pop("seed"), "missing field 'seed'"),
    ("seed as bool", lambda r: r.update(seed=True), "field 'seed' should be a int, got bool"),
    ("strategy as list", lambda r: r.update(strategy=["paper"]), "field 'strategy' should be a str"),
    (
        "point with 3 numbers",
        lambda r: _edit_curve(r, [0, 0, 0]),
        "drawing 0 curve 0: point 1 should be [x, y] with two numbers, got [0, 0, 0]",
    ),
    (
        "another format",
        lambda r: r.update(format="other"),
        "not a family file (format is 'other', expected 'sfwidgets.family')",
    ),
    ("point as text", lambda r: _edit_curve(r, ["0", 1]), "drawing 0 curve 0: point 1 should be [x, y]"),
    ("point as bools", lambda r: _edit_curve(r, [True, False]), "drawing 0 curve 0: point 1 should be [x, y]"),
    (
        "curve not a list",
        lambda r: r["drawings"][1]["curves"].__setitem__(0, {"x": 1}),
        "drawing 1 curve 0: expected a non-empty list of [x, y] points, got dict",
    ),
    ("empty curve", lambda r: r["drawings"][1]["curves"].__setitem__(1, []), "drawing 1 curve 1: expected a non-empty"),
    ("no curves", lambda r: r["drawings"][2].update(curves=[]), "drawing 2 has no list of curves"),
    ("huge coordinate", lambda r: _edit_curve(r, [1e308 * 10, 0]), "not valid JSON"),  # Infinity is not JSON
    ("point counts differ", lambda r: r["drawings"][2]["curves"][1].pop(), "drawing 2 has point counts [4, 2]"),
    (
        "closed flags differ",
        lambda r: r["drawings"][1]["closed"].__setitem__(1, True),
        "drawing 1 curve 1 is closed, in drawing 0 it is open",
    ),
    ("closed not bools", lambda r: r["drawings"][0].update(closed=[1, 0]), "drawing 0: 'closed' must be a list"),
    (
        "style not dicts",
        lambda r: r["drawings"][0]["style"].__setitem__(0, ["fill", "red"]),
        "drawing 0 curve 0: style should map",
    ),
    ("style nested", lambda r: r["drawings"][0]["style"][0].update(fill={"a": 1}), "drawing 0 curve 0: style should"),
    ("one drawing", lambda r: r.update(drawings=r["drawings"][:1], names=r["names"][:1]), "needs 2 to 6 drawings"),
    ("seven drawings", lambda r: r.update(drawings=r["drawings"] * 3), "needs 2 to 6 drawings, the file has 9"),
    ("names short", lambda r: r["names"].pop(), "names should be 3 strings"),
    ("names not text", lambda r: r["names"].__setitem__(0, 5), "names should be 3 strings"),
    ("unknown rendering", lambda r: r["rendering"].update(name="magic"), "unknown rendering map 'magic'"),
    ("unknown strategy", lambda r: r.update(strategy="greedy"), "unknown strategy 'greedy'"),
    ("negative seed", lambda r: r.update(seed=-4), "seed must be >= 0"),
    ("max_level 0", lambda r: r.update(max_level=0), "max_level must be between 1 and 12"),
    (
        "max_level huge work",
        lambda r: r.update(max_level=11),
        "max_level 11 with 3 drawings means 2100225 sample points, more than the 1000000 allowed",
    ),  # C(2^11 + 2, 2)
    ("tampered count", lambda r: r.update(n_events=r["n_events"] - 1), "n_events says"),
    ("event shape", lambda r: r["events"].__setitem__(0, [r["events"][0][0], 1]), "event 0 should be [question id"),
    ("event id bool", lambda r: r["events"].__setitem__(1, [True, True]), "event 1 should be [question id"),
    (
        "unknown event id",
        lambda r: r["events"].__setitem__(2, [10**9, True]),
        "an event names a question that does not exist",
    ),
    ("event on an example", lambda r: r["events"].__setitem__(2, [1, True]), "example drawing 1"),
    ("current outside", lambda r: r.update(current=[0.6, 0.6, -0.2]), "outside the interpolation simplex"),
    ("current sum", lambda r: r.update(current=[0.5, 0.5, 1e-6]), "outside the interpolation simplex"),
    ("current length", lambda r: r.update(current=[0.5, 0.5]), "current should be 3 weights"),
    ("current text", lambda r: r.update(current=["0.5", 0.5, 0]), "current should be 3 weights"),
    ("no format", lambda r: r.pop("format"), "not a family file (format is 'None'"),
]


@pytest.mark.parametrize("what, edit, message", EDITS, ids=[e[0] for e in EDITS])
def test_damaged_file_is_refused_with_a_clear_error(tmp_path, what, edit, message):
    _, path = saved_family(tmp_path)
    raw = json.loads(path.read_text())
    edit(raw)
    path.write_text(json.dumps(raw))
    with pytest.raises(FamilyFileError) as info:
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")  # an edited history makes the journal stale (warned)
            sf.Family.load(path)
    assert str(path) in str(info.value)
    assert message in str(info.value), str(info.value)


@pytest.mark.parametrize(
    "what, text",
    [
        ("empty", b""),
        ("truncated", None),
        ("binary", bytes(range(256)) * 4),
        ("utf-16", "{}".encode("utf-16")),
        ("NaN constant", b'{"format": "sfwidgets.family", "version": NaN}'),
        ("deep nesting", b"[" * 100_000 + b"]" * 100_000),
        ("5000-digit number", b'{"version": ' + b"9" * 5000 + b"}"),
        ("top-level list", b"[1, 2, 3]"),
    ],
)
def test_not_json_is_refused(tmp_path, what, text):
    _, path = saved_family(tmp_path)
    path.write_bytes(path.read_bytes()[:200] if text is None else text)
    with pytest.raises(FamilyFileError, match=re.escape(str(path))):
        sf.Family.load(path)


def test_non_standard_constants_are_named(tmp_path):
    _, path = saved_family(tmp_path)
    for name in ("NaN", "Infinity", "-Infinity"):
        path.write_bytes(b'{"format": "sfwidgets.family", "version": ' + name.encode() + b"}")
        message = f"{path}: not valid JSON (non-standard JSON constant {name})"
        with pytest.raises(FamilyFileError, match=re.escape(message)):
            sf.Family.load(path)


def test_missing_and_oversized_files(tmp_path, monkeypatch):
    with pytest.raises(FileNotFoundError, match="no family file"):
        sf.Family.load(tmp_path / "nothing.json")
    _, path = saved_family(tmp_path)
    monkeypatch.setattr(persistence, "MAX_FILE_BYTES", 100)  # the limit, made small for the test
    with pytest.raises(FamilyFileError, match="larger than the 100 bytes allowed"):
        sf.Family.load(path)


def test_every_field_of_a_real_file_is_checked(tmp_path):
    """Deleting any one required field of a real file is refused naming that field."""
    _, path = saved_family(tmp_path)
    raw = json.loads(path.read_text())
    for key in ("drawings", "names", "rendering", "strategy", "seed", "max_level", "events", "n_events"):
        broken = {k: v for k, v in raw.items() if k != key}
        path.write_text(json.dumps(broken))
        with pytest.raises(FamilyFileError, match=f"missing field '{key}'"):
            sf.Family.load(path)


# ---------------------------------------------------------------------------- the journal
def test_journal_is_one_line_per_answer_with_the_question_id_written_at_once(tmp_path):
    fam, path = saved_family(tmp_path, after=0)
    lines = journal_path(path).read_text().splitlines()
    assert len(lines) == 1 and json.loads(lines[0])["op"] == "base"
    q = fam.next_question()
    fam.answer(q.id, True)
    # read back through a second file handle at once: the line is on disk, not in a buffer
    assert json.loads(journal_path(path).read_text().splitlines()[-1]) == {"op": "answer", "id": q.id, "legal": True}
    fam.undo()
    assert json.loads(journal_path(path).read_text().splitlines()[-1]) == {"op": "undo", "id": q.id}
    assert len(journal_path(path).read_text().splitlines()) == 3


def test_torn_last_line_is_dropped_and_later_answers_are_not_glued_to_it(tmp_path):
    fam, path = saved_family(tmp_path)
    jp = journal_path(path)
    with open(jp, "ab") as fh:
        fh.write(b'{"op":"answer","id":4')  # a write cut short (no newline)
    with pytest.warns(UserWarning, match="torn last line") as caught:
        loaded = sf.Family.load(path)
    assert caught[0].filename == __file__  # the warning points at the caller's load, not at persistence.py
    same_session(loaded, fam)
    # answering after the load must not append to the torn fragment (that line would be garbage later)
    loaded.classify_with(oracle, budget=3)
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        again = sf.Family.load(path)
    same_session(again, loaded)
    assert len(again.answers) == len(fam.answers) + 3


def test_damaged_journal_lines_are_refused_naming_the_line(tmp_path):
    _, path = saved_family(tmp_path)
    jp = journal_path(path)
    lines = jp.read_text().splitlines()
    for bad, message in (
        (b"garbage", "line 3 is not valid JSON"),
        (b'{"op": "answer", "id": 5, "legal": true, "x": NaN}', "line 3 is not valid JSON"),
        (b'{"op": "answer", "id": 5, "legal": 1}', "line 3 is not an answer or undo event"),
        (b'{"op": "rm -rf", "id": 5}', "line 3 is not an answer or undo event"),
        (b'{"op": "answer", "id": "5", "legal": true}', "line 3 is not an answer or undo event"),
    ):
        jp.write_bytes(("\n".join(lines[:2]) + "\n").encode() + bad + b"\n" + (lines[3] + "\n").encode())
        with pytest.raises(FamilyFileError, match=re.escape(f"{jp}: {message}")):
            sf.Family.load(path)
    jp.write_text(lines[0] + "\n" + '{"op":"answer","id":99999999,"legal":true}\n')
    with pytest.raises(FamilyFileError, match="journal: an event names a question that does not exist"):
        sf.Family.load(path)


def test_loading_a_journal_with_an_undone_re_answer_restores_the_first_answer(tmp_path):
    fam, path = saved_family(tmp_path, after=0)
    q = fam.next_question().id
    fam.answer(q, True)
    fam.answer(q, False)
    fam.undo()
    loaded = sf.Family.load(path)
    same_session(loaded, fam)
    assert dict(loaded.answers)[q] is True
    assert loaded._state.status[q] == 1  # what the order and the complex read, not only `answers`
    assert q not in loaded._state.open_order() and loaded.next_question().id != q


def test_journal_undo_of_another_question_is_refused_with_its_own_message(tmp_path):
    fam, path = saved_family(tmp_path, after=2)
    last, other = fam.answers[-1][0], fam.answers[-2][0]
    jp = journal_path(path)
    with open(jp, "a") as fh:
        fh.write(json.dumps({"op": "undo", "id": other}) + "\n")  # the last answer is `last`
    with pytest.raises(
        FamilyFileError,
        match=re.escape(f"{jp}: an undo of question {other} does not match: the last answer is to question {last}"),
    ):
        sf.Family.load(path)
    jp.write_text(jp.read_text().splitlines()[0] + "\n" + json.dumps({"op": "undo", "id": other}) + "\n")
    with pytest.raises(FamilyFileError, match="does not match: the last answer is to question"):
        sf.Family.load(path)  # the saved history ends with another question


def test_damaged_journal_messages_say_what_to_do(tmp_path):
    _, path = saved_family(tmp_path)
    jp = journal_path(path)
    lines = jp.read_text().splitlines()
    jp.write_text("\n".join(lines[:2] + ["garbage"] + lines[2:]) + "\n")
    with pytest.raises(
        FamilyFileError,
        match=re.escape(
            f"{jp}: line 3 is not valid JSON; the journal is damaged (move it away to load the family as last saved)"
        )
        + "$",
    ):
        sf.Family.load(path)
    jp.write_text('{"op": "base"}\n' + "\n".join(lines[1:]) + "\n")
    with pytest.raises(FamilyFileError, match=re.escape(f"{jp}: line 1 is a base line without an events_sha256 hash")):
        sf.Family.load(path)


def test_blank_journal_lines_are_skipped_and_the_rest_replayed(tmp_path):
    fam, path = saved_family(tmp_path, after=3)
    jp = journal_path(path)
    lines = jp.read_text().splitlines()
    jp.write_text("\n".join(lines[:2] + ["", "   "] + lines[2:]) + "\n")
    same_session(sf.Family.load(path), fam)


def test_journal_without_base_line_is_still_replayed(tmp_path):
    """Journals written before base lines existed hold only events; they are replayed as before."""
    fam, path = saved_family(tmp_path)
    jp = journal_path(path)
    jp.write_text("\n".join(jp.read_text().splitlines()[1:]) + "\n")
    same_session(sf.Family.load(path), fam)


# ---------------------------------------------------------------------------- the crash windows of save()
def test_kill_before_the_rename_leaves_the_old_file_and_journal(tmp_path):
    fam, path = saved_family(tmp_path)
    # what save() leaves when killed while writing: a partial temporary file beside the old one
    (tmp_path / f".{path.name}.abc123.tmp").write_text('{"format": "sfwidgets.fam')
    same_session(sf.Family.load(path), fam)


def test_kill_between_the_rename_and_the_new_journal_does_not_replay_twice(tmp_path):
    """The new file already holds the journal's events; replaying them again would double them and
    an undo in the journal would then take back an answer the file holds (a lost answer)."""
    fam, path = saved_family(tmp_path, after=2)
    fam.undo()
    fam.undo()
    fam.undo()  # the journal now ends with three undos, the last one reaching into the saved history
    write_family_file(path, fam.to_file_data())  # save()'s first half: renamed into place, journal not reset
    with pytest.warns(UserWarning, match="a save was interrupted") as caught:
        loaded = sf.Family.load(path)
    assert caught[0].filename == __file__
    assert str(caught[0].message) == (
        f"{journal_path(path)}: continues an earlier version of fam.json (a save was "
        "interrupted); its answers are already in the file, so it is not replayed"
    )
    same_session(loaded, fam)
    # and the stale journal is started afresh, so answers after this load are kept
    loaded.classify_with(oracle, budget=2)
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        again = sf.Family.load(path)
    same_session(again, loaded)
    assert len(again.answers) == len(fam.answers) + 2


def test_kill_after_truncating_the_journal_before_its_base_line(tmp_path):
    fam, path = saved_family(tmp_path)
    fam.save(path)
    journal_path(path).write_bytes(b"")
    same_session(sf.Family.load(path), fam)
    journal_path(path).write_bytes(b'{"op":"base","events_sha256":"ab')  # torn base line
    with pytest.warns(UserWarning, match="torn last line"):
        same_session(sf.Family.load(path), fam)


def test_save_keeps_the_permissions_of_an_existing_file(tmp_path):
    fam, path = saved_family(tmp_path)
    os.chmod(path, 0o640)
    fam.save(path)
    assert stat.S_IMODE(path.stat().st_mode) == 0o640
    assert not list(tmp_path.glob(".fam.json.*.tmp"))


SAVE_LOOP = textwrap.dedent("""
    import sys
    import numpy as np
    sys.path.insert(0, {tests!r})
    import sfwidgets as sf
    from test_reliability_files import save_loop_family, save_loop_steps
    fam = save_loop_family()
    fam.save({path!r})
    print("ready", flush=True)
    for step in save_loop_steps(fam):
        fam.save({path!r})
        print(step, flush=True)
""")


def save_loop_family():
    """Three drawings of 4,000 points each (a 0.5 MB file: a save takes a good part of each step)."""
    t = np.linspace(0, 2 * np.pi, 4_000, endpoint=False)
    ring = np.column_stack([np.cos(t), np.sin(t)])
    drawings = [sf.Drawing([ring * (1 + k) + [3 * k, 0]], closed=[True]) for k in range(3)]
    return sf.Family(drawings, strategy="paper", max_level=3, seed=5)


def save_loop_steps(fam):
    """Answer every question (alternating legal), then undo them all, forever; yields the step number."""
    step = 0
    while True:
        legal = True
        while fam.pending is not None:
            fam.answer(fam.pending.id, legal)
            legal = not legal
            step += 1
            yield step
        while fam.undo() is not None:
            step += 1
            yield step


def expected_states(n: int) -> list:
    fam = save_loop_family()
    states = [list(fam.answers)]
    for step in save_loop_steps(fam):
        states.append(list(fam.answers))
        if step >= n:
            return states


def kill_save_loop(folder: Path, trials: int, seed: int) -> int:
    """SIGKILL a process answering and saving in a loop, `trials` times at random moments; after
    each kill the file must load and hold the last acknowledged state or the next one. Returns
    how many kills left a partial temporary file (a kill inside write_family_file)."""
    path = folder / "loop.json"
    rng = np.random.default_rng(seed)
    states = expected_states(100)
    strays = 0
    for trial in range(trials):
        proc = subprocess.Popen(
            [sys.executable, "-c", SAVE_LOOP.format(tests=str(Path(__file__).parent), path=str(path))],
            stdout=subprocess.PIPE,
            text=True,
        )
        assert proc.stdout.readline().strip() == "ready"
        target = int(rng.integers(1, 10))
        last = 0
        for line in proc.stdout:
            last = int(line)
            if last >= target:
                break
        # kill at a random moment of the following steps (a save takes some 50 ms here)
        time.sleep(rng.uniform(0, 0.2))
        proc.send_signal(signal.SIGKILL)
        proc.wait()
        acked = int(([last] + proc.stdout.read().split())[-1])  # the last step reported done
        proc.stdout.close()
        strays += len(list(folder.glob(".loop.json.*.tmp")))
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")
            loaded = sf.Family.load(path, read_only=True)  # a reader: the next run must take the lock
        # step acked + 1 may have reached the journal before the kill
        assert loaded.answers in (states[acked], states[acked + 1]), (trial, acked, len(loaded.answers))
        for tmp in folder.glob(".loop.json.*.tmp"):
            tmp.unlink()
    return strays


@pytest.mark.timeout(300)
def test_kill_during_a_loop_of_saves_always_leaves_a_loadable_file(tmp_path):
    strays = kill_save_loop(tmp_path, trials=3, seed=7)
    print(f"\n3 kills during a save loop: {strays} inside a save (the old file stayed intact)")


@pytest.mark.slow
@pytest.mark.timeout(900)
def test_kill_during_a_loop_of_saves_many_times(tmp_path):
    strays = kill_save_loop(tmp_path, trials=20, seed=8)
    print(f"\n20 kills during a save loop: {strays} inside a save (the old file stayed intact)")


# ---------------------------------------------------------------------------- no unsafe deserialisation
def test_no_pickle_eval_or_allow_pickle_in_the_package_source():
    sources = sorted(p for p in (ROOT / "sfwidgets").rglob("*") if p.suffix in (".py", ".js", ".mjs"))
    sources += sorted((ROOT / "js").rglob("*.js")) if (ROOT / "js").exists() else []
    assert len(sources) > 20
    banned = {
        "pickle": re.compile(r"pickle", re.I),
        "eval(": re.compile(r"\beval\s*\("),
        "allow_pickle=True": re.compile(r"allow_pickle\s*=\s*True"),
        "new Function(": re.compile(r"new\s+Function\("),
    }
    py_banned = {
        "exec(": re.compile(r"(?<![.\w])exec\s*\("),
        "marshal": re.compile(r"\bmarshal\b"),
        "shelve": re.compile(r"\bshelve\b"),
        "yaml.load": re.compile(r"yaml\.(unsafe_)?load\("),
    }
    found = []
    for p in sources:
        text = p.read_text(encoding="utf-8", errors="replace")
        for name, rx in {**banned, **(py_banned if p.suffix == ".py" else {})}.items():
            for m in rx.finditer(text):
                found.append(f"{p.relative_to(ROOT)}:{text.count(chr(10), 0, m.start()) + 1}: {name}")
    assert not found, found


def test_the_grep_would_catch_a_use():
    """The patterns above match real uses (so the test can fail)."""
    assert re.search(r"\beval\s*\(", "x = eval (s)") and not re.search(r"\beval\s*\(", "ast.literal_eval(s)")
    assert re.search(r"allow_pickle\s*=\s*True", "np.load(f, allow_pickle = True)")
    assert re.search(r"(?<![.\w])exec\s*\(", "exec(code)") and not re.search(r"(?<![.\w])exec\s*\(", "re.exec(x)")


# ---------------------------------------------------------------------------- the loader fuzzer
@cache
def fuzz_base() -> tuple[Path, dict, bytes]:
    """(folder, parsed base file, its journal): a 3-drawing family at max_level 3 (fast to load)."""
    folder = Path(tempfile.mkdtemp(prefix="sfw-fuzz-"))
    atexit.register(shutil.rmtree, folder, True)
    _, path = saved_family(folder, budget=10, after=3, max_level=3)
    return folder, json.loads(path.read_text()), journal_path(path).read_bytes()


json_leaf = st.one_of(
    st.none(),
    st.booleans(),
    st.sampled_from([-1, 0, 1, 2, 3, 4, 7, 13, 2**31, 2**63, 10**30]),
    st.floats(allow_nan=False, allow_infinity=False),
    st.sampled_from(["", "x", "linear", "paper", "intrinsic", "adaptive"]),
)
json_value = st.recursive(
    json_leaf,
    lambda kids: st.one_of(
        st.lists(kids, max_size=3), st.dictionaries(st.sampled_from(["name", "x", "curves"]), kids, max_size=2)
    ),
    max_leaves=6,
)


def _paths(node, prefix=()):
    yield prefix
    if isinstance(node, dict):
        for k, v in node.items():
            yield from _paths(v, prefix + (k,))
    elif isinstance(node, list):
        for i, v in enumerate(node):
            yield from _paths(v, prefix + (i,))


@st.composite
def mutated_files(draw):
    """(file bytes, journal bytes or None): the base family file with JSON-level edits and maybe
    byte-level damage, and its journal kept, dropped, cut or extended."""
    _, base, base_journal = fuzz_base()
    raw = copy.deepcopy(base)
    for _ in range(draw(st.integers(1, 4))):
        where = draw(st.sampled_from(list(_paths(raw))[1:]))
        parent = raw
        for k in where[:-1]:
            parent = parent[k]
        key, old = where[-1], parent[where[-1]]
        op = draw(st.sampled_from(["replace", "delete", "duplicate", "perturb", "perturb", "wrap", "swap", "swap"]))
        if op == "replace":
            parent[key] = draw(json_value)
        elif op == "delete":
            del parent[key]
        elif op == "duplicate" and isinstance(parent, list):
            parent.insert(key, copy.deepcopy(old))
        elif op == "perturb" and isinstance(old, (int, float)) and not isinstance(old, bool):
            parent[key] = old * draw(st.sampled_from([-1, 2, 1e300, 0.5, 1 + 1e-7])) + draw(st.sampled_from([0, 1, -1]))
        elif op == "wrap":
            parent[key] = [old]
        elif op == "swap" and isinstance(parent, list) and len(parent) > 1:
            j = draw(st.integers(0, len(parent) - 1))
            parent[key], parent[j] = parent[j], parent[key]
    text = json.dumps(raw).encode()
    if draw(st.integers(0, 4)) == 0:  # byte-level damage as well
        at = draw(st.integers(0, len(text)))
        text = text[:at] + draw(st.binary(max_size=4)) + text[at + draw(st.integers(0, 8)) :]
    journal = draw(st.sampled_from(["keep", "drop", "cut", "garbage", "bad event"]))
    if journal == "keep":
        jtext = base_journal
    elif journal == "drop":
        jtext = None
    elif journal == "cut":
        jtext = base_journal[: draw(st.integers(0, len(base_journal)))]
    elif journal == "garbage":
        jtext = base_journal + draw(st.binary(max_size=20))
    else:
        jtext = base_journal + json.dumps({"op": "answer", "id": draw(json_leaf), "legal": draw(json_leaf)}).encode()
    return text, jtext


def load_or_family_file_error(text: bytes, jtext: bytes | None):
    """The fuzz contract: Family.load succeeds or raises FamilyFileError; a loaded family saves and
    reloads to the same session."""
    folder = fuzz_base()[0]
    path = folder / "fuzz.json"
    path.write_bytes(text)
    jp = journal_path(path)
    if jtext is None:
        jp.unlink(missing_ok=True)
    else:
        jp.write_bytes(jtext)
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        try:
            fam = sf.Family.load(path)
        except FamilyFileError as exc:
            assert str(exc).startswith(str(path)), exc
            return "error"
    # allowed: journal warnings, and the degenerate-simplex warning for mutated coordinates
    assert all(
        (issubclass(w.category, UserWarning) and "journal" in str(w.message))
        or issubclass(w.category, sf.DegenerateSimplexWarning)
        for w in caught
    ), [str(w.message) for w in caught]
    again = folder / "fuzz-again.json"
    fam.save(again)
    same_session(sf.Family.load(again), fam)
    return "loaded"


@settings(max_examples=1000, deadline=None, suppress_health_check=[HealthCheck.too_slow, HealthCheck.data_too_large])
@given(mutated_files())
def test_fuzz_family_load_gives_a_family_or_family_file_error(case):
    note(f"file: {case[0][:2000]!r}\njournal: {case[1]!r}")
    load_or_family_file_error(*case)


@pytest.mark.slow
@settings(max_examples=10_000, deadline=None, suppress_health_check=[HealthCheck.too_slow, HealthCheck.data_too_large])
@given(mutated_files())
def test_fuzz_family_load_long_run(case):
    load_or_family_file_error(*case)


def test_fuzz_reaches_both_outcomes():
    outcomes: dict[str, int] = {}

    @settings(
        max_examples=200,
        deadline=None,
        database=None,
        derandomize=True,
        suppress_health_check=[HealthCheck.too_slow, HealthCheck.data_too_large],
    )
    @given(mutated_files())
    def collect(case):
        kind = load_or_family_file_error(*case)
        outcomes[kind] = outcomes.get(kind, 0) + 1

    collect()
    assert outcomes.get("loaded", 0) > 10 and outcomes.get("error", 0) > 10, outcomes
    print("\nloader fuzz outcomes of 200 files:", outcomes)


# ---------------------------------------------------------------------------- the validator's edges
def _minimal_file(path: Path, n_drawings: int, **drawing_fields) -> Path:
    """A valid family file of n one-curve drawings written by write_family_file, then edited as JSON."""
    drawings = [
        {"curves": [[[float(i), 0.0], [0.0, 1.0]]], "closed": [False], "style": [{}]} for i in range(n_drawings)
    ]
    write_family_file(
        path,
        FamilyFile(
            drawings=drawings,
            names=[f"d{i}" for i in range(n_drawings)],
            rendering={"name": "linear"},
            strategy="paper",
            seed=0,
            max_level=2,
            events=[],
        ),
    )
    raw = json.loads(path.read_text())
    for d in raw["drawings"]:
        for key, value in drawing_fields.items():
            if value is None:
                d.pop(key)
            else:
                d[key] = value
    path.write_text(json.dumps(raw))
    return path


def test_two_and_six_drawings_are_accepted_one_and_seven_refused(tmp_path):
    for n in (2, 6):
        family, _ = read_family_file(_minimal_file(tmp_path / f"f{n}.json", n))
        assert len(family.drawings) == n
    for n in (1, 7):
        with pytest.raises(FamilyFileError, match=f"a family needs 2 to 6 drawings, the file has {n}"):
            read_family_file(_minimal_file(tmp_path / f"f{n}.json", n))


def test_closed_and_style_may_be_left_out_and_styles_hold_strings_or_numbers(tmp_path):
    family, _ = read_family_file(_minimal_file(tmp_path / "a.json", 3, closed=None, style=None))
    assert all("closed" not in d and "style" not in d for d in family.drawings)
    read_family_file(_minimal_file(tmp_path / "b.json", 3, style=[{"stroke": "#000", "stroke-width": 2.5}]))
    path = _minimal_file(tmp_path / "c.json", 3, style={"stroke": "#000"})  # a dict, not a list of dicts
    message = "drawing 0: 'style' must be a list with one dict per curve (1)"
    with pytest.raises(FamilyFileError, match=re.escape(message)):
        read_family_file(path)
    path = _minimal_file(tmp_path / "d.json", 3, style=[{"stroke": [1, 2]}])
    with pytest.raises(
        FamilyFileError,
        match=re.escape(
            "drawing 0 curve 0: style should map names to strings or "
            "numbers, got 'stroke': [1, 2] in {'stroke': [1, 2]}"
        ),
    ):
        read_family_file(path)


def test_closed_flags_that_differ_and_a_top_level_list_are_named(tmp_path):
    path = _minimal_file(tmp_path / "a.json", 3)
    for flags, message in (
        ([True, False, False], "drawing 1 curve 0 is open, in drawing 0 it is closed"),
        ([False, True, False], "drawing 1 curve 0 is closed, in drawing 0 it is open"),
    ):
        raw = json.loads(path.read_text())
        for d, flag in zip(raw["drawings"], flags):
            d["closed"] = [flag]
        path.write_text(json.dumps(raw))
        with pytest.raises(FamilyFileError, match=re.escape(f"{path}: {message} (not registered)") + "$"):
            read_family_file(path)
    path.write_text("[1, 2, 3]")
    with pytest.raises(
        FamilyFileError, match=re.escape(f"{path}: not a family file (the top level is not a JSON object)") + "$"
    ):
        read_family_file(path)


def test_a_number_too_large_for_a_float_is_named(tmp_path):
    path = _minimal_file(tmp_path / "a.json", 3)
    text = path.read_text()
    assert text.count("[[[1.0, 0.0], [0.0, 1.0]]]") == 1
    path.write_text(text.replace("[[[1.0, 0.0], [0.0, 1.0]]]", "[[[1.0, 0.0], [1e999, 1.0]]]"))  # json reads inf
    with pytest.raises(
        FamilyFileError, match=re.escape(f"{path}: drawing 1 curve 0: point 1 has a non-finite coordinate") + "$"
    ):
        read_family_file(path)
