"""Import sessions (sfwidgets.importing) and the two import widgets, kernel-side.

The drawings are the Inkscape-style faces in tests/data/import: the same face (head, left eye,
right eye, nose, mouth) in three files that list the curves in different orders, with groups
and transforms, one head travelled the other way from another start, one nose reversed, and a
<text> element. Widget messages go through ipywidgets' own comm entry point.
"""

from __future__ import annotations

import datetime
import json
import warnings
from pathlib import Path

import numpy as np
import pytest

from sfwidgets.family import Family
from sfwidgets.geometry.drawing import Drawing
from sfwidgets.importing import ImportSession, ImportSessionError, import_state_path
from sfwidgets.widgets import CorrespondenceEditor, ImportPanel

DATA = Path(__file__).parent / "data" / "import"
FACES = [DATA / f"face-{c}.svg" for c in "abc"]
# file curve order that puts head, left eye, right eye, nose, mouth first to last
FIX_B = [1, 3, 2, 4, 0]
FIX_C = [2, 0, 3, 4, 1]
HEAD, LEFT_EYE, RIGHT_EYE, NOSE, MOUTH = range(5)


def fixed_session(**kwargs) -> ImportSession:
    s = ImportSession(FACES, **kwargs)
    s.set_order(1, FIX_B)
    s.set_order(2, FIX_C)
    return s


def texts(issues) -> list[str]:
    return [i.text for i in issues]


def send(widget, content):
    widget._handle_custom_msg(content, [])


EXTRA_CURVE = (
    (DATA / "face-a.svg")
    .read_text()
    .replace(
        "</g>\n</svg>",
        '<circle id="freckle" cx="80" cy="70" r="1.5" style="fill:none;stroke:#000000"/>\n  </g>\n</svg>',
    )
)


# ---------------------------------------------------------------------------- reading and reports
def test_inkscape_files_read_with_groups_and_transforms():
    s = ImportSession(FACES)
    a, b, c = (s.source_drawing(k) for k in range(3))
    assert s.names == ["face-a.svg", "face-b.svg", "face-c.svg"]
    assert a.closed == [True, True, True, False, False]
    assert b.closed == [False, True, True, True, False]  # mouth, head, right eye, left eye, nose
    # the layer's translate(-4.5,-2) and the eyes' group translate put the head and eyes in place
    assert np.allclose(a.curves[HEAD].mean(axis=0), [60, 60], atol=0.5)
    assert np.allclose(a.curves[LEFT_EYE][0], [46, 45])
    # b's head sits in a matrix(0.5,...) group: same centre, 108 wide
    assert np.ptp(b.curves[1][:, 0]) == pytest.approx(108, abs=0.1)


def test_report_names_every_mismatch_next_to_its_drawing():
    rep = ImportSession(FACES).report()
    assert rep.drawings[0] == []  # the reference drawing
    b = texts(rep.drawings[1])
    assert "Curve 1 is open here but closed in \u201cface-a.svg\u201d. Put the matching curve at this position." in b
    assert any(t.startswith("Curve 4 is closed here but open") for t in b)
    c = rep.drawings[2]
    ignored = [i for i in c if i.level == "warning"]
    assert len(ignored) == 1 and '<text id="text1">' in ignored[0].text and "Object to Path" in ignored[0].text
    assert not rep.ok and len(rep.errors) == 4
    with pytest.raises(ImportSessionError, match="face-b.svg"):
        ImportSession(FACES).registered()


def test_curve_count_mismatch_and_leaving_a_curve_out():
    s = ImportSession([FACES[0]])
    s.add_file(EXTRA_CURVE, name="freckled.svg")
    errors = [i for i in s.report().drawings[1] if i.level == "error"]
    assert texts(errors) == [
        "It has 6 curves in use, \u201cface-a.svg\u201d has 5. Every drawing needs the same "
        "curves: leave out the extra curves."
    ]
    s.leave_out(1, 5)
    assert s.left_out(1) == [5] and s.order(1) == [0, 1, 2, 3, 4]
    rep = s.report()
    assert rep.ok and texts(rep.drawings[1]) == ["1 curve of this file is left out (drawn grey)."]
    assert [d.counts for d in s.registered()] == [s.source_drawing(0).counts] * 2
    s.use(1, 5, position=0)
    assert s.order(1)[0] == 5 and not s.report().ok


