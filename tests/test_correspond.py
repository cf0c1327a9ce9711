"""sf.correspond: scrambled registered sets come back registered, bad input is named, unequal counts proposed."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

import sfwidgets as sf
from sfwidgets.geometry.correspondence import CorrespondenceError, correspond
from sfwidgets.geometry.correspondence.truth import score, scramble


def _scrambled(name, seed, count=None):
    ex = sf.examples.load(name)
    rng = np.random.default_rng(seed)
    return [scramble(d, rng) for d in ex.drawings[:count]]


def _distance_to_polyline(points, curve, closed):
    a = curve
    b = np.roll(curve, -1, axis=0) if closed else curve[1:]
    a = a if closed else curve[:-1]
    d = b - a
    t = np.clip(((points[:, None] - a[None]) * d[None]).sum(2) / np.maximum((d**2).sum(1), 1e-300)[None], 0, 1)
    return np.linalg.norm(points[:, None] - (a[None] + t[..., None] * d[None]), axis=2).min(axis=1)


# (median, 95th percentile) error limits; glyph_s5's are below what arc length alone gives there
# (0.7 % / 1.6 % without the direction and turning terms of the dense matching)
@pytest.mark.parametrize(
    "name, median, p95", [("hands", 0.02, 0.08), ("flowers", 0.02, 0.08), ("glyph_s5", 0.005, 0.012)]
)
def test_scrambled_sets_recover_the_truth(name, median, p95):
    scr = _scrambled(name, seed=3, count=3)
    c = correspond([s.drawing for s in scr])
    sc = score(c, scr)
    assert sc.right == sc.total  # every curve to its partner, the right way round
    assert np.median(sc.errors) < median
    assert np.percentile(sc.errors, 95) < p95


def test_result_is_registered_and_on_the_input_curves():
    scr = _scrambled("flowers", seed=5, count=3)
    inputs = [s.drawing for s in scr]
    c = correspond(inputs)
    sf.geometry.check_registered(c.drawings)
    for k, d in enumerate(c.drawings):
        for j, pts in enumerate(d.curves):
            b = c.curve_map[k][j]
            gap = _distance_to_polyline(pts, inputs[k].curves[b], inputs[k].closed[b])
            assert gap.max() < 1e-9 * max(1.0, np.abs(inputs[k].points).max())
    assert sorted(c.curve_map[1]) == list(range(len(inputs[1].curves)))
    assert len(c.confidence) == len(c.counts) and np.all((0 <= c.confidence) & (c.confidence <= 1))
    assert "Matched 8 curves across 3 drawings" in c.report


def test_anchors_rebuild_the_drawings_through_register():
    scr = _scrambled("hands", seed=1)
    c = correspond([s.drawing for s in scr], anchors_per_curve=6)
    again = sf.register(c.arranged, anchors=c.anchors, points_per_curve=c.counts)
    spread = np.ptp(c.drawings[0].points, axis=0).max()
    for a, b in zip(again, c.drawings):
        assert np.median(np.linalg.norm(a.points - b.points, axis=1)) < 0.04 * spread


def test_a_swapped_pair_is_caught_by_the_score():
    """The score itself can fail: swap two curves of one output and it counts them wrong."""
    scr = _scrambled("flowers", seed=5, count=3)
    c = correspond([s.drawing for s in scr])
    k = 1 if c.reference != 1 else 2
    c.curve_map[k][0], c.curve_map[k][1] = c.curve_map[k][1], c.curve_map[k][0]
    sc = score(c, scr)
    assert sc.right == sc.total - 2


def test_reference_and_point_count_are_honoured():
    scr = _scrambled("glyph_s5", seed=2, count=3)
    c = correspond([s.drawing for s in scr], reference=2, points_per_curve=40)
    assert c.reference == 2 and c.counts == [40]
    assert c.curve_map[2] == [0] and c.reversed[2] == [False]


@pytest.mark.parametrize(
    "args, message",
    [
        (lambda d: [d], "at least 2 drawings"),
        (lambda d: d[0], "one Drawing"),
        (lambda d: [d[0], "x"], "drawing 1 is a str"),
        (
            lambda d: [d[0], sf.Drawing([d[1].curves[0], np.zeros((3, 2))], closed=[True, True])],
            "drawing 1, curve 1 has zero length",
        ),
        (
            lambda d: [d[0], sf.Drawing([d[1].curves[0], np.ones((1, 2))], closed=[True, False])],
            "drawing 1, curve 1 has 1 point",
        ),
    ],
)
def test_bad_input_names_the_drawing_and_curve(args, message):
    drawings = sf.examples.load("hands").drawings
    with pytest.raises(CorrespondenceError, match=message):
        correspond(args(drawings))


@pytest.mark.parametrize(
    "kwargs, message",
    [
        ({"reference": 3}, r"reference must be a drawing index in \[0, 2\], got 3"),
        ({"reference": True}, "reference must be"),
        ({"points_per_curve": 1}, "points_per_curve must be None or an int >= 2, got 1"),
        ({"names": ["a"]}, "names has 1 entries for 3 drawings"),
    ],
)
def test_bad_options_are_named(kwargs, message):
    with pytest.raises(CorrespondenceError, match=message):
        correspond(sf.examples.load("hands").drawings, **kwargs)


def _figure_with(change):
    ex = sf.examples.load("figure")
    drawings = list(ex.drawings[:3])
    drawings[1] = change(drawings[1])
    return drawings


def test_a_curve_split_in_two_is_proposed_for_merging():
    def split_left_arm(d):
        arm = d.curves[2]
        half = len(arm) // 2
        curves = d.curves[:2] + [arm[: half + 1], arm[half:]] + d.curves[3:]
        return sf.Drawing(curves, closed=d.closed[:2] + [False, False] + d.closed[3:])

    c = correspond(_figure_with(split_left_arm), names=["stand", "cheer", "kick"])
    assert c.reference != 1  # the reference has the common curve count
    merges = [p for p in c.proposals if p.action == "merge"]
    assert len(merges) == 1 and merges[0].drawing == 1 and set(merges[0].curves) == {2, 3}
    assert "cheer: input curves" in c.report and "merge them" in c.report
    assert len(c.counts) == 6  # the reference's arm is matched to one half; the other half waits for the merge
    assert c.curve_map[1][2] in (2, 3)


def test_an_extra_stroke_is_proposed_for_dropping():
    def add_stroke(d):
        stroke = np.array([[500.0, 500.0], [520.0, 530.0], [540.0, 505.0]])
        return sf.Drawing(d.curves + [stroke], closed=d.closed + [False])

    c = correspond(_figure_with(add_stroke), names=["stand", "cheer", "kick"])
    drops = [p for p in c.proposals if p.action == "drop"]
    assert len(drops) == 1 and drops[0].drawing == 1 and drops[0].curves == (6,)
    assert "cheer: input curve 6 has no partner in" in c.report
    assert len(c.counts) == 6 and 6 not in c.curve_map[1]


@settings(max_examples=6, deadline=None, derandomize=True)
@given(seed=st.integers(0, 2**32 - 1))
def test_random_scrambles_of_the_hands_are_recovered(seed):
    scr = _scrambled("hands", seed)
    sc = score(correspond([s.drawing for s in scr]), scr)
    assert sc.right == sc.total
    assert np.median(sc.errors) < 0.015
