"""The dense matching's path: the dynamic programming's staircase is smoothed to sub-sample positions."""

from __future__ import annotations

import numpy as np
import pytest

from sfwidgets.geometry.correspondence import dense
from sfwidgets.geometry.correspondence.dense import DENSE, PATH_SMOOTHING, cost_batch, features, smooth_path, warp_batch
from sfwidgets.geometry.correspondence.sampling import resample_even

N = 96


def test_the_warp_follows_a_curved_map_between_samples():
    # a cost grid whose cheapest monotone path is the curve j = target(i), which passes between samples
    t = np.arange(N) / (N - 1)
    target = (N - 1) * (0.6 * t + 0.4 * t**2)
    grid = 0.1 * (np.arange(N)[None, :] - target[:, None]) ** 2
    _, match = warp_batch(grid[None], np.array([False]))
    error = np.abs(match[0] - target)
    # the raw staircase of whole samples is 0.26 samples off on average; smoothed 0.19
    assert error.mean() < 0.23
    assert match[0, 0] == 0.0 and match[0, -1] == N - 1  # an open path keeps its ends
    assert np.all(np.diff(match[0]) >= 0)


@pytest.mark.parametrize("radius", [1, 3])
def test_a_closed_path_is_smoothed_across_its_start_a_lap_on(radius):
    # a zigzag about j = i + 1/4: the triangular mean of an odd radius is exactly i + 1/4
    # everywhere, the start included, only when the rows before the start are the path's last
    # rows a lap back
    i = np.arange(N, dtype=float)
    zigzag = i + 0.5 * (i % 2)
    smoothed = smooth_path(zigzag[None], np.array([True]), radius)[0]
    np.testing.assert_allclose(smoothed, i + 0.25, atol=1e-12)


def test_a_straight_path_anywhere_stays_and_a_short_path_is_smoothed_within_its_length():
    line = np.linspace(5.0, 50.0, N)[None]  # open, not starting at 0: reflected about its own ends
    np.testing.assert_allclose(smooth_path(line, np.array([False]), PATH_SMOOTHING), line, atol=1e-9)
    # three rows: the radius is cut to what the path can reflect (1), the middle row moves half a sample
    short = smooth_path(np.array([[0.0, 0.0, 2.0]]), np.array([False]), 3)
    np.testing.assert_allclose(short, [[0.0, 0.5, 2.0]], atol=1e-12)


def test_open_paths_keep_their_ends_and_stay_monotone():
    rng = np.random.default_rng(4)
    steps = rng.choice([0, 1, 2, 3], size=(5, N - 1), p=[0.2, 0.5, 0.2, 0.1]).astype(float)
    paths = np.concatenate([np.zeros((5, 1)), np.cumsum(steps, axis=1)], axis=1)
    paths *= (N - 1) / paths[:, -1:]  # monotone from 0 to N - 1
    smoothed = smooth_path(paths, np.zeros(5, dtype=bool), PATH_SMOOTHING)
    np.testing.assert_allclose(smoothed[:, 0], 0.0, atol=1e-9)
    np.testing.assert_allclose(smoothed[:, -1], N - 1, atol=1e-9)
    assert np.all(np.diff(smoothed, axis=1) >= -1e-9)
    # a straight path is left as it is
    line = np.linspace(0.0, N - 1, N)[None]
    np.testing.assert_allclose(smooth_path(line, np.array([False]), PATH_SMOOTHING), line, atol=1e-9)


def test_radius_zero_leaves_the_path_as_it_is():
    zigzag = np.arange(N) + 0.5 * (np.arange(N) % 2)
    for closed in (True, False):
        out = smooth_path(zigzag[None], np.array([closed]), 0)
        np.testing.assert_array_equal(out, zigzag[None])


@pytest.mark.parametrize(
    "curve, closed, length",
    [
        # a 40 x 8 rectangle: perimeter 96, so every corner is one of the even samples
        (np.array([[100.0, 5.0], [140.0, 5.0], [140.0, 13.0], [100.0, 13.0]]), True, 96.0),
        (np.array([[100.0, 5.0], [130.0, 5.0], [190.0, 5.0]]), False, 90.0),  # open: no closing side
    ],
)
def test_positions_are_relative_to_the_curves_centroid_over_its_length(curve, closed, length):
    s = resample_even(curve, closed, DENSE)
    f = features(curve, closed, np.eye(2))
    np.testing.assert_allclose(f["pos"] * length, s - s.mean(axis=0), atol=1e-9)