def test_unreadable_file_is_reported_and_can_be_removed():
    s = ImportSession([FACES[0]])
    s.add_file(b"<svg xmlns='http://www.w3.org/2000/svg'><text>only words</text></svg>", name="words.svg")
    s.add_file(b"\x89PNG\r\n\x1a\n\x00\x00", name="photo.svg")
    words, photo = s.report().drawings[1:]
    assert words[0].level == "error" and words[0].text.startswith("This file cannot be used: no usable curves")
    assert photo[0].level == "error" and "not utf-8 text" in photo[0].text
    with pytest.raises(ImportSessionError, match="words.svg"):
        s.registered()
    with pytest.raises(ImportSessionError, match="could not be read"):
        s.flip(1, 0)
    # the unreadable bytes cannot be saved as text: a saved state keeps the others
    assert ImportSession.from_dict(s.to_dict()).names == ["face-a.svg", "words.svg"]
    s.remove(2)
    s.remove(1)
    assert s.names == ["face-a.svg"] and s.report().ok


def test_bad_arguments_are_named():
    with pytest.raises(FileNotFoundError, match="no SVG file at"):
        ImportSession(["nowhere/face.svg"])
    s = fixed_session()
    with pytest.raises(ValueError, match="lists file curve 3 twice"):
        s.set_order(1, [3, 3, 1])
    with pytest.raises(IndexError, match=r"file curve 7 is out of range \(the file has 5 curves"):
        s.place(1, 7, 0)
    with pytest.raises(ValueError, match="file curve 4 is open"):
        s.set_start(0, 4, 1)
    with pytest.raises(IndexError, match="point 99 is out of range"):
        s.set_start(0, 0, 99)
    with pytest.raises(ValueError, match="3 points for 3 drawings|one point per drawing"):
        s.add_anchor(0, [1, 2])
    with pytest.raises(ValueError, match=r"arc-length fraction 1.0 is outside \[0, 1\)"):
        s.add_anchor(0, [0.5, 1.0, 0.5])
    with pytest.raises(ValueError, match="points_per_curve"):
        s.points_per_curve = 0
    with pytest.raises(ValueError, match="tolerance"):
        ImportSession(tolerance=-1)


def test_names_are_made_unique():
    s = ImportSession([FACES[0], FACES[0]])
    assert s.names == ["face-a.svg", "face-a (2).svg"]


def test_declared_latin1_encoding_is_read():
    text = FACES[0].read_text().replace('encoding="UTF-8"', 'encoding="ISO-8859-1"')
    text = text.replace("<defs", "<title>caf\u00e9</title>\n  <defs", 1)
    s = ImportSession()
    s.add_file(text.encode("latin-1"), name="latin.svg")
    assert s.report().ok and s.source_drawing(0).counts == ImportSession([FACES[0]]).source_drawing(0).counts


# ---------------------------------------------------------------------------- arranging curves
def test_place_swaps_and_arranged_follows_order_flip_and_start():
    s = ImportSession(FACES)
    s.place(1, 1, 0)  # b's head to position 0: the mouth takes the head's old place
    assert s.order(1) == [1, 0, 2, 3, 4]
    s.set_order(1, FIX_B)
    b = s.source_drawing(1)
    arr = s.arranged(1)
    assert all(np.array_equal(arr.curves[p], b.curves[c]) for p, c in enumerate(FIX_B))
    assert arr.style[MOUTH] == b.style[0]
    s.flip(1, 4)  # the nose (open): reversed
    assert np.array_equal(s.arranged(1).curves[NOSE], b.curves[4][::-1])
    s.set_start(1, 1, 10)  # the head (closed): starts at file point 10, same direction
    head = b.curves[1]
    assert np.array_equal(s.arranged(1).curves[HEAD], np.roll(head, -10, axis=0))
    s.flip(1, 1)  # then backwards from the same point
    back = s.arranged(1).curves[HEAD]
    assert np.array_equal(back[0], head[10]) and np.array_equal(back[1], head[9])
    assert np.array_equal(back[-1], head[11])
    assert s.flipped(1)[1] and s.starts(1)[1] == 10


