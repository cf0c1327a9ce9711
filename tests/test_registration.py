"""Registration: topology errors, even arc-length resampling, anchors, closed-curve alignment."""

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from sfwidgets import Drawing
from sfwidgets.geometry.drawing import stack_points
from sfwidgets.geometry.registration import RegistrationError, check_registered, register

SQUARE = np.array([[0, 0], [4, 0], [4, 4], [0, 4]], dtype=float)
ELL = np.array([[0, 0], [10, 0], [10, 5]], dtype=float)  # arc length s = x on the first leg, 10 + y on the second


def ell_position(p):
    """Arc-length position of points on ELL (scaled by f: ELL * f)."""
    return np.where(np.isclose(p[:, 1], 0) & (p[:, 0] < 10 - 1e-12), p[:, 0], 10 + p[:, 1])


def square_position(p, side=4.0):
    """Arc-length position of points on the boundary of [0, side]^2 travelled (0,0) -> (side,0) -> ..."""
    x, y = p[:, 0], p[:, 1]
    on = lambda a, b: np.isclose(a, b, atol=1e-9)  # noqa: E731
    return np.select(
        [on(y, 0) & ~on(x, 0), on(x, side) & ~on(y, 0), on(y, side) & ~on(x, side), on(x, 0)],
        [x, side + y, 3 * side - x, 4 * side - y],
        default=0.0,
    ) % (4 * side)


# ---------------------------------------------------------------------------- topology errors
def test_curve_count_mismatch_names_drawing_and_counts():
    ds = [Drawing([ELL] * 4), Drawing([ELL] * 4), Drawing([ELL] * 5)]
    with pytest.raises(RegistrationError, match="drawing 2 has 5 curves, drawing 0 has 4"):
        register(ds)
    with pytest.raises(RegistrationError, match="drawing 2 has 5 curves, drawing 0 has 4"):
        check_registered(ds)


def test_closed_flag_mismatch_names_drawing_and_curve():
    ds = [Drawing([ELL, SQUARE], closed=[False, True]), Drawing([ELL, SQUARE], closed=[False, False])]
    with pytest.raises(RegistrationError, match="drawing 1, curve 1 is open, in drawing 0 it is closed"):
        register(ds)


def test_check_registered():
    a = Drawing([ELL, SQUARE], closed=[False, True])
    assert check_registered([a, Drawing([ELL * 2, SQUARE + 1], closed=[False, True])]) is None
    with pytest.raises(RegistrationError, match="drawing 1, curve 0 has 2 points, drawing 0 has 3"):
        check_registered([a, Drawing([ELL[:2], SQUARE], closed=[False, True])])
    with pytest.raises(RegistrationError, match="no drawings"):
        check_registered([])
    with pytest.raises(RegistrationError, match="drawing 1 is a list"):
        register([a, [ELL]])


# ---------------------------------------------------------------------------- even resampling
def test_open_curves_are_resampled_evenly_by_arc_length():
    ds = [Drawing([ELL]), Drawing([ELL * 2 + 1])]
    out = register(ds, points_per_curve=16)
    check_registered(out)
    for d, f in zip(out, (1, 2)):
        pts = (d.curves[0] - (f - 1)) / f
        np.testing.assert_allclose(ell_position(pts), np.linspace(0, 15, 16), atol=1e-9)
    np.testing.assert_array_equal(out[0].curves[0][[0, -1]], ELL[[0, -1]])  # end points kept


def test_closed_curves_include_the_closing_segment():
    ds = [Drawing([SQUARE], closed=True), Drawing([np.array([[0, 0], [4, 0], [4, 4]])], closed=True)]
    out = register(ds, points_per_curve=[10])
    s = square_position(out[0].curves[0])
    np.testing.assert_allclose(np.diff(np.concatenate([s, [16]])), 1.6, atol=1e-9)
    # the triangle's perimeter is 8 + 4 sqrt 2; spacing is a tenth of it, the closing edge included
    tri = np.vstack([out[1].curves[0], out[1].curves[0][:1]])
    np.testing.assert_allclose(
        np.linalg.norm(np.diff(tri, axis=0), axis=1)[[0, 1, 7, 8]], (8 + 4 * np.sqrt(2)) / 10, atol=1e-9
    )


