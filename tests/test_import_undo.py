"""Undoing a curve edit gives back the arrangement and anchors exactly as they were before it (and before
the matching Apply runs after it), also after a save and reload; anchors placed after the edit are
carried back and kept while they still sit on one curve in every drawing."""

from __future__ import annotations

import copy

import numpy as np
import pytest

import sfwidgets as sf
from sfwidgets.geometry.correspondence import Proposal, ProposalError
from sfwidgets.importing import ImportSessionError
from sfwidgets.importing.automatic import match_automatically
from sfwidgets.importing.curve_edits import undo_text
from sfwidgets.importing.proposals import apply_found_proposals

ARM = 2  # the figure's left arm


def _two_strokes(d: sf.Drawing, c: int, at: int) -> sf.Drawing:
    pts = d.curves[c]
    curves = d.curves[:c] + [pts[: at + 1]] + d.curves[c + 1 :] + [pts[at:]]
    return sf.Drawing(curves, closed=d.closed[:c] + [False] + d.closed[c + 1 :] + [False])


STROKE = np.array([[500.0, 500.0], [520.0, 530.0], [540.0, 505.0]])


@pytest.fixture(scope="module")
def figure_svgs():
    """Three figures: the third's left arm in two strokes, the second and third with an extra doodle each
    (Match automatically proposes a drop in the second, a merge and a drop in the third)."""
    ex = sf.examples.load("figure")
    drawings = list(ex.drawings[:3])
    drawings[2] = _two_strokes(drawings[2], ARM, 10)
    for k, doodle in ((1, STROKE), (2, STROKE - [300.0, -40.0])):
        drawings[k] = sf.Drawing(drawings[k].curves + [doodle], closed=drawings[k].closed + [False])
    return [d.to_svg() for d in drawings]


def _state(s: sf.ImportSession):
    """Everything an undo must give back: per drawing the curves and arrangement, and the anchors with
    their ids, list order and exact entries (file curve and arranged)."""
    data = s.to_dict()
    for key in ("undo", "anchor_ids", "next_anchor"):
        data.pop(key, None)
    curves = [[c.tolist() for c in s.source_drawing(k).curves] for k in range(len(s))]
    return data, curves, s.anchors, [s._source(k).matched for k in range(len(s))]


def _author_work(s: sf.ImportSession, c) -> None:
    """What an author does after Match automatically: a manual anchor on the arm the merge will change,
    one elsewhere, an automatic anchor moved and another deleted."""
    merge = next(p for p in c.proposals if p.action == "merge")
    arm = s.order(2).index(next(f for f in merge.curves if f in s.order(2)))
    other = (arm + 1) % len(s.order(0))
    s.add_anchor(arm, [0.3, 0.35, 0.2])
    s.add_anchor(other, [2, 3, 1])
    on_arm = [a["id"] for a in s.anchors if a["curve"] == arm]
    s.move_anchor(on_arm[0], 2, 0.125)
    s.delete_anchor(next(a["id"] for a in s.anchors if a["curve"] == other))
    first = s.order(0)[0]
    s.mark_matched(0, first, 0, flipped=not s.flipped(0)[first])  # a match that the author flipped back


def test_undo_after_apply_gives_back_every_anchor_and_the_arrangement_exactly(figure_svgs):
    s = sf.ImportSession(figure_svgs)
    c = match_automatically(s)
    _author_work(s, c)
    before = _state(s)
    merge = [p for p in c.proposals if p.action == "merge"]
    apply_found_proposals(s, c, merge)
    assert _state(s)[2] != before[2]  # the matching after the merge replaced the arm's anchors
    result = s.undo_edit(2)
    assert result["action"] == "merge" and result["restored"] is True and result["anchors_removed"] == []
    after = _state(s)
    assert after[0] == before[0]  # arrangement, and anchors' file entries in their order
    assert after[1] == before[1] and after[3] == before[3]
    assert after[2] == before[2]  # ids, labels, positions, arranged entries: exactly, no tolerance
    assert s.curve_edits(2) == [] and s.to_dict() == before[0]  # nothing left to undo: saved as before


