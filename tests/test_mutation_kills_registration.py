"""Tests that kill the surviving mutants of geometry/registration.py (scripts/mutation.sh registration):
each names the mutant it kills; each was seen to fail with that mutant planted."""

from __future__ import annotations

import numpy as np
import pytest

from sfwidgets import Drawing
from sfwidgets.geometry.registration import RegistrationError, register

SQUARE = np.array([[0, 0], [4, 0], [4, 4], [0, 4]], dtype=float)
ELL = np.array([[0, 0], [10, 0], [10, 5]], dtype=float)
LINE = np.array([[0, 0], [100, 0]], dtype=float)


def test_a_single_drawing_is_resampled_on_its_own():
    """One drawing is a valid input: it comes back resampled. Kills register__mutmut_20 (the
    closed flag read from drawing 1: an IndexError)."""
    (out,) = register([Drawing([SQUARE], closed=True)], points_per_curve=8)
    np.testing.assert_allclose(out.curves[0], [[0, 0], [2, 0], [4, 0], [4, 2], [4, 4], [2, 4], [0, 4], [0, 2]])


def test_small_units_resample_like_large_ones():
    """Registration does not depend on the drawing's units: ELL drawn a hundred times smaller
    (steps of 0.1 and 0.05) gives the same points a hundred times smaller. Kills
    resample_arc__mutmut_10 (steps up to 1 long dropped as if of zero length)."""
    big = register([Drawing([ELL]), Drawing([ELL * 2])], points_per_curve=16)
    small = register([Drawing([ELL / 100]), Drawing([ELL * 2 / 100])], points_per_curve=16)
    for b, s in zip(big, small):
        np.testing.assert_allclose(s.curves[0], b.curves[0] / 100, rtol=0, atol=1e-12)


def test_a_curve_shrunk_to_a_dot_is_resampled_to_copies_of_its_point():
    """A curve whose points all coincide (a shape collapsed to a dot in one key drawing) comes
    back as n copies of that point. Checks resample_arc__mutmut_20 (the point repeated along
    the coordinate axis: a wrongly shaped curve), which the run counted as a timeout."""
    dot = np.array([[3.0, 1.0]] * 3)
    out = register([Drawing([ELL]), Drawing([dot])], points_per_curve=5)
    np.testing.assert_array_equal(out[1].curves[0], np.repeat([[3.0, 1.0]], 5, axis=0))


def test_an_offset_closed_curve_is_turned_back_to_the_reference():
    """Drawing 1 is drawing 0 moved by (10, 10) and started 5 points later: alignment undoes the
    start shift (the move stays). Kills _align_cyclic__mutmut_60 (the cubed differences, large
    and positive here, make the turned curve look no better than the untouched one)."""
    angles = np.linspace(0, 2 * np.pi, 12, endpoint=False)
    blob = np.column_stack([np.cos(angles), np.sin(angles)]) * (1.5 + 0.5 * np.cos(3 * angles))[:, None]
    moved = np.roll(blob, 5, axis=0) + 10.0
    out = register([Drawing([blob], closed=True), Drawing([moved], closed=True)], align_closed=True)
    np.testing.assert_allclose(out[1].curves[0], blob + 10.0, rtol=0, atol=1e-12)


def test_open_anchors_whose_places_cross_between_drawings_are_accepted():
    """Anchor A at 20 % / 40 % and anchor B at 40 % / 60 % of the curve in drawings 0 / 1: B in
    drawing 0 is where A is in drawing 1, which is no clash. Kills _check_open_order__mutmut_10
    (drawing 0's place of B compared with drawing 1's place of A: "same place" refused)."""
    ds = [Drawing([ELL]), Drawing([ELL])]
    out = register(ds, points_per_curve=11, anchors=[(0, [0.2, 0.4]), (0, [0.4, 0.6])])
    assert out[0].counts == [11]
    # mean shares of the pieces (0.3, 0.2, 0.5) of 10 intervals: the anchors land at indices 3 and 5
    for d, fractions in zip(out, ([0.2, 0.4], [0.4, 0.6])):
        x = 15 * np.array(fractions)  # arc-length positions on ELL (length 15): both on the first leg
        np.testing.assert_allclose(d.curves[0][[3, 5]], np.column_stack([x, [0, 0]]), rtol=0, atol=1e-12)


def test_open_anchors_at_the_same_place_in_drawing_0_name_both():
    """Kills _check_open_order__mutmut_10 too: with the anchors apart in drawing 1 the mutant
    misses the clash and blames drawing 0's order instead."""
    ds = [Drawing([ELL]), Drawing([ELL])]
    with pytest.raises(RegistrationError, match=r"curve 0: anchors\[0\] and anchors\[1\] are at the same place"):
        register(ds, anchors=[(0, [1, 0.1]), (0, [1, 2])])


def test_an_anchor_on_the_start_of_every_open_curve_changes_nothing():
    """An anchor at the start point of every drawing is the implicit end anchor: adding it to the
    corner anchor changes nothing. Kills _register_anchored__mutmut_30 (the start anchor kept
    unless every anchor of the curve is at 0: a zero-length piece takes one of the points)."""
    ds = [Drawing([ELL]), Drawing([ELL * 3])]
    anchored = register(ds, points_per_curve=7, anchors=[(0, [0, 0.0]), (0, [1, 1])])
    plain = register(ds, points_per_curve=7, anchors=[(0, [1, 1])])
    for a, p in zip(anchored, plain):
        np.testing.assert_allclose(a.curves[0], p.curves[0], rtol=0, atol=1e-12)


