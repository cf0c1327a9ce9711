"""ImportSession's curve edits (merge, split, drop): the curves, the arrangement and anchors moved along,
undo, the saved state, and Match automatically's proposals carried out on the session."""

from __future__ import annotations

import numpy as np
import pytest

import sfwidgets as sf
from sfwidgets.geometry.correspondence import ProposalError
from sfwidgets.geometry.correspondence.fixes import cut, joined
from sfwidgets.importing import ImportSessionError
from sfwidgets.importing.automatic import match_automatically, matching_inputs
from sfwidgets.importing.proposals import apply_found_proposals


def _line(x0, x1, y, n=5):
    return np.column_stack([np.linspace(x0, x1, n), np.full(n, float(y))])


def _drawing() -> sf.Drawing:
    """A ring, a line in two strokes that meet end to end (the second drawn backwards), and a lone line."""
    t = np.linspace(0, 2 * np.pi, 12, endpoint=False)
    ring = np.column_stack([np.cos(t), np.sin(t)]) * 2 + 10
    return sf.Drawing(
        [ring, _line(0, 4, 0), _line(8, 4, 0), _line(0, 6, 5, 4)],
        closed=[True, False, False, False],
    )


def _session(*drawings):
    return sf.ImportSession(drawings=list(drawings) or [_drawing()])


def _xy(s, k=0):
    """Every anchor's (x, y) in drawing k, by anchor id (None where it is not on a used curve)."""
    out = {}
    for a in s.anchors:
        p, e = a["positions"][k], a["points"][k]
        out[a["id"]] = None if p is None else s.point_of(k, p, e)
    return out


# undone by its step (exact), or by the curves as after opening a file saved before undo steps
BY = pytest.mark.parametrize("by_curves", [False, True], ids=["step", "by-curves"])


@BY
def test_merge_joins_the_strokes_keeps_the_arrangement_and_the_anchors_points(by_curves, older):
    s = _session()
    s.flip(0, 3)
    s.set_start(0, 0, 4)
    s.set_order(0, [3, 1, 0, 2])
    ids = [s.add_anchor(0, [0.5]), s.add_anchor(1, [3]), s.add_anchor(2, [0.25]), s.add_anchor(3, [0.25])]
    before = _xy(s)
    moved = s.merge_curves(0, 1, 2)
    d = s.source_drawing(0)
    assert len(d.curves) == 3 and np.array_equal(d.curves[1], joined(_line(0, 4, 0), _line(8, 4, 0)))
    assert moved == {0: 0, 1: 1, 2: 1, 3: 2}
    assert s.order(0) == [2, 1, 0] and s.flipped(0) == [False, False, True] and s.starts(0)[0] == 4
    assert s.curve_edits(0)[0]["second_position"] == 3  # curve 2 was in use: undo puts it back there
    after = _xy(s)
    for i in ids:
        assert np.allclose(after[i], before[i])
    assert s.curve_edits(0)[0]["curves"] == [1, 2] and s.report().ok
    s = older(s) if by_curves else s
    assert (
        s.undo_edit(0)["restored"] is not by_curves
    )  # curve 2 was in use: it comes back to its place, and every anchor to its point
    assert s.order(0) == [3, 1, 0, 2] and s.flipped(0) == [False, False, False, True]
    assert all(np.allclose(_xy(s)[i], before[i]) for i in ids)


def test_split_cuts_where_asked_and_the_second_part_waits_left_out():
    s = _session()
    s.flip(0, 1)
    a = s.add_anchor(1, [0.7])  # position 1 is file curve 1, flipped
    b = s.add_anchor(3, [2])  # the lone line: its index moves
    before = _xy(s)
    moved = s.split_curve(0, 1, 0.4)
    d = s.source_drawing(0)
    first, second = cut(_line(0, 4, 0), 0.4)
    assert len(d.curves) == 5 and np.array_equal(d.curves[1], first) and np.array_equal(d.curves[2], second)
    assert moved == {0: 0, 1: 1, 2: 3, 3: 4}
    assert s.order(0) == [0, 1, 3, 4] and s.left_out(0) == [2] and s.flipped(0)[1:3] == [True, True]
    after = _xy(s)
    assert np.allclose(after[a], before[a]) and np.allclose(after[b], before[b])