def test_entries_map_between_file_and_arranged_curves_both_ways():
    s = fixed_session()
    rng = np.random.default_rng(3)
    for start, flipped in [(0, False), (7, False), (0, True), (31, True)]:
        s.set_start(1, 1, start)
        s.flip(1, 1, flipped)
        s.flip(1, 0, flipped)
        src = s._sources[1]
        for c, position in [(1, HEAD), (0, MOUTH)]:
            n = len(src.drawing.curves[c])
            for entry in [0, 1, n - 1, int(rng.integers(n)), 0.0, 0.25, float(rng.random())]:
                arranged = src.to_arranged(c, entry)
                assert src.from_arranged(c, arranged) == pytest.approx(entry, abs=1e-12) or (
                    entry == 0.0 and src.from_arranged(c, arranged) in (0, n - 1)
                )
                # the same place: an int is the file point itself
                if isinstance(entry, int):
                    assert np.array_equal(s.point_of(1, position, arranged), src.drawing.curves[c][entry])


def test_anchors_stay_on_their_points_when_curves_are_flipped_or_restarted():
    s = fixed_session()
    aid = s.add_anchor(HEAD, [14, 0, 13])
    frac = s.add_anchor(MOUTH, [0.3, 0.3, 0.3])
    before = {a["id"]: [s.point_of(k, a["curve"], e) for k, e in enumerate(a["points"])] for a in s.anchors}
    s.flip(1, 1)
    s.set_start(1, 1, 20)
    s.flip(1, 0)
    after = {a["id"]: [s.point_of(k, a["curve"], e) for k, e in enumerate(a["points"])] for a in s.anchors}
    for i in (aid, frac):
        assert np.allclose(before[i], after[i], atol=1e-9)
    head_b = s.anchors[0]["points"][1]
    assert head_b == (20 - 0) % 56  # file point 0 is now 20 steps back from the start (point 20)


def test_reordering_after_an_anchor_is_reported_and_the_anchor_unused():
    s = fixed_session()
    s.add_anchor(NOSE, [1, 1, 1])
    s.place(1, 2, LEFT_EYE)  # swap b's eyes: positions 1 and 2 change, the nose stays
    assert s.register_anchors()[0] == [(NOSE, [1, 1, 1])]
    s.place(1, 4, MOUTH)  # b's nose moves to the mouth's position
    assert s.register_anchors() == ([], [])
    warn = [i for i in s.report().general if i.level == "warning"]
    assert len(warn) == 1 and warn[0].text.startswith(
        "Anchor 1 is on curve 4 in \u201cface-a.svg\u201d but on curve 5 in \u201cface-b.svg\u201d"
    )
    s.place(1, 4, NOSE)
    assert s.register_anchors()[0] == [(NOSE, [1, 1, 1])]
    s.leave_out(2, 4)
    assert "left out of \u201cface-c.svg\u201d" in s.report().general[-1].text or any(
        "left out of \u201cface-c.svg\u201d" in i.text for i in s.report().general
    )


# ---------------------------------------------------------------------------- registration
def test_registered_drawings_share_topology_and_anchors_land_on_one_index():
    s = fixed_session()
    s.match_first()
    picks = {"nose tip": (NOSE, [1, 1, 1]), "head right": (HEAD, [14, 14, 13]), "mouth": (MOUTH, [0.5, 0.4, 0.6])}
    ids = {name: s.add_anchor(c, pts) for name, (c, pts) in picks.items()}
    out = s.registered()
    assert len({(tuple(d.counts), tuple(d.closed)) for d in out}) == 1
    found = s.preview().anchor_points
    assert set(found) == set(ids.values())
    for name, (c, pts) in picks.items():
        j = found[ids[name]]
        assert out[0].offsets[c] <= j < out[0].offsets[c + 1]
        for k, e in enumerate(pts):
            want = s.point_of(k, c, e)
            got = out[k].points[j]
            if isinstance(e, int):
                assert np.array_equal(got, want)  # exactly the clicked vertex
                # independent of anchor_points: that vertex sits at index j and nowhere else
                assert np.flatnonzero(np.all(out[k].points == want, axis=1)).tolist() == [j]
            else:
                assert np.allclose(got, want, atol=1e-9)
    # styles stay with their curves
    assert out[1].style[MOUTH]["stroke"] == "#a0302a"


def test_points_per_curve_and_its_errors():
    s = fixed_session(points_per_curve=40)
    assert all(d.counts == [40] * 5 for d in s.registered())
    s.points_per_curve = [60, 20, 20, 3, 15]
    assert s.registered()[2].counts == [60, 20, 20, 3, 15]
    s.points_per_curve = [10, 10]
    assert "points_per_curve lists 2 counts but the drawings have 5 curves." in s.report().errors
    s.points_per_curve = 2
    s.points_per_curve = None
    s.add_anchor(HEAD, [0, 0, 0])
    s.add_anchor(HEAD, [14, 14, 14])
    s.add_anchor(HEAD, [28, 28, 28])
    s.points_per_curve = 2
    with pytest.raises(ImportSessionError, match="Curve 1: 2 points are too few for 3 anchors"):
        s.registered()


