"""Kill tests for `sfwidgets.importing.curve_edits`: the behaviours its mutation sample showed untested
(`MUTATION_SAMPLE='*__mutmut_*0' bash scripts/mutation.sh curve_edits`; each test names its mutants)."""

from __future__ import annotations

import numpy as np
import pytest

import sfwidgets as sf
from sfwidgets.importing import ImportSessionError

RED, BLUE, GREEN = ({"stroke": c, "fill": "none"} for c in ("#d00000", "#0000d0", "#00a000"))


def _line(x0, x1, y, n=5):
    return np.column_stack([np.linspace(x0, x1, n), np.full(n, float(y))])


def _session(curves, closed=None, style=None) -> sf.ImportSession:
    closed = closed or [False] * len(curves)
    return sf.ImportSession(drawings=[sf.Drawing(curves, closed=closed, style=style)])


def test_merged_and_split_curves_keep_their_styles():
    """A split's two parts keep the cut curve's style, the others keep theirs (x_edited__mutmut_50:
    the edited drawing built without styles)."""
    s = _session([_line(0, 4, 0), _line(0, 4, 2), _line(0, 4, 4)], style=[RED, BLUE, GREEN])
    s.split_curve(0, 1, 0.5)
    styles = s.source_drawing(0).style
    assert [st["stroke"] for st in styles] == ["#d00000", "#0000d0", "#0000d0", "#00a000"]
    s.undo_edit(0)
    s.merge_curves(0, 0, 1)
    assert [st["stroke"] for st in s.source_drawing(0).style] == ["#d00000", "#00a000"]


def test_a_drop_then_a_merge_replays_on_load():
    """The dropped curve's index moves with a later merge, also when the edits are replayed from a
    saved state (x_replay__mutmut_20: the moves of the earlier drops forgotten on replay)."""
    s = _session([_line(0, 4, 0), _line(4, 8, 0), _line(0, 4, 4), _line(0, 4, 6)])
    s.drop_curve(0, 3)
    s.merge_curves(0, 0, 1)
    assert s.dropped(0) == [2]
    back = sf.ImportSession.from_dict(s.to_dict())
    assert back.dropped(0) == [2] and len(back.source_drawing(0).curves) == 3


def test_an_anchor_on_a_curve_joined_behind_its_partner_stays_on_its_point():
    """When the second curve is joined in front (the first curve's start meets the second's end),
    an anchor half way along the first stays there (x__merge_pieces__mutmut_40: the first curve's
    piece stretched to twice its length)."""
    s = _session([_line(4, 8, 0), _line(0, 4, 0)])
    a = s.add_anchor(0, [0.5])
    before = s.point_of(0, 0, s.anchors[0]["points"][0])
    s.merge_curves(0, 0, 1)
    view = next(v for v in s.anchors if v["id"] == a)
    np.testing.assert_allclose(s.point_of(0, view["curve"], view["points"][0]), before)
    np.testing.assert_allclose(before, [6.0, 0.0])


def test_an_anchor_at_the_start_of_a_reversed_second_curve_lands_on_the_merged_end():
    """The second curve drawn backwards: an anchor at its start (fraction 0) becomes the merged
    curve's last point, an index, so the session saves and loads (x__moved_entry__mutmut_80: '>' for
    '>=' kept the fraction 1.0, which a saved state refuses: the author's session would not reopen)."""
    s = _session([_line(0, 4, 0), _line(8, 4, 0)])
    s.add_anchor(1, [0.0])  # (8, 0), the second curve's start, as an arc fraction
    s.merge_curves(0, 0, 1)
    back = sf.ImportSession.from_dict(s.to_dict())
    entry = back.anchors[0]["points"][0]
    assert entry == len(back.source_drawing(0).curves[0]) - 1
    np.testing.assert_allclose(back.point_of(0, 0, entry), [8.0, 0.0])


def test_saved_edit_errors_name_what_is_wrong():
    """Bad saved edits name the action got, a closed curve's split and an out-of-range drop
    (x_check_record__mutmut_10, _120, _150: the action, the verb and the noun of the messages)."""
    t = np.linspace(0, 2 * np.pi, 8, endpoint=False)
    ring = np.column_stack([np.cos(t), np.sin(t)])
    s = _session([ring, _line(0, 4, 0)], closed=[True, False])
    data = s.to_dict()
    for edit, message in [
        ({"action": "squash", "curve": 1}, r"unknown edit 'squash'; accepted: merge, split, drop"),
        ({"action": "split", "curve": 0, "at": 0.5}, r"file curve 0 is closed; only open curves can be split"),
        ({"action": "drop", "curve": 9}, r"edit 1: .*file curve 9 is out of range \(it has 2 curves"),
    ]:
        data["sources"][0]["edits"] = [edit]
        data["version"] = 2
        with pytest.raises(ImportSessionError, match=message):
            sf.ImportSession.from_dict(data)


def test_merge_records_keep_both_flips_through_a_save_for_undo(older):
    """A merge saves both curves' directions, so an undo after a load flips them back as they were
    (x_check_record__mutmut_70: the first curve's flip read from another key)."""
    s = _session([_line(0, 4, 0), _line(4, 8, 0), _line(0, 4, 4)])
    s.flip(0, 0)
    s.flip(0, 1)
    s.merge_curves(0, 0, 1)
    back = older(s)  # undone by the curves: the record's flips are all it has
    assert back.curve_edits(0)[0]["first_flipped"] is True and back.curve_edits(0)[0]["second_flipped"] is True
    assert back.undo_edit(0)["restored"] is False
    assert back.flipped(0) == [True, True, False]


def test_restoring_edits_is_an_arrangement_change():
    """Widgets redraw the cards on `arrangement`: restoring saved edits bumps it
    (xǁCurveEditsǁrestore_edits__mutmut_10: the change reported as no arrangement change)."""
    s = _session([_line(0, 4, 0), _line(4, 8, 0)])
    before = s.arrangement
    s.restore_edits(0, [{"action": "merge", "curves": [0, 1]}])
    assert s.arrangement > before and len(s.source_drawing(0).curves) == 1


def test_an_edit_and_its_undo_are_arrangement_changes():
    """Widgets redraw the cards on `arrangement`: a merge and its undo each bump it
    (xǁCurveEditsǁ_edit_now__mutmut_80: a merge reported as no arrangement change)."""
    s = _session([_line(0, 4, 0), _line(4, 8, 0)])
    before = s.arrangement
    s.merge_curves(0, 0, 1)
    merged = s.arrangement
    s.undo_edit(0)
    assert before < merged < s.arrangement