@BY
def test_undo_gives_back_the_curves_arrangement_and_anchor_points(by_curves, older):
    s = _session()
    s.flip(0, 2)
    s.leave_out(0, 2)
    ids = [s.add_anchor(1, [0.3]), s.add_anchor(2, [1])]
    before, flips = _xy(s), s.flipped(0)
    s.split_curve(0, 1, 0.5)
    s.merge_curves(0, 1, 3)  # the first part of the split with the right stroke
    s.drop_curve(0, 3)  # the lone line, in use
    s = older(s) if by_curves else s
    assert s.dropped(0) == [3] and s.order(0) == [0, 1]
    assert s.undo_edit(0)["action"] == "drop" and s.order(0) == [0, 1, 3] and s.dropped(0) == []
    s.undo_edit(0)
    s.undo_edit(0)
    d = s.source_drawing(0)
    assert [c.tolist() for c in d.curves] == [c.tolist() for c in _drawing().curves]
    assert s.order(0) == [0, 1, 3] and s.curve_edits(0) == [] and s.flipped(0) == flips
    after = _xy(s)
    assert all(np.allclose(after[i], before[i]) for i in ids)
    with pytest.raises(ValueError, match="has no curve edits to undo"):
        s.undo_edit(0)


def test_bad_edits_name_the_drawing_and_curve():
    s = _session()
    with pytest.raises(ValueError, match=r"“drawing 1”: file curve 0 is closed; only open curves can be merged"):
        s.merge_curves(0, 0, 1)
    with pytest.raises(IndexError, match=r"“drawing 1”: file curve 9 is out of range \(it has 4 curves, 0..3\)"):
        s.split_curve(0, 9, 0.5)
    with pytest.raises(ValueError, match=r"at=1.0 must be an arc fraction in \(0, 1\)"):
        s.split_curve(0, 1, 1.0)
    s.drop_curve(0, 3)
    with pytest.raises(ValueError, match="file curve 3 was dropped; undo that drop before editing it"):
        s.split_curve(0, 3, 0.5)
    assert s.curve_edits(0) == [{"action": "drop", "curve": 3, "position": 3}]


def test_edits_are_saved_and_replayed_on_load_and_old_states_load_unchanged(tmp_path):
    s = _session()
    plain = s.to_dict()
    assert plain["version"] == 1 and "edits" not in plain["sources"][0]  # no edits: as before
    old = sf.ImportSession.from_dict(plain)
    assert old.curve_edits(0) == [] and old.order(0) == [0, 1, 2, 3]
    s.merge_curves(0, 1, 2)
    s.drop_curve(0, 2)
    s.add_anchor(1, [0.75])
    path = s.save(tmp_path / "fam.sfw")
    back = sf.ImportSession.load(path)
    assert back.to_dict() == s.to_dict() and back.to_dict()["version"] == 2
    assert back.dropped(0) == [2] and np.array_equal(back.source_drawing(0).curves[1], s.source_drawing(0).curves[1])
    assert np.allclose(_xy(back)[0], _xy(s)[0])
    back.undo_edit(0)
    back.undo_edit(0)  # undo works after a load
    assert len(back.source_drawing(0).curves) == 4
    data = s.to_dict()
    data["sources"][0]["edits"][0]["curves"] = [1, 9]
    with pytest.raises(
        ImportSessionError, match=r"sources\[0\] \(“drawing 1”\): edit 1: .*file curve 9 is out of range"
    ):
        sf.ImportSession.from_dict(data)
    data["version"] = 3
    with pytest.raises(ImportSessionError, match="unsupported version 3"):
        sf.ImportSession.from_dict(data)


ARM = 2  # the figure's left arm


def _two_strokes(d: sf.Drawing, c: int, at: int) -> sf.Drawing:
    pts = d.curves[c]
    curves = d.curves[:c] + [pts[: at + 1]] + d.curves[c + 1 :] + [pts[at:]]
    return sf.Drawing(curves, closed=d.closed[:c] + [False] + d.closed[c + 1 :] + [False])


@pytest.fixture(scope="module")
def figure_svgs():
    ex = sf.examples.load("figure")
    drawings = list(ex.drawings[:3])
    drawings[2] = _two_strokes(drawings[2], ARM, 10)
    return [d.to_svg() for d in drawings]


def test_a_merge_proposal_becomes_an_edit_and_the_author_work_elsewhere_stays(figure_svgs):
    s = sf.ImportSession(figure_svgs)
    c = match_automatically(s)
    merge = [p for p in c.proposals if p.action == "merge"]
    assert len(merge) == 1 and len(s.order(2)) == 6 and len(s.left_out(2)) == 1
    # the author's work on a curve the merge does not touch: a flip and an anchor
    p0 = next(p for p in range(6) if s.order(2)[p] not in merge[0].curves)
    s.flip(0, s.order(0)[p0])
    for a in [a for a in s.anchors if a["curve"] == p0]:
        s.delete_anchor(a["id"])
    kept = s.add_anchor(p0, [0.5, 0.5, 0.5])
    flips = [s.flipped(k)[s.order(k)[p0]] for k in range(3)]
    new = apply_found_proposals(s, c, merge)
    assert new.proposals == [] and s.report().ok and s.left_out(2) == []
    assert [len(s.source_drawing(k).curves) for k in range(3)] == [6, 6, 6]
    assert s.curve_edits(2)[0]["action"] == "merge"
    assert [s.flipped(k)[s.order(k)[p0]] for k in range(3)] == flips  # the author's flip kept
    assert any(a["id"] == kept and a["curve"] == p0 for a in s.anchors)
    # the merged arm is the figure's arm, vertex for vertex (as read from its SVG)
    arm = sf.Drawing.from_svg(sf.examples.load("figure").drawings[2].to_svg()).curves[ARM]
    assert np.allclose(s.source_drawing(2).curves[ARM], arm)
    with pytest.raises(ProposalError, match=r"“drawing 3.svg”, input curves .* is stale"):
        apply_found_proposals(s, c, merge)  # the curves it names are gone
    assert matching_inputs(s)[1] == [list(range(6))] * 3


