"""Correspondence.apply: merge, split and drop proposals carried out on real drawings, then matched again."""

from __future__ import annotations

import numpy as np
import pytest

import sfwidgets as sf
from sfwidgets.geometry.correspondence import ProposalError, apply_proposals, correspond
from sfwidgets.geometry.correspondence.fixes import check_proposals

ARM = 2  # the figure's left arm


def _split(d: sf.Drawing, c: int, at: int) -> sf.Drawing:
    """Drawing d with open curve c cut in two at vertex ``at`` (both parts keep that vertex), the second part last."""
    pts = d.curves[c]
    curves = d.curves[:c] + [pts[: at + 1]] + d.curves[c + 1 :] + [pts[at:]]
    return sf.Drawing(curves, closed=d.closed[:c] + [False] + d.closed[c + 1 :] + [False])


def _figure(seed: int) -> list[sf.Drawing]:
    """Three poses of the figure, each moved, scaled and turned (curve order and directions kept)."""
    rng = np.random.default_rng(seed)
    out = []
    for d in sf.examples.load("figure").drawings[:3]:
        t = np.radians(rng.uniform(-20, 20))
        turn = np.array([[np.cos(t), -np.sin(t)], [np.sin(t), np.cos(t)]])
        out.append(d.with_points(rng.uniform(0.5, 2.0) * d.points @ turn.T + rng.uniform(-100, 100, 2)))
    return out


def _groups(c) -> set[tuple[int, ...]]:
    """Which input curves were matched together, whatever the output order."""
    return {tuple(c.curve_map[k][j] for k in range(len(c.curve_map))) for j in range(len(c.counts))}


def test_a_merge_proposal_is_applied_and_the_drawings_match_as_if_never_split():
    whole = _figure(4)
    split = list(whole)
    split[1] = _split(whole[1], ARM, 10)
    c = correspond(split)
    merges = [p for p in c.proposals if p.action == "merge"]
    assert len(merges) == 1 and merges[0].drawing == 1
    fixed = c.apply(*merges)
    assert fixed.proposals == [] and len(fixed.counts) == 6
    again = correspond(whole)
    assert _groups(fixed) == _groups(again)
    assert [len(d.curves) for d in fixed.inputs] == [6, 6, 6]
    merged = fixed.inputs[1].curves[ARM]  # the halves joined back: the original arm, vertex for vertex
    assert merged.shape == whole[1].curves[ARM].shape and np.allclose(merged, whole[1].curves[ARM])


def test_a_split_proposal_cuts_the_curve_where_the_reference_divides_it():
    whole = _figure(5)
    # the arm is in two pieces in two of three drawings: the reference has them, drawing 1 has one arm
    split = [_split(whole[0], ARM, 9), whole[1], _split(whole[2], ARM, 9)]
    c = correspond(split)
    splits = [p for p in c.proposals if p.action == "split"]
    assert len(splits) == 1 and splits[0].drawing == 1 and 0 < splits[0].at < 1
    fixed = c.apply(*splits)
    assert fixed.proposals == [] and len(fixed.counts) == 7
    # cut where the reference's two pieces divide its arm, by length
    ref_arm = whole[fixed.reference].curves[ARM]
    steps = np.linalg.norm(np.diff(ref_arm, axis=0), axis=1)
    assert splits[0].at == pytest.approx(steps[:9].sum() / steps.sum(), abs=1e-9)
    # the shoulder piece (kept in place) and the hand piece (inserted after it) go to the reference's
    assert [len(x) for x in fixed.inputs[1].curves] == [28, 24, 10, 15, 23, 23, 23]
    pieces = {fixed.curve_map[fixed.reference][j]: fixed.curve_map[1][j] for j in range(7)}
    assert pieces[ARM] == ARM and pieces[6] == ARM + 1 and not any(fixed.reversed[1])