def test_default_count_is_the_largest_per_curve():
    ds = [
        Drawing([ELL, SQUARE], closed=[False, True]),
        Drawing([np.array([[0, 0], [1, 0], [2, 0], [3, 0], [4, 0]]), SQUARE[:3]], closed=[False, True]),
    ]
    out = register(ds)
    assert [d.counts for d in out] == [[5, 4], [5, 4]]
    np.testing.assert_array_equal(out[0].curves[1], SQUARE)  # curve 1 of drawing 0 already had 4 points


@pytest.mark.parametrize(
    "bad, message",
    [
        (0, "positive int"),
        (-3, "positive int"),
        (2.5, "positive int"),
        ([5], "1 entries for 2 curves"),
        ([5, True], r"points_per_curve\[1\] must be a positive int"),
    ],
)
def test_bad_point_counts(bad, message):
    ds = [Drawing([ELL, ELL]), Drawing([ELL, ELL])]
    with pytest.raises(RegistrationError, match=message):
        register(ds, points_per_curve=bad)


# ---------------------------------------------------------------------------- anchors
def test_anchors_land_on_the_same_index_at_their_exact_position():
    curve0 = np.array([[0, 0], [3, 0], [3, 1], [7, 1], [7, 5]], dtype=float)
    curve1 = np.array([[0, 0], [1, 2], [5, 2], [6, 0], [9, 0], [9, 4]], dtype=float) * 1.3
    ds = [Drawing([curve0]), Drawing([curve1])]
    out = register(ds, points_per_curve=30, anchors=[(0, [3, 2]), (0, [1, 0.2])])
    check_registered(out)
    hits0 = [np.flatnonzero(np.all(out[0].curves[0] == curve0[i], axis=1)) for i in (1, 3)]
    hits1 = [np.flatnonzero(np.all(out[1].curves[0] == curve1[2], axis=1))]
    assert len(hits0[0]) == 1 and len(hits0[1]) == 1 and len(hits1[0]) == 1
    assert hits0[1][0] == hits1[0][0]  # anchors[0]: index 3 in drawing 0, index 2 in drawing 1
    # anchors[1]: index 1 in drawing 0 and 20 % of drawing 1's arc length, at the same output index
    j = hits0[0][0]
    steps = np.linalg.norm(np.diff(curve1, axis=0), axis=1)
    target = 0.2 * steps.sum()
    k = np.searchsorted(np.cumsum(steps), target)
    before = np.concatenate([[0], np.cumsum(steps)])[k]
    expected = curve1[k] + (curve1[k + 1] - curve1[k]) * (target - before) / steps[k]
    np.testing.assert_allclose(out[1].curves[0][j], expected, rtol=0, atol=1e-12)
    assert j < hits0[1][0]  # sorted along the curve: index 1 comes before index 3


def test_anchored_segments_share_points_by_mean_arc_length():
    line = np.array([[0, 0], [10, 0]], dtype=float)
    quarter, three_quarters = 0.25, 0.75
    ds = [Drawing([line]), Drawing([line * 2])]
    out = register(ds, points_per_curve=11, anchors=[(0, [quarter, three_quarters])])
    # mean share of the first piece: (0.25 + 0.75) / 2 = 0.5, so 5 of the 10 intervals each side
    np.testing.assert_allclose(
        out[0].curves[0][:, 0], np.concatenate([np.linspace(0, 2.5, 6)[:-1], np.linspace(2.5, 10, 6)])
    )
    np.testing.assert_allclose(
        out[1].curves[0][:, 0], np.concatenate([np.linspace(0, 15, 6)[:-1], np.linspace(15, 20, 6)])
    )
    # spacing is even within each piece
    for d in out:
        gaps = np.diff(d.curves[0][:, 0])
        np.testing.assert_allclose(gaps[:5], gaps[0])
        np.testing.assert_allclose(gaps[5:], gaps[5])