def test_registration_errors_speak_of_anchors_and_files():
    s = fixed_session()
    s.match_first()
    s.add_anchor(MOUTH, [3, 3, 3])
    s.add_anchor(MOUTH, [8, 2, 8])  # before anchor 1 in face-b, after it in the others
    with pytest.raises(ImportSessionError) as err:
        s.registered()
    msg = str(err.value)
    assert "anchors[" not in msg and "drawing 1" not in msg
    assert (
        "The anchors do not fit together. Curve 5, \u201cface-b.svg\u201d: anchors are out of order along the "
        "curve (anchor 2 is not after anchor 1 there, but it is in \u201cface-a.svg\u201d)" in msg
    )
    assert any("out of order" in e for e in s.report().errors)


def test_match_first_flips_and_restarts_from_the_first_drawing():
    s = fixed_session()
    notes = texts(s.report().drawings[1])
    assert "Curve 1 seems to run the other way than in \u201cface-a.svg\u201d: flip it if so." in notes
    assert "Curve 4 seems to run the other way than in \u201cface-a.svg\u201d: flip it if so." in notes
    s.match_first()
    assert s.flipped(1)[1] and s.flipped(1)[4] and not any(s.flipped(2))
    assert [i for d in s.report().drawings for i in d if i.level == "note"] == []
    heads = [s.arranged(k).curves[HEAD][0] for k in range(3)]
    assert all(abs(h[0] - 60) < 1e-6 for h in heads)  # every head now starts at its top
    assert [s.arranged(k).curves[NOSE][0].tolist() for k in range(3)] == [[60, 55], [60, 56], [60, 56]]


def test_to_family_names_and_needs_two_drawings():
    s = fixed_session()
    fam = s.to_family(strategy="paper")
    assert isinstance(fam, Family) and fam.n_d == 3 and fam.names == ["face-a", "face-b", "face-c"]
    assert fam.strategy == "paper"
    with pytest.raises(ImportSessionError, match="at least 2 drawings"):
        ImportSession([FACES[0]]).to_family()


# ---------------------------------------------------------------------------- saving
def test_state_round_trips_through_json_and_the_sidecar(tmp_path):
    s = fixed_session(points_per_curve=30)
    s.match_first()
    s.add_anchor(HEAD, [14, 14, 13])
    s.add_anchor(MOUTH, [0.25, 0.5, 0.75])
    s.leave_out(0, 4)
    s.use(0, 4)
    data = json.loads(json.dumps(s.to_dict()))
    assert data["sources"][0]["svg"] == FACES[0].read_text()
    again = ImportSession.from_dict(data)
    assert again.to_dict() == s.to_dict()
    assert all(a == b for a, b in zip(again.registered(), s.registered()))
    path = s.save(tmp_path / "faces.family.json")
    assert path == tmp_path / "faces.family.json.import.json" == import_state_path(tmp_path / "faces.family.json")
    loaded = ImportSession.load(tmp_path / "faces.family.json")
    assert loaded.to_dict() == s.to_dict() and loaded.anchors == s.anchors


def test_drawings_given_directly_are_saved_as_drawings(tmp_path):
    t = np.linspace(0, 2 * np.pi, 12, endpoint=False)
    ds = [Drawing([np.c_[np.cos(t) * r, np.sin(t)]], closed=True) for r in (1.0, 2.0)]
    s = ImportSession(drawings=ds, names=["round", "wide"])
    s.save(tmp_path / "x.json")
    back = ImportSession.load(tmp_path / "x.json.import.json")
    assert back.names == ["round", "wide"] and back.to_dict()["sources"][1]["drawing"] == ds[1].to_dict()