def test_a_closed_curves_directions_and_turns_wrap_round_its_start():
    # a circle run anticlockwise: every sample, the first and last included, heads along the
    # tangent and turns by one step of 2 pi / DENSE
    t = 2 * np.pi * np.arange(400) / 400
    f = features(np.column_stack([np.cos(t), np.sin(t)]), True, np.eye(2))
    u = 2 * np.pi * np.arange(DENSE) / DENSE
    heading = np.angle(np.exp(1j * (f["tan"] - (u + np.pi / 2))))
    np.testing.assert_allclose(heading, 0.0, atol=1e-3)
    np.testing.assert_allclose(f["turn"], 2 * np.pi / DENSE, atol=1e-3)


def test_a_curve_laid_on_itself_costs_nothing_along_the_diagonal():
    t = np.linspace(0.0, 1.0, 50)
    curve = np.column_stack([t, 0.3 * np.sin(5 * t)])
    f = features(curve, False, np.eye(2))
    grid = cost_batch([(f, f)])
    np.testing.assert_allclose(np.diagonal(grid[0]), 0.0, atol=1e-12)
    mean_cost, match = warp_batch(grid, np.array([False]))
    assert mean_cost[0] == pytest.approx(0.0, abs=1e-12)
    np.testing.assert_allclose(match[0], np.arange(DENSE), atol=1e-9)


def _reference_warp(cost):
    """The dynamic programming of warp_batch's docstring, cell by cell: (mean cost, raw path)."""
    n = len(cost)
    total = np.full((n, n), np.inf)
    came = {}
    total[0, 0] = cost[0, 0]
    for i in range(n):
        for j in range(n):
            for di, dj in dense.STEPS:
                if (i, j) == (0, 0) or i - di < 0 or j - dj < 0:
                    continue
                crossed = [(i, j - t) for t in range(dj)] if di == 1 else [(i - t, j) for t in range(di)]
                c = total[i - di, j - dj] + sum(cost[a, b] for a, b in crossed) + dense.SLOPE_PENALTY * abs(di - dj)
                if c < total[i, j]:
                    total[i, j], came[i, j] = c, (di, dj)
    path = np.zeros(n)
    i = j = n - 1
    while i > 0:
        path[i] = j
        di, dj = came[i, j]
        for t in range(1, di):  # rows a long vertical step passes, on its straight line
            path[i - t] = j - dj * t / di
        i, j = i - di, j - dj
    return total[n - 1, n - 1] / n, path


def test_the_batched_warp_is_the_cell_by_cell_dynamic_programming(monkeypatch):
    rng = np.random.default_rng(11)
    n = 14
    grids = rng.random((6, n, n)) ** 3  # uneven costs: long steps, steep and shallow, get taken
    grids[0] = 0.0  # no features at all: the penalty keeps the diagonal
    grids[1, 3:11, 3:11] += 5.0 * np.eye(8)  # a costly diagonal: a detour pays the slope penalty
    # one free path, first step (1, 3), then diagonal, last step (3, 1): all else costs 1
    grids[2] = 1.0
    free = [(0, 0), (1, 1), (1, 2), (1, 3)] + [(i, i + 2) for i in range(2, n - 3)] + [(n - 3, n - 1), (n - 2, n - 1)]
    for a, b in free + [(n - 1, n - 1)]:
        grids[2, a, b] = 0.0
    closed = np.array([False, True, False, True, False, False])
    monkeypatch.setattr(dense, "PATH_SMOOTHING", 0)
    mean_cost, raw = warp_batch(grids, closed)
    for q in range(len(grids)):
        want_cost, want_path = _reference_warp(grids[q])
        assert mean_cost[q] == pytest.approx(want_cost, rel=1e-12, abs=1e-15)
        np.testing.assert_allclose(raw[q], want_path, atol=1e-12)
    assert mean_cost[0] == 0.0 and np.array_equal(raw[0], np.arange(n))
    assert np.any(np.abs(raw[1] - np.arange(n)) > 0)  # the detour was taken
    assert np.any(raw != np.round(raw))  # and some steep step, whose passed rows lie between samples
    assert raw[2, 1] == 3.0 and mean_cost[2] == pytest.approx(4 * dense.SLOPE_PENALTY / n)
    monkeypatch.undo()
    _, smoothed = warp_batch(grids, closed)
    np.testing.assert_allclose(smoothed, smooth_path(raw, closed, PATH_SMOOTHING), atol=1e-12)