def test_undo_after_a_save_and_reload_gives_back_the_anchors(figure_svgs, tmp_path):
    s = sf.ImportSession(figure_svgs)
    c = match_automatically(s)
    _author_work(s, c)
    before = _state(s)
    apply_found_proposals(s, c, [p for p in c.proposals if p.action == "merge"])
    path = s.save(tmp_path / "fam.sfw")
    back = sf.ImportSession.load(path)
    assert back.to_dict() == s.to_dict() and back.to_dict()["version"] == 2
    assert [a["id"] for a in back.anchors] == [a["id"] for a in s.anchors]  # ids survive the reload
    assert back.undo_edit(2)["restored"] is True
    assert _state(back) == before


def test_apply_all_is_one_step_undone_from_either_drawing(figure_svgs):
    s = sf.ImportSession(figure_svgs)
    c = match_automatically(s)
    assert sorted((p.action, p.drawing) for p in c.proposals) == [("drop", 1), ("drop", 2), ("merge", 2)]
    _author_work(s, c)
    before = _state(s)
    apply_found_proposals(s, c, c.proposals)
    assert len(s.curve_edits(1)) == 1 and len(s.curve_edits(2)) == 2
    assert s.undone_with(1) == [2] and s.undone_with(2) == [1] and s.undone_with(0) == []
    result = s.undo_edit(1)  # the drop's card: the merge and drop of the same Apply all go with it
    assert result["action"] == "drop" and [k for k, _ in result["undone"]] == [1, 2, 2]
    assert _state(s) == before and s.curve_edits(2) == []
    words = undo_text(s.names, 1, result)
    assert words.startswith("Undid the last edit of drawing 2.svg: dropped file curve 6.")
    assert "Undone with it (applied together): drawing 3.svg: " in words and "merged file curves 2 and 6" in words
    assert "as they were before" in words