def test_closed_curve_first_anchor_becomes_the_start():
    ds = [Drawing([SQUARE], closed=True), Drawing([np.roll(SQUARE, 1, axis=0) * 2], closed=True)]
    out = register(ds, points_per_curve=8, anchors=[(0, [2, 3])])  # (4,4) in drawing 0, (8,8) in drawing 1
    np.testing.assert_array_equal(out[0].curves[0][0], [4, 4])
    np.testing.assert_array_equal(out[1].curves[0][0], [8, 8])
    np.testing.assert_allclose(out[1].curves[0], out[0].curves[0] * 2, atol=1e-12)  # same travel direction


def test_closed_curve_direction_from_three_anchors():
    rev = np.roll(SQUARE[::-1], 1, axis=0)  # (0,0), (0,4), (4,4), (4,0): the other way round
    ds = [Drawing([SQUARE], closed=True), Drawing([rev], closed=True)]
    out = register(ds, points_per_curve=12, anchors=[(0, [0, 0]), (0, [1, 3]), (0, [2, 2])], align_closed=False)
    np.testing.assert_allclose(out[1].curves[0], out[0].curves[0], atol=1e-12)


def test_open_end_points_are_implicit_anchors():
    ds = [Drawing([ELL]), Drawing([ELL * 3])]
    out = register(ds, points_per_curve=7, anchors=[(0, [0, 0]), (0, [2, 2])])  # both redundant
    np.testing.assert_allclose(out[1].curves[0], out[0].curves[0] * 3, atol=1e-12)


@pytest.mark.parametrize(
    "anchors, message",
    [
        ([(0, [1])], r"anchors\[0\] \(curve 0\) has 1 entries for 2 drawings"),
        ([(3, [1, 1])], r"anchors\[0\]: curve index 3 is out of range"),
        ([(0, [1, 9])], r"anchors\[0\] \(curve 0\), drawing 1: point index 9 is out of range \(the curve has 3"),
        ([(0, [1, -1])], "point index -1 is out of range"),
        ([(0, [0.5, 1.0])], r"arc-length fraction 1.0 is outside \[0, 1\)"),
        ([(0, [0.5, "x"])], "expected a point index or an arc-length fraction"),
        ([(0, [0.5, True])], "expected a point index or an arc-length fraction"),
        (
            [(0, [0.2, 0.7]), (0, [0.6, 0.3])],
            r"curve 0, drawing 1: anchors are out of order.*anchors\[1\].*anchors\[0\]",
        ),
        ([(0, [1, 1]), (0, [1, 2])], r"anchors\[0\] and anchors\[1\] are at the same place in drawing 0"),
        ([(0, [0.2, 0.5]), (0, [0.6, 0.5])], r"anchors\[0\] and anchors\[1\] are at the same place in drawing 1"),
        ([7], r"anchors\[0\] must be a pair"),
    ],
)
def test_bad_anchors(anchors, message):
    ds = [Drawing([ELL]), Drawing([ELL])]
    with pytest.raises(RegistrationError, match=message):
        register(ds, anchors=anchors)


def test_closed_anchors_out_of_order_in_both_directions():
    hexagon = np.array([[np.cos(a), np.sin(a)] for a in np.arange(6) * np.pi / 3])
    ds = [Drawing([hexagon], closed=True), Drawing([hexagon], closed=True)]
    with pytest.raises(RegistrationError, match="curve 0, drawing 1: anchors are out of order"):
        register(ds, anchors=[(0, [0, 0]), (0, [1, 2]), (0, [2, 4]), (0, [3, 1])])