def test_two_anchors_on_a_closed_curve():
    """Two anchors at different places of a closed curve register; each lands at one index, the
    first at the start. Kills _register_anchored__mutmut_110 (each anchor compared with the one
    two before it: with two anchors, the second with itself, refused as "same place")."""
    ds = [Drawing([SQUARE], closed=True), Drawing([SQUARE * 2], closed=True)]
    out = register(ds, points_per_curve=8, anchors=[(0, [1, 1]), (0, [3, 3])])
    for d, f in zip(out, (1, 2)):
        np.testing.assert_array_equal(d.curves[0][[0, 4]], [SQUARE[1] * f, SQUARE[3] * f])


def test_a_reversed_closed_curve_with_one_anchor_follows_drawing_0s_direction():
    """With one anchor the direction of travel is free: drawing 1, the square travelled the other
    way, is turned to match drawing 0. Kills _register_anchored__mutmut_200 (the test for two
    options is > 2: never) and _210 (argmin(None), always the first option)."""
    backwards = SQUARE[::-1].copy()  # (0,4), (4,4), (4,0), (0,0)
    ds = [Drawing([SQUARE], closed=True), Drawing([backwards], closed=True)]
    out = register(ds, points_per_curve=8, anchors=[(0, [0, 3])])  # (0, 0) in both
    np.testing.assert_allclose(out[1].curves[0], out[0].curves[0], rtol=0, atol=1e-12)


def test_anchors_out_of_order_both_ways_name_the_break_of_each_way():
    """On a hexagon, drawing 1 puts anchors 0..3 at corners 0, 2, 4, 1: going its own way anchors[3]
    does not follow anchors[2]; going the other way (corners 0, 4, 2, 5) anchors[2] does not
    follow anchors[1]. Kills _register_anchored__mutmut_160 (one way's break reported for both)."""
    hexagon = np.array([[np.cos(a), np.sin(a)] for a in np.arange(6) * np.pi / 3])
    ds = [Drawing([hexagon], closed=True), Drawing([hexagon], closed=True)]
    both_breaks = r"one way anchors\[3\] does not follow anchors\[2\], the other way anchors\[2\] does not follow"
    with pytest.raises(RegistrationError, match=both_breaks + r" anchors\[1\]\)$"):
        register(ds, anchors=[(0, [0, 0]), (0, [1, 2]), (0, [2, 4]), (0, [3, 1])])


def test_three_anchors_on_a_triangle_need_only_its_three_points():
    """A closed curve needs one point per anchor: three anchors on a triangle's corners with three
    points give the corners back. Kills _share__mutmut_10 (a closed curve asked for one point
    more, as an open one)."""
    tri = np.array([[0, 0], [4, 0], [0, 3]], dtype=float)
    ds = [Drawing([tri], closed=True), Drawing([tri * 2], closed=True)]
    out = register(ds, points_per_curve=3, anchors=[(0, [0, 0]), (0, [1, 1]), (0, [2, 2])])
    np.testing.assert_array_equal(out[0].curves[0], tri)
    np.testing.assert_array_equal(out[1].curves[0], tri * 2)


def test_a_dot_in_one_drawing_counts_as_even_shares():
    """Drawing 1's curve is a dot (length 0): its pieces count as even shares in the mean. The
    anchor sits at 25 % of drawing 0's line, so the first piece's mean share is (0.25 + 0.5) / 2
    and it gets 4 of the 10 intervals. Kills _share__mutmut_30 (0 / 0 shares for the dot: NaN)."""
    dot = np.array([[5.0, 5.0], [5.0, 5.0]])
    out = register([Drawing([LINE]), Drawing([dot])], points_per_curve=11, anchors=[(0, [0.25, 0.5])])
    np.testing.assert_allclose(
        out[0].curves[0][:, 0], [0, 6.25, 12.5, 18.75, 25, 37.5, 50, 62.5, 75, 87.5, 100], rtol=0, atol=1e-12
    )


@pytest.mark.parametrize(
    "fractions, xs",
    [
        # shares 0.01, 0.01, 0.98 of 6 intervals: one point each for the short pieces, 4 for the long one
        ([0.01, 0.02], [0, 1, 2, 26.5, 51, 75.5, 100]),
        # shares .02, .02, .02, .44, .50: the minimum of one point gives 1, 1, 1, 2, 3 (8 > 6); the
        # piece most over its share gives one back each round: 1, 1, 1, 1, 2
        ([0.02, 0.04, 0.06, 0.5], [0, 2, 4, 6, 50, 75, 100]),
    ],
    ids=["one-long-piece", "two-long-pieces"],
)
def test_short_anchored_pieces_keep_one_point_and_the_long_ones_give_way(fractions, xs):
    """Anchors crowded near the start: each short piece keeps its one point, the long pieces give
    up the points that minimum took. Kills _share__mutmut_60 (the piece set to one point
    instead of giving one: 4 points, not 7) and _70 (only pieces of 3 or more give way: a
    piece left with 0 points and the start point overwritten by an anchor)."""
    ds = [Drawing([LINE]), Drawing([LINE * 0.5])]
    out = register(ds, points_per_curve=7, anchors=[(0, [f, f]) for f in fractions])
    for d, scale in zip(out, (1.0, 0.5)):
        np.testing.assert_allclose(d.curves[0], np.column_stack([xs, np.zeros(7)]) * scale, rtol=0, atol=1e-12)


def test_a_count_that_is_no_int_nor_list_names_the_argument():
    """Kills _requested_counts__mutmut_20 (the non-iterable case's message said
    "points_per_curveNone")."""
    with pytest.raises(RegistrationError, match=r"^points_per_curve must be a positive int, got 2\.5$"):
        register([Drawing([ELL])], points_per_curve=2.5)