def test_a_corner_turns_over_a_few_samples():
    # the 40 x 8 rectangle's corners fall on samples: each quarter turn is spread by the
    # smoothing (a Gaussian of one sample), its peak 40 % of the angle, and the turns add up to a lap
    rectangle = np.array([[0.0, 0.0], [40.0, 0.0], [40.0, 8.0], [0.0, 8.0]])
    turn = features(rectangle, True, np.eye(2))["turn"]
    assert turn.sum() == pytest.approx(2 * np.pi)
    assert turn.max() == pytest.approx(0.399 * np.pi / 2, abs=0.01)


def _limb(bend_degrees, elbow, counts, rng):
    """An open polyline of length 1, straight to its elbow at arc fraction ``elbow`` and bent there by
    ``bend_degrees``; ``counts`` points (upper part, forearm, both ends included) at uneven spacing."""
    turn = np.radians(bend_degrees)
    t_upper, t_fore = (np.concatenate([[0.0], np.sort(rng.uniform(0.0, 1.0, n - 2)), [1.0]]) for n in counts)
    upper = t_upper[:, None] * elbow * np.array([1.0, 0.0])
    fore = upper[-1] + t_fore[1:, None] * (1.0 - elbow) * np.array([np.cos(turn), np.sin(turn)])
    return np.vstack([upper, fore])


def _least_squares_turn(a, b):
    """The rotation that lays b's even samples best onto a's (as the assignment turns a matched curve)."""
    sa, sb = (resample_even(c, False, DENSE) for c in (a, b))
    sa, sb = sa - sa.mean(axis=0), sb - sb.mean(axis=0)
    angle = np.arctan2((sb[:, 0] * sa[:, 1] - sb[:, 1] * sa[:, 0]).sum(), (sb * sa).sum())
    return np.array([[np.cos(angle), -np.sin(angle)], [np.sin(angle), np.cos(angle)]])


@pytest.mark.parametrize("bend_a, bend_b", [(60, -13), (-85, 60), (30, -30), (120, -100), (45, 20)])
def test_an_elbow_bent_the_other_way_stays_paired_with_its_counterpart(bend_a, bend_b):
    # the figure sets' limbs: the elbow at the same arc fraction in every pose, bent either way; the
    # truth is uniform in arc length. A squared turning difference paid less for passing two elbows
    # bent opposite ways by each other (a^2 + b^2) than for pairing them ((a - b)^2): the path ran 3 %
    # off the diagonal over the middle of the limb. Different point counts and spacing on each side.
    rng = np.random.default_rng(5)
    a = _limb(bend_a, 0.46, (10, 14), rng)
    b = _limb(bend_b, 0.46, (17, 21), rng)
    fa, fb = features(a, False, np.eye(2)), features(b, False, _least_squares_turn(a, b))
    _, match = warp_batch(cost_batch([(fa, fb)]), np.array([False]))
    assert np.abs(match[0] / (DENSE - 1) - np.linspace(0.0, 1.0, DENSE)).max() < 0.005


def test_the_turning_cost_obeys_the_triangle_inequality():
    # pairing two samples through a third never beats pairing them directly (turns of either sign,
    # directions and positions alike): so passing two unlike corners by each other onto straight
    # stretches (turn 0) never pays less than pairing them; a squared difference breaks this
    rng = np.random.default_rng(3)
    turns = np.concatenate([rng.uniform(-1.5, 1.5, DENSE - 1), [0.0]])
    flat = {"pos": np.zeros((DENSE, 2)), "tan": np.zeros(DENSE)}
    grid = cost_batch([({**flat, "turn": turns}, {**flat, "turn": turns})])[0]
    through = grid[:, :, None] + grid[None, :, :]  # [x, y, z]: x to y, then y to z
    excess = grid[:, None, :] - through  # [x, y, z]: direct x to z minus the way through y
    assert excess.max() <= 1e-12
    zero = DENSE - 1  # the straight sample: an elbow of +a and one of -b cost |a| + |b| paired
    opposite = (turns[:, None] > 0) & (turns[None, :] < 0)
    np.testing.assert_allclose(grid[opposite], (grid[:, zero][:, None] + grid[zero][None, :])[opposite], atol=1e-12)