def test_closed_anchors_at_one_place_in_a_later_drawing_are_named_so():
    """Two anchors at one point of drawing 1 are "at the same place" there, not "out of order"."""
    hexagon = np.array([[np.cos(a), np.sin(a)] for a in np.arange(6) * np.pi / 3])
    ds = [Drawing([hexagon], closed=True), Drawing([hexagon], closed=True)]
    with pytest.raises(
        RegistrationError, match=r"curve 0: anchors\[1\] and anchors\[2\] are at the same place in drawing 1"
    ):
        register(ds, anchors=[(0, [0, 0]), (0, [2, 3]), (0, [4, 3])])


def test_too_few_points_for_the_anchors():
    ds = [Drawing([ELL]), Drawing([ELL])]
    with pytest.raises(RegistrationError, match="curve 0: 3 points are too few for 2 anchors .* at least 4"):
        register(ds, points_per_curve=3, anchors=[(0, [0.2, 0.2]), (0, [0.6, 0.6])])
    out = register(ds, anchors=[(0, [0.2, 0.2]), (0, [0.6, 0.6])])  # automatic count grows as needed
    assert out[0].counts == [4]


# ---------------------------------------------------------------------------- closed-curve alignment
def test_rotated_and_reversed_closed_curve_is_aligned_back():
    rng = np.random.default_rng(3)
    blob = np.column_stack(
        [np.cos(np.linspace(0, 2 * np.pi, 40, endpoint=False)), np.sin(np.linspace(0, 2 * np.pi, 40, endpoint=False))]
    ) * rng.uniform(1, 2, (40, 1))
    turned = np.roll(blob[::-1], 13, axis=0)
    out = register(
        [Drawing([blob], closed=True), Drawing([turned], closed=True, style=[{"stroke": "#ff0000"}])], align_closed=True
    )
    kept = register([Drawing([blob], closed=True), Drawing([turned], closed=True)])  # default: artist's order
    assert np.array_equal(kept[1].curves[0], turned)
    np.testing.assert_array_equal(out[1].curves[0], blob)
    assert out[1].style == [{"stroke": "#ff0000"}]
    unaligned = register([Drawing([blob], closed=True), Drawing([turned], closed=True)], align_closed=False)
    np.testing.assert_array_equal(unaligned[1].curves[0], turned)


def test_alignment_matches_brute_force_over_all_shifts():
    rng = np.random.default_rng(7)
    for n in (5, 16, 33):
        a, b = rng.normal(size=(n, 2)), rng.normal(size=(n, 2))
        out = register([Drawing([a], closed=True), Drawing([b], closed=True)], align_closed=True)[1].curves[0]
        candidates = [np.roll(c, -r, axis=0) for c in (b, np.roll(b[::-1], 1, axis=0)) for r in range(n)]
        best = min(candidates, key=lambda c: np.sum((c - a) ** 2))
        np.testing.assert_allclose(out, best)


def test_resampled_closed_curves_are_aligned_too():
    ds = [Drawing([SQUARE], closed=True), Drawing([np.roll(SQUARE[::-1], 2, axis=0)], closed=True)]
    out = register(ds, points_per_curve=8)
    np.testing.assert_allclose(out[1].curves[0], out[0].curves[0], atol=1e-12)


# ---------------------------------------------------------------------------- idempotence
def test_registered_input_is_unchanged_and_register_is_idempotent():
    wobbly = np.array([[0, 0], [1, 0.1], [5, 0], [5.5, 2]])  # uneven spacing: a resample would move points
    ds = [
        Drawing([wobbly, SQUARE], closed=[False, True], style=[{"stroke": "#010203"}, {}]),
        Drawing([wobbly * 2, SQUARE + 1], closed=[False, True]),
    ]
    out = register(ds)
    for a, b in zip(out, ds):
        assert a == b and a is not b
    once = register([Drawing([ELL]), Drawing([np.array([[0, 0], [1, 1]])])], points_per_curve=9)
    twice = register(once)
    assert twice == once


# ---------------------------------------------------------------------------- properties
@st.composite
def drawing_sets(draw):
    n_d = draw(st.integers(2, 4))
    n_c = draw(st.integers(1, 3))
    closed = [draw(st.booleans()) for _ in range(n_c)]
    coord = st.floats(-100, 100, allow_nan=False, allow_infinity=False)
    ds = []
    for _ in range(n_d):
        curves = [np.array(draw(st.lists(st.tuples(coord, coord), min_size=2, max_size=10))) for _ in range(n_c)]
        ds.append(Drawing(curves, closed=closed))
    return ds