@pytest.mark.parametrize(
    "edit, message",
    [
        (lambda d: d.update(format="other"), "not an import state"),
        (lambda d: d.update(version=9), "unsupported version 9"),
        (
            lambda d: d["sources"][1].update(order=[0, 0]),
            r"sources\[1\] \(\u201cface-b.svg\u201d\): .*lists file curve 0 twice",
        ),
        (lambda d: d["sources"][1].update(start=[0, 99, 0, 0, 0]), r"sources\[1\].*point 99 is out of range"),
        (lambda d: d["sources"][0].update(flipped=[1, 0, 0, 0, 0]), r"flipped should be 5 true/false values"),
        (lambda d: d["anchors"].append([[0, 1]]), r"anchors\[1\] should have one entry per source"),
        (lambda d: d["anchors"][0].__setitem__(0, [9, 1]), r"anchors\[0\]: bad entry \[9, 1\]"),
    ],
)
def test_a_damaged_state_is_refused_naming_the_field(edit, message):
    s = fixed_session()
    s.add_anchor(HEAD, [1, 1, 1])
    data = json.loads(json.dumps(s.to_dict()))
    edit(data)
    with pytest.raises(ImportSessionError, match=message):
        ImportSession.from_dict(data)


# ---------------------------------------------------------------------------- ImportPanel
def test_panel_messages_change_the_session_and_echo_seq():
    panel = ImportPanel(FACES)
    view = panel.view
    assert [c["name"] for c in view.cards] == panel.session.names
    assert view.summary["ready"] is False and "4 problems" in view.summary["text"]
    uid_b, uid_c = view.cards[1]["uid"], view.cards[2]["uid"]
    seq = 0
    for position, curve in enumerate(FIX_B):
        seq += 1
        send(view, {"type": "place", "uid": uid_b, "curve": curve, "position": position, "seq": seq})
    assert panel.session.order(1) == FIX_B and view.seq == seq
    assert view.cards[1]["curves"][HEAD] == {"file": 1, "closed": True, "n": 56, "flipped": False, "start": 0}
    panel.session.set_order(2, FIX_C)
    send(view, {"type": "flip", "uid": uid_b, "curve": 4, "seq": 10})
    send(view, {"type": "start", "uid": uid_b, "curve": 1, "point": 28, "seq": 11})
    assert panel.session.flipped(1)[4] and panel.session.starts(1)[1] == 28
    assert view.cards[1]["curves"][NOSE]["flipped"] is True
    send(view, {"type": "leave_out", "uid": uid_c, "curve": 1, "seq": 12})
    assert view.cards[2]["left"] == [{"file": 1, "closed": False, "n": 13}] and not view.summary["ready"]
    send(view, {"type": "use", "uid": uid_c, "curve": 1, "seq": 13})
    assert view.summary["ready"] is True
    # a message about a removed drawing is dropped, and still echoed
    send(view, {"type": "remove", "uid": uid_c, "seq": 14})
    send(view, {"type": "flip", "uid": uid_c, "curve": 0, "seq": 15})
    assert panel.session.names == ["face-a.svg", "face-b.svg"] and view.seq == 15
    assert view.status == "That drawing was removed; nothing changed."
    # a bad value gives an error status, not an exception
    send(view, {"type": "place", "uid": uid_b, "curve": 9, "position": 0, "seq": 16})
    assert view.status.startswith("Could not move that curve: ") and "file curve 9 is out of range" in view.status
    assert view.seq == 16
    send(view, {"type": "family", "seq": 17})
    assert isinstance(panel.family, Family) and panel.family.n_d == 2
    assert view.summary["family"].startswith("Family(2 drawings")


def test_upload_adds_files_to_the_session():
    panel = ImportPanel()
    assert "No drawings yet" in panel.view.summary["issues"][0]["text"]
    panel.upload.value = tuple(
        {
            "name": p.name,
            "type": "image/svg+xml",
            "size": p.stat().st_size,
            "content": memoryview(p.read_bytes()),
            "last_modified": datetime.datetime(2024, 5, 1, tzinfo=datetime.timezone.utc),
        }
        for p in FACES[:2]
    )
    assert panel.session.names == ["face-a.svg", "face-b.svg"]
    assert panel.upload.value == () and panel.view.status == "Added face-a.svg, face-b.svg."
    assert len(panel.view.cards) == 2


def test_unknown_keyword_is_refused():
    with pytest.raises(TypeError, match="did you mean 'tolerance'"):
        ImportPanel(tolerence=0.2)
    with pytest.raises(TypeError, match="not a Drawing"):
        CorrespondenceEditor([1, 2])