def test_anchors_placed_after_the_edit_are_kept_while_they_fit(figure_svgs):
    s = sf.ImportSession(figure_svgs)
    c = match_automatically(s)
    merge = next(p for p in c.proposals if p.action == "merge")
    used = next(f for f in merge.curves if f in s.order(2))  # the stroke in use; the other waits, left out
    first, second = (s.source_drawing(2).curves[f].copy() for f in sorted(merge.curves, key=lambda f: f != used))
    before = _state(s)
    apply_found_proposals(s, c, [merge])
    p = next(q for q in range(len(s.order(2))) if len(s.arranged(2).curves[q]) == len(first) + len(second) - 1)
    merged = s.arranged(2).curves[p]
    on = [int(np.argmin(np.linalg.norm(merged - part[len(part) // 2], axis=1))) for part in (first, second)]
    kept = s.add_anchor(p, [0.5, 0.5, on[0]])  # on the stroke that was in use: still fits after undo
    lost = s.add_anchor(p, [0.6, 0.6, on[1]])  # on the stroke that was left out: no longer on one curve
    elsewhere = s.add_anchor((p + 1) % len(s.order(0)), [1, 1, 1])
    label = {a["id"]: a["label"] for a in s.anchors}
    xy = {a["id"]: [s.point_of(k, a["positions"][k], a["points"][k]) for k in range(3)] for a in s.anchors}
    result = s.undo_edit(2)
    assert result["anchors_removed"] == [label[lost]]
    views = {a["id"]: a for a in s.anchors}
    assert lost not in views and kept in views and elsewhere in views
    assert s.anchors[: len(before[2])] == before[2]  # the earlier anchors exactly, the kept ones after them
    for i in (kept, elsewhere):
        a = views[i]
        assert a["curve"] is not None
        assert all(np.allclose(s.point_of(k, a["positions"][k], a["points"][k]), xy[i][k]) for k in range(3))
    assert f"Anchor {label[lost]}, placed after the edit, was removed" in undo_text(s.names, 2, result)


def test_an_edit_in_another_drawing_since_falls_back_to_carrying_the_anchors():
    line = np.column_stack([np.linspace(0, 4, 5), np.zeros(5)])
    d = sf.Drawing([line[:3], line[2:], line + 5], closed=[False, False, False])
    s = sf.ImportSession(drawings=[d, d])
    a = s.add_anchor(0, [1, 1])
    s.merge_curves(0, 0, 1)
    s.merge_curves(1, 0, 1)
    assert s.undone_with(0) == s.undone_with(1) == []  # two steps, one drawing each
    result = s.undo_edit(0)  # drawing 1 was edited since: only this edit, anchors carried along
    assert result["restored"] is False and [(k, r["curves"]) for k, r in result["undone"]] == [(0, [0, 1])]
    assert result["anchors_removed"] == []
    assert "carried back along the curves" in undo_text(s.names, 0, result)
    assert s.undo_edit(1)["restored"] is False  # its step knew drawing 0 merged: it cannot come back exactly
    assert s.anchors[0]["id"] == a and s.anchors[0]["points"] == [1, 1]
    s.merge_curves(0, 0, 1)
    s.merge_curves(1, 0, 1)
    assert s.undo_edit(1)["restored"] is True and s.undo_edit(0)["restored"] is True  # last first: exact


def test_version_1_and_earlier_version_2_files_still_load(figure_svgs, tmp_path):
    s = sf.ImportSession(figure_svgs)
    c = match_automatically(s)
    v1 = s.to_dict()
    assert v1["version"] == 1 and "undo" not in v1 and "anchor_ids" not in v1
    assert sf.ImportSession.from_dict(v1).to_dict() == v1
    apply_found_proposals(s, c, [p for p in c.proposals if p.action == "merge"])
    v2 = s.to_dict()
    assert v2["version"] == 2 and len(v2["undo"]) == 1
    older = {k: v for k, v in v2.items() if k not in ("undo", "anchor_ids", "next_anchor")}  # as written before
    back = sf.ImportSession.from_dict(older)
    assert back.to_dict() == older
    assert back.undo_edit(2)["restored"] is False and back.curve_edits(2) == []  # undone as before: by the curves
    bad = s.to_dict()
    bad["undo"][0]["sources"][1]["order"] = [0, 99]
    with pytest.raises(ImportSessionError, match=r"undo\[0\], sources\[1\]: order should list distinct file curves"):
        sf.ImportSession.from_dict(bad)
    bad = s.to_dict()
    bad["anchor_ids"] = bad["anchor_ids"][:-1]
    with pytest.raises(ImportSessionError, match="anchor_ids should be"):
        sf.ImportSession.from_dict(bad)


def test_the_panel_undo_lists_the_proposals_again_and_says_what_came_back(figure_svgs):
    panel = sf.ImportPanel(files=figure_svgs)
    panel.match_automatically()
    texts = [p.text for p in panel.proposals]
    before = _state(panel.session)
    panel.view._on_msg(panel.view, {"type": "apply_proposal", "all": True, "seq": 1}, [])
    assert panel.proposals == [] and panel.session.report().ok
    assert [c["undo_with"] for c in panel.view.cards] == [[], ["drawing 3.svg"], ["drawing 2.svg"]]
    uid = panel.session.uid(2)
    panel.view._on_msg(panel.view, {"type": "undo_edit", "uid": uid, "seq": 2}, [])
    assert _state(panel.session) == before and [p.text for p in panel.proposals] == texts
    assert "Undone with it (applied together): drawing 2.svg: dropped file curve 6" in panel.view.status
    assert panel.view.cards[2].get("edits") == [] and len(panel.view.summary["proposals"]) == 3


def test_clashing_proposals_are_refused_before_any_edit(figure_svgs):
    """Every proposal is checked before the first edit is made: a clash leaves the session untouched."""
    s = sf.ImportSession(figure_svgs)
    c = match_automatically(s)
    merge = next(p for p in c.proposals if p.action == "merge")
    clash = Proposal("drop", merge.drawing, (merge.curves[1],), (), "drop the merge's second stroke")
    c.proposals.append(clash)  # as if the match had proposed both
    before = _state(s)
    gone = merge.curves[1]
    with pytest.raises(ProposalError, match=rf"“drawing 3.svg”, input curve {gone}: two proposals change curve {gone}"):
        apply_found_proposals(s, c, [p for p in c.proposals if p.action == "drop" and p.drawing == 1] + [merge, clash])
    assert _state(s) == before and s.curve_edits(1) == s.curve_edits(2) == []


def _damaged(data: dict, where: str, value):
    """``data`` with the field at path ``where`` ("undo.0.sources.1.order") set to ``value``."""
    *path, last = [int(p) if p.isdigit() else p for p in where.split(".")]
    node = data
    for p in path:
        node = node[p]
    node[last] = value
    return data


@pytest.fixture(scope="module")
def merged_state(figure_svgs):
    """The saved state of a session after Match automatically and its merge applied (one undo step)."""
    s = sf.ImportSession(figure_svgs)
    c = match_automatically(s)
    apply_found_proposals(s, c, [p for p in c.proposals if p.action == "merge"])
    return s.to_dict()


@pytest.mark.parametrize(
    "where, value, message",
    [
        ("undo", {}, "import state: undo should be a list of steps"),
        ("next_anchor", -1, "next_anchor should be a non-negative int"),
        ("undo.0.sources", [], r"import state: undo\[0\]: should be an object with one entry per source \(3\)"),
        ("undo.0.sources.0", [], r"sources\[0\]: should be an object"),
        ("undo.0.sources.2.edits", [0, 9], r"edits \[0, 9\] should be counts with 0 <= before <= after <= 1"),
        ("undo.0.sources.2.edits", [1], "edits should be"),
        ("undo.0.sources.1.order", [0, 0], r"order should list distinct file curves 0\.\.6, got \[0, 0\]"),
        ("undo.0.sources.1.flipped", [True], "flipped should be 7 true/false values"),
        ("undo.0.sources.1.start", [0] * 6, "start should be 7 point indices"),
        (
            "undo.0.sources.1.start",
            [0, 0, 3, 0, 0, 0, 0],
            r"undo\[0\], sources\[1\]: start\[2\] = 3 does not fit file curve 2",
        ),
        ("undo.0.sources.1.matched", [[0, 1, 0, 0]], r"matched should list \[file curve, output curve"),
        ("undo.0.sources.1.matched", [[7, 1, False, 0]], r"matched should list \[file curve, output curve"),
        ("undo.0.end_id", "x", r"undo\[0\]: end_id should be a non-negative anchor id"),
        ("undo.0.anchors", {}, r"undo\[0\]: anchors should be a list$"),
        ("undo.0.anchors.0", [999, [None, None, None]], r"anchors\[0\]: should be \[anchor id below end_id"),
        ("undo.0.anchors.0.0", "END", r"anchors\[0\]: should be \[anchor id below end_id"),
        ("undo.0.sources.0.start.0", "POINTS", r"start\[0\] = \d+ does not fit file curve 0"),
        ("undo.0.anchors.0.1", [None], r"anchors\[0\]: should have one entry per source \(3\)"),
        ("undo.0.anchors.0.1.0", [0], "expected \\[file curve, point\\]"),
        ("undo.0.anchors.0.1.0", [99, 0], r"undo\[0\], anchors\[0\]: file curve 99 is out of range \(0..5\)"),
        ("undo.0.anchors.0.1.0", [0, 1.5], "entry 1.5 on file curve 0 is neither a point index"),
        ("undo.0.anchors.1.0", 0, r"anchor ids \[0, 0, .*\] repeat"),
    ],
)
def test_a_damaged_undo_step_names_the_bad_field(merged_state, where, value, message):
    data = copy.deepcopy(merged_state)
    assert data["undo"][0]["anchors"][0][0] == 0  # the first saved anchor has id 0
    if value == "END":  # the first id the step did not make
        value = data["undo"][0]["end_id"]
    elif value == "POINTS":  # one past the last point of the ring
        value = len(sf.ImportSession.from_dict(copy.deepcopy(merged_state)).source_drawing(0).curves[0])
    with pytest.raises(ImportSessionError, match=message):
        sf.ImportSession.from_dict(_damaged(data, where, value))


def test_a_saved_step_anchor_may_lack_a_point(merged_state):
    """An anchor placed before a drawing was added has no point there: its step still loads and undoes."""
    data = copy.deepcopy(merged_state)
    data["undo"][0]["anchors"][0][1][0] = None
    back = sf.ImportSession.from_dict(data)
    assert back.undo_edit(2)["restored"] is True
    assert back.anchors[0]["points"][0] is None and back.anchors[0]["points"][1] is not None