@settings(max_examples=40, deadline=None)
@given(drawing_sets(), st.data())
def test_register_random_sets(ds, data):
    n_c = len(ds[0].curves)
    c = data.draw(st.integers(0, n_c - 1))
    entries = [data.draw(st.floats(0.05, 0.9)) for _ in ds]
    out = register(ds, anchors=[(c, entries)])
    check_registered(out)
    assert stack_points(out).shape[0] == len(ds)
    for d_in, d_out in zip(ds, out):
        assert d_out.closed == d_in.closed and d_out.style == d_in.style
        for k in range(n_c):  # every output point lies on the input polyline (no points invented off it)
            p = d_in.curves[k]
            if d_in.closed[k]:
                p = np.vstack([p, p[:1]])
            a, b = p[:-1], p[1:]
            q = d_out.curves[k]
            ab = b - a
            t = np.clip(
                np.einsum("qsk,sk->qs", q[:, None] - a[None], ab) / np.maximum(np.einsum("sk,sk->s", ab, ab), 1e-300),
                0,
                1,
            )
            dist = np.linalg.norm(q[:, None] - (a[None] + t[..., None] * ab[None]), axis=2).min(axis=1)
            assert dist.max() <= 1e-9 * (1 + np.abs(p).max())


RESOLUTION = 1e-9  # of a curve's length: arc below it is one place (register works on summed arc lengths)


def _segments(points: np.ndarray, closed: bool) -> np.ndarray:
    return np.linalg.norm(np.diff(np.vstack([points, points[:1]]) if closed else points, axis=0), axis=1)


def _no_arc_between(points: np.ndarray, closed: bool, i: int, j: int) -> bool:
    """Points i < j of a curve are one place along it: no length from i to j (or, closed, from j round to i)."""
    seg = _segments(points, closed)
    tiny = RESOLUTION * seg.sum()
    return seg[i:j].sum() <= tiny or (closed and seg[j:].sum() + seg[:i].sum() <= tiny)


def _same_place(points: np.ndarray, closed: bool, i: int) -> list[int]:
    """The vertices of a curve at the place of vertex i along it (i and its neighbours with no arc between)."""
    return [j for j in range(len(points)) if _no_arc_between(points, closed, min(i, j), max(i, j))]


@settings(max_examples=40, deadline=None)
@given(drawing_sets(), st.data())
def test_random_point_index_anchors_are_exact(ds, data):
    c = data.draw(st.integers(0, len(ds[0].curves) - 1))
    closed = ds[0].closed[c]
    firsts, seconds = [], []
    for d in ds:
        n = len(d.curves[c])
        i = data.draw(st.integers(0, n - 2))
        firsts.append(i)
        seconds.append(data.draw(st.integers(i + 1, n - 1)))
    try:
        out = register(ds, anchors=[(c, firsts), (c, seconds)], points_per_curve=data.draw(st.integers(12, 30)))
    except RegistrationError as e:  # only anchors that meet (no curve between them) may be refused
        assert "same place" in str(e) or "out of order" in str(e)
        assert any(_no_arc_between(d.curves[c], closed, i, j) for d, i, j in zip(ds, firsts, seconds)), str(e)
        return
    for anchor in (firsts, seconds):
        hits = [
            {
                h
                for j in _same_place(d.curves[c], closed, i)
                for h in np.flatnonzero(np.all(o.curves[c] == d.curves[c][j], axis=1))
            }
            for o, d, i in zip(out, ds, anchor)
        ]
        assert set.intersection(*hits), "an anchor is not at one common index, exactly"
    if closed:
        for o, d, i in zip(out, ds, firsts):
            np.testing.assert_array_equal(o.curves[c][0], d.curves[c][i])