def test_panel_save_and_load(tmp_path):
    panel = ImportPanel(FACES[:2])
    panel.session.set_order(1, FIX_B)
    panel.session.match_first()
    panel.session.add_anchor(HEAD, [14, 14])
    with pytest.raises(ImportSessionError, match="no family to save yet"):
        panel.save(tmp_path / "f.json")
    fam = panel.to_family()
    panel.save(tmp_path / "f.json")
    assert (tmp_path / "f.json").is_file() and (tmp_path / "f.json.import.json").is_file()
    again = ImportPanel.load(tmp_path / "f.json")
    assert again.session.to_dict() == panel.session.to_dict()
    assert np.array_equal(again.family.example_points, fam.example_points)
    # a family from a different import is flagged
    other = ImportPanel(FACES[:2])
    other.session.set_order(1, FIX_B)
    other.to_family().save(tmp_path / "g.json")
    panel.save_import_state(tmp_path / "g.json")
    with pytest.warns(UserWarning, match="does not give the drawings of"):
        ImportPanel.load(tmp_path / "g.json")


# ---------------------------------------------------------------------------- CorrespondenceEditor
def test_editor_messages_add_move_delete_and_stale_clicks():
    s = fixed_session()
    s.match_first()
    ed = CorrespondenceEditor(s)
    uids = [d["uid"] for d in ed.drawings]
    arr = ed.arrangement
    add = {"type": "add", "arrangement": arr, "seq": 1, "picks": [{"uid": u, "curve": NOSE, "point": 1} for u in uids]}
    send(ed, add)
    assert ed.status == "Added anchor 1." and ed.seq == 1
    [a] = ed.anchors
    assert a["points"] == [1, 1, 1] and a["used"] and a["xy"][0] == [55.0, 70.0]
    j = dict(map(tuple, ed.preview["anchors"]))[a["id"]]
    assert ed.anchor_points == {a["id"]: j}
    # a click against an older arrangement is dropped with a message
    s.flip(1, 1)
    send(ed, {**add, "seq": 2})
    assert len(ed.anchors) == 1 and ed.status.startswith("The drawings changed") and ed.seq == 2
    assert ed.arrangement == s.arrangement != arr
    # picks on different curves are refused
    send(
        ed,
        {
            **add,
            "arrangement": ed.arrangement,
            "seq": 3,
            "picks": [{"uid": u, "curve": c, "point": 1} for u, c in zip(uids, [0, 0, 1])],
        },
    )
    assert ed.status.startswith("Could not add that anchor: an anchor's points must be on the same curve")
    send(ed, {"type": "move", "id": a["id"], "uid": uids[2], "point": 0.5, "arrangement": ed.arrangement, "seq": 4})
    assert ed.anchors[0]["points"][2] == pytest.approx(0.5)
    send(ed, {"type": "points_per_curve", "value": 24, "seq": 5})
    assert s.points_per_curve == 24 and ed.preview["n_points"] == 120
    send(ed, {"type": "delete", "id": a["id"], "seq": 6})
    send(ed, {"type": "delete", "id": a["id"], "seq": 7})  # a second view's late delete
    assert ed.anchors == [] and ed.seq == 7 and ed.status == "Deleted anchor 1."
    send(ed, {"type": "family", "seq": 8})
    assert isinstance(ed.family, Family) and ed.family.template.counts == [24] * 5


def test_editor_on_drawings_and_shared_with_a_panel():
    t = np.linspace(0, 2 * np.pi, 16, endpoint=False)
    ds = [Drawing([np.c_[np.cos(t) * r, np.sin(t)], [[0, 0], [1, 1]]], closed=[True, False]) for r in (1, 2)]
    ed = CorrespondenceEditor(ds, names=["a", "b"], points_per_curve=10)
    assert [d["name"] for d in ed.drawings] == ["a", "b"] and ed.preview["n_points"] == 20
    panel = ImportPanel(FACES[:2])
    shared = panel.correspondence()
    assert shared.session is panel.session
    assert shared.preview["error"] is not None  # b's curves are not in order yet
    panel.session.set_order(1, FIX_B)
    assert shared.preview["error"] is None and shared.drawings[1]["counts"] == panel.session.arranged(1).counts


def test_editor_load_reopens_the_state(tmp_path):
    s = fixed_session()
    s.add_anchor(HEAD, [14, 14, 13])
    ed = CorrespondenceEditor(s)
    ed.to_family()
    ed.save(tmp_path / "fam.json")
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        again = CorrespondenceEditor.load(tmp_path / "fam.json")
    assert again.anchors == ed.anchors and again.family.n_d == 3