def test_drop_proposals_remove_the_extra_stroke_and_a_missing_curve():
    ex = sf.examples.load("figure")
    stroke = np.array([[500.0, 500.0], [520.0, 530.0], [540.0, 505.0]])
    drawings = list(ex.drawings[:3])
    drawings[1] = sf.Drawing(drawings[1].curves + [stroke], closed=drawings[1].closed + [False])
    c = correspond(drawings)
    drop = [p for p in c.proposals if p.action == "drop"]
    assert len(drop) == 1 and drop[0].curves == (6,)
    fixed = c.apply(*drop)
    assert fixed.proposals == [] and [len(d.curves) for d in fixed.inputs] == [6, 6, 6]
    # a curve the reference has and one drawing lacks: dropped from every drawing
    drawings = list(ex.drawings[:3])
    drawings[2] = sf.Drawing(drawings[2].curves[:5], closed=drawings[2].closed[:5])
    c = correspond(drawings)
    missing = [p for p in c.proposals if p.action == "drop" and not p.curves]
    assert len(missing) == 1 and missing[0].reference_curves == (5,)
    fixed = c.apply(*c.proposals)
    assert len(fixed.counts) == 5 and all(p.action == "drop" for p in fixed.proposals)
    fixed = fixed.apply(*fixed.proposals)  # the partner left in the other drawing goes next
    assert fixed.proposals == [] and [len(d.curves) for d in fixed.inputs] == [5, 5, 5]


def test_stale_clashing_and_foreign_proposals_are_refused():
    whole = _figure(4)
    split = list(whole)
    split[1] = _split(whole[1], ARM, 10)
    c = correspond(split)
    merge = next(p for p in c.proposals if p.action == "merge")
    fixed = c.apply(merge)
    with pytest.raises(ProposalError, match="not one of this correspondence's"):
        fixed.apply(merge)  # stale: the curves it names are gone
    with pytest.raises(ProposalError, match="at least one proposal"):
        c.apply()
    with pytest.raises(ProposalError, match="two proposals change curve"):
        apply_proposals(c.inputs, [merge, merge.__class__("drop", 1, (merge.curves[1],), (), "drop it")], c.reference)
    with pytest.raises(ProposalError, match="names curves that drawing 1 does not have"):
        apply_proposals(c.inputs, [merge.__class__("drop", 1, (40,), (), "drop it")], c.reference)
    assert [len(d.curves) for d in c.inputs] == [6, 7, 6]  # the inputs are never changed


def _p(action, drawing, curves, reference_curves=(), at=None):
    from sfwidgets.geometry.correspondence import Proposal

    return Proposal(action, drawing, tuple(curves), tuple(reference_curves), f"{action} {curves}", at)


def _line(x0, x1, y=0.0, n=4):
    return np.column_stack([np.linspace(x0, x1, n), np.full(n, y)])


@pytest.mark.parametrize(
    "first, second",
    [
        (_line(0, 3), _line(3, 6)),  # end to start
        (_line(0, 3), _line(6, 3)),  # end to end
        (_line(3, 6), _line(0, 3)),  # start to end
        (_line(3, 6), _line(3, 0)),  # start to start
    ],
)
def test_a_merge_joins_the_nearest_ends_in_the_first_curves_direction(first, second):
    style = [{"stroke": "red"}, {"stroke": "blue"}, {"stroke": "green"}]
    ring = np.array([[0.0, 5.0], [1.0, 5.0], [1.0, 6.0]])
    d = sf.Drawing([first, ring, second], closed=[False, True, False], style=style)
    (out,) = apply_proposals([d], [_p("merge", 0, (0, 2))], reference=0)
    merged = out.curves[0]
    # every first curve runs from left to right: so does the merged one, the shared point once
    assert merged.shape == (7, 2) and np.allclose(merged, _line(0, 6, n=7))
    assert out.closed == [False, True] and out.style == style[:2] and np.array_equal(out.curves[1], ring)


def test_a_split_shares_the_cut_point_and_never_doubles_a_vertex():
    d = sf.Drawing([_line(0, 3)], closed=[False])
    (out,) = apply_proposals([d], [_p("split", 0, (0,), (0, 1), at=0.5)], reference=0)
    assert np.allclose(out.curves[0], [[0, 0], [1, 0], [1.5, 0]]) and np.allclose(
        out.curves[1], [[1.5, 0], [2, 0], [3, 0]]
    )
    (out,) = apply_proposals([d], [_p("split", 0, (0,), (0, 1), at=1 / 3)], reference=0)  # at a vertex
    assert np.allclose(out.curves[0], [[0, 0], [1, 0]]) and np.allclose(out.curves[1], [[1, 0], [2, 0], [3, 0]])
    assert out.closed == [False, False]