def test_drop_proposals_leave_the_curve_out_of_the_next_match():
    ex = sf.examples.load("figure")
    stroke = np.array([[500.0, 500.0], [520.0, 530.0], [540.0, 505.0]])
    drawings = list(ex.drawings[:3])
    drawings[1] = sf.Drawing(drawings[1].curves + [stroke], closed=drawings[1].closed + [False])
    panel = sf.ImportPanel(files=[d.to_svg() for d in drawings])
    panel.match_automatically()
    assert [p.action for p in panel.proposals] == ["drop"]
    assert panel.view.summary["proposals"][0]["action"] == "drop"
    panel.view._on_msg(panel.view, {"type": "apply_proposal", "index": 0, "seq": 3}, [])
    assert panel.view.seq == 3 and panel.view.status.startswith("Applied: ")
    s = panel.session
    assert s.dropped(1) == [6] and panel.proposals == [] and s.report().ok
    assert panel.view.cards[1]["edits"] == ["dropped file curve 6"]
    panel.view._on_msg(panel.view, {"type": "undo_edit", "uid": s.uid(1), "seq": 4}, [])
    assert s.dropped(1) == [] and [p.action for p in panel.proposals] == ["drop"]
    assert panel.view.status.startswith("Undid the last edit of ")
    panel.view._on_msg(panel.view, {"type": "apply_proposal", "index": 5, "seq": 5}, [])
    assert "proposal 5 is out of range (there are 1: 0..0)" in panel.view.status


def test_apply_all_chains_a_merge_and_a_drop_in_one_drawing(figure_svgs):
    stroke = np.array([[500.0, 500.0], [520.0, 530.0], [540.0, 505.0]])
    two = sf.Drawing.from_svg(figure_svgs[2])
    extra = sf.Drawing(two.curves + [stroke], closed=two.closed + [False])  # the arm in two strokes, and a doodle
    panel = sf.ImportPanel(files=[*figure_svgs[:2], extra.to_svg()])
    panel.match_automatically()
    assert sorted((p.action, p.curves) for p in panel.proposals) == [("drop", (7,)), ("merge", (ARM, 6))]
    panel.view._on_msg(panel.view, {"type": "apply_proposal", "all": True, "seq": 2}, [])
    s = panel.session
    assert panel.proposals == [] and s.report().ok, panel.view.status
    # the merge takes file curve 6 away, so the doodle (file curve 7 when proposed) is dropped as curve 6
    assert [r["action"] for r in s.curve_edits(2)] in (["merge", "drop"], ["drop", "merge"])
    assert s.dropped(2) == [6] and len(s.source_drawing(2).curves) == 7
    assert [len(s.order(k)) for k in range(3)] == [6, 6, 6]
    assert np.array_equal(s.source_drawing(2).curves[6], extra.curves[7])
    while s.curve_edits(2):
        panel.undo_edit(2)
    assert sorted(p.action for p in panel.proposals) == ["drop", "merge"]
    assert len(s.source_drawing(2).curves) == 8 and s.dropped(2) == []


def test_a_split_proposal_cuts_the_file_curve_and_its_second_part_is_matched():
    ex = sf.examples.load("figure")
    drawings = [_two_strokes(ex.drawings[0], ARM, 9), ex.drawings[1], _two_strokes(ex.drawings[2], ARM, 9)]
    s = sf.ImportSession([d.to_svg() for d in drawings])
    c = match_automatically(s)
    split = [p for p in c.proposals if p.action == "split"]
    assert len(split) == 1 and split[0].drawing == 1 and len(s.order(1)) == 6
    new = apply_found_proposals(s, c, split)
    assert new.proposals == [] and s.report().ok and [len(s.order(k)) for k in range(3)] == [7, 7, 7]
    assert s.curve_edits(1) == [{"action": "split", "curve": ARM, "at": split[0].at}]
    arm = s.source_drawing(1).curves
    assert np.allclose(arm[ARM][-1], arm[ARM + 1][0])  # the two parts share the cut point
    p = s.order(1).index(ARM + 1)  # the second part sits where the other drawings have the hand piece
    assert s.order(0)[p] == s.order(2)[p] == 6
