"""A nearly round closed curve's start follows the drawing's turn; a pinned curve keeps its own (issue #19)."""

import numpy as np
import pytest

import sfwidgets as sf
from sfwidgets.geometry.correspondence.assignment import match_pair, prepare
from sfwidgets.geometry.correspondence.roundness import dense_turns, turn_pinning
from sfwidgets.geometry.correspondence.sampling import resample_even


def _ring(n, radius, centre, wobble=None):
    t = 2 * np.pi * np.arange(n) / n
    r = radius * (1.0 + (wobble(t) if wobble is not None else 0.0))
    return np.column_stack([centre[0] + r * np.cos(t), centre[1] + r * np.sin(t)])


def _turned(points, degrees, about):
    a = np.radians(degrees)
    rot = np.array([[np.cos(a), -np.sin(a)], [np.sin(a), np.cos(a)]])
    return (points - about) @ rot.T + about


def _degrees_off(point, truth, centre):
    """Angle (degrees) about ``centre`` from where the truth puts a curve's start to where it is."""
    return float(np.degrees(np.angle(complex(*(point - centre)) / complex(*(truth - centre)))))


CIRCLE = _ring(96, 1.0, (0.0, 0.0))
STAR = _ring(60, 0.3, (0.0, -3.0), lambda t: 0.3 * np.cos(5 * t))  # pinned: five points
CURVES = [
    CIRCLE,
    _ring(60, 1.2, (4.0, 0.0), lambda t: 0.35 * np.cos(3 * t + 0.4)),
    _ring(60, 1.0, (-4.0, 1.0), lambda t: 0.5 * np.cos(t) + 0.2 * np.sin(2 * t)),
    np.array([[0.0, 4.0], [3.0, 4.0], [3.0, 5.0], [0.0, 5.0]]),
    STAR,
]


def _pair(page, star_turn=0.0):
    """A rigid drawing and a copy turned by ``page`` degrees (the star turned on its own too, the circle restarted)."""
    first = sf.Drawing(CURVES, closed=True)
    moved = [_turned(c, page, np.zeros(2)) for c in CURVES]
    moved[4] = _turned(moved[4], star_turn, moved[4].mean(axis=0))
    truth = [m.copy() for m in moved]
    moved[0] = np.roll(moved[0], 17, axis=0)
    return first, sf.Drawing(moved, closed=True), truth


def test_pinning_is_low_for_round_curves_and_full_for_pinned_or_open_ones():
    closed = [
        CIRCLE,
        _ring(80, 1.0, (0, 0), lambda t: 0.35 * np.cos(3 * t)),
        np.array([[0.0, 0.0], [4.0, 0.0], [4.0, 1.0], [0.0, 1.0]]),
    ]
    samples = np.stack([resample_even(c, True, 32) for c in closed] + [resample_even(CIRCLE, False, 32)])
    pinning = turn_pinning(samples, np.array([True, True, True, False]))
    assert pinning[0] < 0.2  # a circle: any turn is undone by a restart
    assert pinning[1] == pytest.approx(1.0) and pinning[2] == pytest.approx(1.0)
    assert pinning[3] == 1.0  # an open curve (here a circle's arc) is pinned by its ends


def test_round_curve_start_follows_the_drawings_turn():
    first, second, truth = _pair(page=50.0)
    c = sf.correspond([first, second], reference=0)
    assert c.curve_map[1] == [0, 1, 2, 3, 4] and not any(c.reversed[1])
    # before: the upright prior left the drawing's turn about 12 degrees short, and the circle
    # (whose start and turn trade off exactly) started 7.5 degrees off
    assert abs(_degrees_off(c.drawings[1].curves[0][0], truth[0][0], np.zeros(2))) < 2.0


def test_pinned_curve_keeps_its_own_turn():
    first, second, truth = _pair(page=50.0, star_turn=20.0)
    match = match_pair(prepare(first), prepare(second))
    assert np.degrees(match.dense_turn[4]) == pytest.approx(-70.0, abs=0.5)  # b onto a: -(50 + 20)
    c = sf.correspond([first, second], reference=0)
    assert c.curve_map[1] == [0, 1, 2, 3, 4] and not any(c.reversed[1])
    star = c.drawings[1].curves[4]
    assert abs(_degrees_off(star[0], truth[4][0], truth[4].mean(axis=0))) < 2.0


def test_round_curve_keeps_its_turn_where_the_pinned_curves_disagree():
    turns = np.radians([40.0, 10.0, 70.0, 45.0])  # the last curve is round
    pinning = np.array([1.0, 1.0, 1.0, 0.0])
    lengths = np.full(4, 0.25)
    led = dense_turns(turns, np.radians(40.0), pinning, lengths)
    assert np.allclose(led[:3], turns[:3])  # pinned curves keep their own turn
    assert led[3] == pytest.approx(turns[3], abs=np.radians(0.1))  # scattered by 21 degrees: no agreement
    agreed = dense_turns(np.radians([40.0, 41.0, 39.0, 45.0]), np.radians(40.0), pinning, lengths)
    assert np.degrees(agreed[3]) == pytest.approx(40.0, abs=0.2)  # agreeing within a degree: led all the way


def test_agreement_is_the_gaussian_of_the_pinned_curves_weighted_spread():
    """Two pinned curves 5 degrees either side of the pinned turn (spread half AGREEMENT_SPREAD), a
    round one 12 degrees off: it is led by exp(-1/4) of the way, whatever the curves' length shares."""
    from sfwidgets.geometry.correspondence.roundness import AGREEMENT_SPREAD

    half = AGREEMENT_SPREAD / 2
    turns = np.array([half, -half, np.radians(12.0)])
    pinning = np.array([1.0, 1.0, 0.0])
    expected = turns[2] - np.exp(-0.25) * turns[2]
    for lengths in (np.array([0.3, 0.3, 0.4]), np.array([0.03, 0.03, 0.04]), np.array([3.0, 3.0, 4.0])):
        led = dense_turns(turns, 0.0, pinning, lengths)
        assert led[2] == pytest.approx(expected, abs=1e-12)
        assert np.allclose(led[:2], turns[:2])


def test_pinning_does_not_depend_on_a_curves_size_or_place():
    curves = [CIRCLE, _ring(80, 1.0, (0, 0), lambda t: 0.08 * np.cos(2 * t)), STAR]
    samples = np.stack([resample_even(c, True, 32) for c in curves])
    closed = np.ones(len(curves), dtype=bool)
    base = turn_pinning(samples, closed)
    assert 0.0 < base[1] < 1.0  # the slight ellipse is between round and pinned: every term counts
    for scale, shift in ((0.01, (5.0, -2.0)), (40.0, (0.0, 0.0))):
        assert np.allclose(turn_pinning(samples * scale + shift, closed), base, atol=1e-9)
