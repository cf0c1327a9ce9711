"""The dense matching's path: the dynamic programming's staircase is smoothed to sub-sample positions."""

from __future__ import annotations

import numpy as np

from sfwidgets.geometry.correspondence.dense import PATH_SMOOTHING, smooth_path, warp_batch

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


def test_a_closed_path_is_smoothed_across_its_start_a_lap_on():
    # a zigzag about j = i + 1/4: the triangular mean is exactly i + 1/4 everywhere, the start
    # included, only when the rows before the start are the path's last rows a lap back
    i = np.arange(N, dtype=float)
    zigzag = i + 0.5 * (i % 2)
    smoothed = smooth_path(zigzag[None], np.array([True]), PATH_SMOOTHING)[0]
    np.testing.assert_allclose(smoothed, i + 0.25, atol=1e-12)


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