def test_drops_of_one_reference_curve_from_several_drawings_drop_it_once():
    d = [sf.Drawing([_line(0, 1), _line(2, 3)], closed=[False, False]) for _ in range(3)]
    out = apply_proposals(d, [_p("drop", 1, (), (0,)), _p("drop", 2, (), (0,)), _p("drop", 2, (1,))], reference=0)
    assert [len(x.curves) for x in out] == [1, 2, 1] and np.allclose(out[0].curves[0], _line(2, 3))
    out = apply_proposals(d, [_p("drop", 1, (0,))], reference=0)  # curve 0 is a curve like any other
    assert [len(x.curves) for x in out] == [2, 1, 2]


@pytest.mark.parametrize(
    "proposal, message",
    [
        ("merge 0 and 1", "must be a Proposal from Correspondence.proposals, got str"),
        (_p("merge", 0, (0, 2)), "only open curves can be merged"),
        (_p("merge", 0, (2, 0)), "only open curves can be merged"),
        (_p("split", 0, (0,), (0, 1)), "only an open curve with a cut point can be split"),
        (_p("split", 0, (2,), (0, 1), at=0.5), "only an open curve with a cut point can be split"),
        (_p("drop", 0, (3,)), "names curves that drawing 0 does not have"),
        (_p("drop", 1, (0,)), "names curves that drawing 1 does not have"),
        (_p("bend", 0, (0,)), "unknown proposal action 'bend'; accepted: merge, split, drop"),
    ],
)
def test_proposals_that_cannot_apply_say_why(proposal, message):
    d = sf.Drawing(
        [_line(0, 1), _line(1, 2), np.array([[0.0, 5.0], [1.0, 5.0], [1.0, 6.0]])], closed=[False, False, True]
    )
    with pytest.raises(ProposalError, match=message):
        apply_proposals([d], [proposal], reference=0)


def test_proposals_may_not_empty_a_drawing():
    d = sf.Drawing([_line(0, 1)], closed=[False])
    with pytest.raises(ProposalError, match="would leave drawing 0 without curves"):
        apply_proposals([d, d], [_p("drop", 0, (0,))], reference=1)
    two = sf.Drawing([_line(0, 1), _line(2, 3)], closed=[False, False])
    plan = [_p("split", 0, (0,), (0, 1), at=0.5), _p("drop", 0, (1,))]  # a split curve's parts stay
    assert check_proposals([two, two], plan, reference=1) == {0: {0: ("split", 0.5), 1: ("gone",)}}
    assert [len(x.curves) for x in apply_proposals([two, two], plan, reference=1)] == [2, 2]


_L = np.array([[0.0, 0.0], [1.0, 0.0], [1.0, 1.0]])
_AFTER = np.array([[0.0, 0.0], [1.0, 0.0], [1.0, 1.0], [1.0, 1.05], [0.0, 1.0], [0.0, 0.08]])
_BEFORE = np.array([[1.0, 1.08], [0.0, 1.0], [0.0, 0.05], [0.0, 0.0], [1.0, 0.0], [1.0, 1.0]])


@pytest.mark.parametrize(
    "second, expected",
    [
        (_AFTER[3:], _AFTER),  # both pairs of ends nearly meet: the nearer (end to start) wins
        (_AFTER[3:][::-1], _AFTER),  # end to end
        (_BEFORE[:3], _BEFORE),  # start to end
        (_BEFORE[:3][::-1], _BEFORE),  # start to start
    ],
)
def test_a_merge_of_two_curves_that_nearly_close_a_loop_joins_the_nearer_ends(second, expected):
    (out,) = apply_proposals([sf.Drawing([_L, second], closed=False)], [_p("merge", 0, (0, 1))], reference=0)
    assert np.allclose(out.curves[0], expected)
