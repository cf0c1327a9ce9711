"""Point by point along a pair of matched curves: dynamic programming on arc length and turning.

Both curves are resampled evenly (``DENSE`` samples); the local cost of pairing sample i of the
reference with sample j of the other curve compares their directions of travel, their turning
(so corners, curvature extrema and inflections line up) and their positions relative to the
curve. The turning is compared by its absolute difference, a metric: pairing a corner with one
turning the other way never costs more than passing both by on straight stretches, so an elbow
bent one way in one drawing and the other way in the next stays paired with its counterpart (a
squared difference, a^2 + b^2 + 2|ab| against a^2 + b^2 for the detour, pushed such a path a few
samples off the diagonal over the whole limb). A monotone path through the (i, j) grid with
local slopes between 1/3 and 3 minimises the summed cost (dynamic time warping with slope
limits, cf. Sebastian, Klein & Kimia 2003, "On aligning curves"). Every row of the grid
depends only on the three rows before it, so a whole batch of curve pairs and start-point
candidates is solved at once, one numpy step a row.
The path is a staircase of whole samples (about 1 % of a curve each); a short moving average
along it (``PATH_SMOOTHING``) places each matched position between samples.
"""

from __future__ import annotations

import numpy as np

from .sampling import resample_even, tangent_angles, turning

__all__ = ["DENSE", "features", "smooth_path", "warp_batch"]

DENSE = 96  # samples per curve for the dense matching
W_TANGENT = 1.0  # 1 - cos(difference of travel directions)
W_TURN = 0.5  # absolute difference of (smoothed) turning angles, radians: a metric (see the module docstring)
W_POSITION = 2.0  # squared distance of positions relative to the curve, in curve lengths
SLOPE_PENALTY = 0.02  # extra cost of each step off the diagonal: keeps arc length where features are silent
PATH_SMOOTHING = 3  # matched positions averaged over 2 * 3 + 1 rows (triangular weights): sub-sample positions

# steps (di, dj) into cell (i, j); each passes through the cells it skips in j (or i)
STEPS = ((1, 1), (1, 2), (2, 1), (1, 3), (3, 1))


def features(points: np.ndarray, closed: bool, rotation: np.ndarray) -> dict:
    """Dense samples of one (oriented) curve: positions relative to its centroid over its length, directions, turns."""
    s = resample_even(points, closed, DENSE) @ rotation.T
    seg = np.diff(np.vstack([s, s[:1]]) if closed else s, axis=0)
    length = float(np.linalg.norm(seg, axis=1).sum()) or 1.0
    rel = (s - s.mean(axis=0)) / length
    return {"pos": rel, "tan": tangent_angles(s, closed), "turn": turning(s, closed, smooth=1.0)}


def _costs(fa: dict, fb: dict) -> np.ndarray:
    """(n, n) local cost of pairing sample i of a with sample j of b (b already started and turned)."""
    tan = 1.0 - np.cos(fa["tan"][:, None] - fb["tan"][None, :])
    turn = np.abs(fa["turn"][:, None] - fb["turn"][None, :])
    pos = ((fa["pos"][:, None, :] - fb["pos"][None, :, :]) ** 2).sum(axis=2)
    return W_TANGENT * tan + W_TURN * turn + W_POSITION * pos


def cost_batch(pairs: list[tuple[dict, dict]]) -> np.ndarray:
    """(P, n, n) local costs of a list of feature pairs."""
    return np.stack([_costs(a, b) for a, b in pairs])


def warp_batch(cost: np.ndarray, closed: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Best monotone paths through a batch of (n, n) cost grids, from (0, 0) to (n - 1, n - 1).

    A step (1, k) pays the k cells of its row it crosses, a step (k, 1) the k cells of its
    column, so every path pays about as many cells whatever its slope. Returns the (P,) mean
    cost per sample along each path and (P, n) the matched position in b (a fractional sample
    index: the path's staircase smoothed by :func:`smooth_path`) of every sample of a.
    """
    p, n, _ = cost.shape
    total = np.full((p, n, n), np.inf)
    choice = np.zeros((p, n, n), dtype=np.int8)
    total[:, 0, 0] = cost[:, 0, 0]
    for i in range(1, n):
        best = np.full((p, n), np.inf)
        arg = np.zeros((p, n), dtype=np.int8)
        for s, (di, dj) in enumerate(STEPS):
            if i - di < 0:
                continue
            prev = total[:, i - di, : n - dj]
            if di == 1:  # cells (i, j - t), t < dj
                run = cost[:, i, dj:].copy()
                for t in range(1, dj):
                    run += cost[:, i, dj - t : n - t]
            else:  # cells (i - t, j), t < di
                run = cost[:, i, 1:].copy()
                for t in range(1, di):
                    run += cost[:, i - t, 1:]
            cand = np.full((p, n), np.inf)
            cand[:, dj:] = prev + run + (0.0 if di == dj else SLOPE_PENALTY * abs(di - dj))
            better = cand < best
            best[better] = cand[better]
            arg[better] = s
        total[:, i] = best
        choice[:, i] = arg
    steps = np.array(STEPS)
    rows = np.arange(p)
    match = np.zeros((p, n))
    at_i = np.full(p, n - 1)
    at_j = np.full(p, n - 1)
    active = np.ones(p, dtype=bool)
    while active.any():
        match[rows[active], at_i[active]] = at_j[active]
        taken = choice[rows, at_i, at_j]
        di, dj = steps[taken, 0], steps[taken, 1]
        active &= at_i > 0
        for t in (1, 2):  # rows a long vertical step passes: on the straight line between its ends
            mid = active & (di > t)
            match[rows[mid], at_i[mid] - t] = at_j[mid] - dj[mid] * t / di[mid]
        at_i = np.where(active, at_i - di, at_i)
        at_j = np.where(active, at_j - dj, at_j)
    mean_cost = total[:, n - 1, n - 1] / n
    return mean_cost, smooth_path(match, closed, PATH_SMOOTHING)


def smooth_path(match: np.ndarray, closed: np.ndarray, radius: int) -> np.ndarray:
    """(P, n) matched positions averaged over 2 radius + 1 rows with triangular weights.

    A dynamic-programming path moves in whole samples, (1, 2) then (2, 1) where the truth is a
    straight line between them; the weighted mean puts each position between samples. Open paths
    are continued past their ends by point reflection (their ends stay put and a straight path
    stays straight), closed ones a lap on (j + n). A positive-weight mean of a monotone sequence
    stays monotone.
    """
    p, n = match.shape
    r = min(int(radius), n - 2)
    if r <= 0:
        return match
    weights = np.concatenate([np.arange(1, r + 2), np.arange(r, 0, -1)]).astype(np.float64)
    weights /= weights.sum()
    lap = np.concatenate([match[:, -r:] - n, match, match[:, :r] + n], axis=1)
    before = 2.0 * match[:, :1] - match[:, r:0:-1]
    after = 2.0 * match[:, -1:] - match[:, -2 : -r - 2 : -1]
    reflected = np.concatenate([before, match, after], axis=1)
    extended = np.where(np.asarray(closed, dtype=bool)[:, None], lap, reflected)
    return np.lib.stride_tricks.sliding_window_view(extended, 2 * r + 1, axis=1) @ weights
