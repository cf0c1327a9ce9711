"""Sampling: random legal drawings, as weights inside the complex (paper "Sampling").

A simplex with k vertices is chosen with probability proportional to its weight-space
volume times ``density**(k - 1)`` (the paper's sampling density, so that simplices of
different dimension can be compared), then a point uniform in it (Dirichlet(1) over its
vertices).

``near=w0`` makes samples prefer one drawing: the target density becomes the above times
``exp(-|w - w0|^2 / (2 spread^2))`` (distances in weight space). It is sampled exactly by
rejection: each simplex is proposed with its weight times the Gaussian factor at its point
closest to w0 (an upper bound over the simplex), and a proposal w is kept with probability
``exp(-(|w - w0|^2 - d_min^2) / (2 spread^2))``.
"""

from __future__ import annotations

import numpy as np

from ..checks import MAX_SAMPLES, check_float, check_int, check_weights
from ..complex import SimplicialComplex
from ..geometry.simplex import uniform_simplex_weights
from .projection import project_simplices

__all__ = ["sample"]

MAX_PROPOSALS = 20_000_000  # give up on `near` sampling past this many rejected proposals


def _points_in(cx: SimplicialComplex, idx: np.ndarray, rng: np.random.Generator) -> np.ndarray:
    """Uniform points in the simplices ``idx`` (one per entry), vectorised per simplex size."""
    out = np.empty((len(idx), cx.n_d))
    sizes = cx.sizes[idx]
    for k in np.unique(sizes):
        rows = np.flatnonzero(sizes == k)
        lam = uniform_simplex_weights(len(rows), int(k), rng)  # (r, k)
        verts = cx.points[cx.simplex_array[idx[rows], :k]]  # (r, k, n_d)
        out[rows] = np.einsum("rk,rkn->rn", lam, verts)
    return out


def _weight_space_distances(cx: SimplicialComplex, w0: np.ndarray) -> np.ndarray:
    """(S,) squared weight-space distance from w0 to every simplex (exact)."""
    d2 = np.empty(len(cx))
    for k in np.unique(cx.sizes):
        idx = np.flatnonzero(cx.sizes == k)
        V = cx.points[cx.simplex_array[idx, :k]] - w0  # (s, k, n_d)
        d2[idx] = project_simplices(V @ np.swapaxes(V, 1, 2), np.zeros((len(idx), k)), 0.0)[1]
    return d2


def sample(
    complex: SimplicialComplex, k: int, rng=None, density: float = 1.0, near=None, spread: float = 0.1
) -> np.ndarray:
    """k weight vectors (k, n_d) inside the complex.

    rng: a numpy Generator or a seed. density: the paper's rho (> 0). near: optional (n_d,)
    weights to sample around, spread: the Gaussian's standard deviation in weight space.
    """
    cx = complex
    k = check_int("k", k, minimum=0, maximum=MAX_SAMPLES)
    density = check_float("density", density, minimum=0.0, open_min=True)
    if len(cx) == 0:
        raise ValueError("the complex has no simplices: there is no legal drawing to sample")
    rng = rng if isinstance(rng, np.random.Generator) else np.random.default_rng(rng)
    log_w = np.log(np.clip(cx.volumes, 1e-300, None)) + (cx.sizes - 1) * np.log(density)
    log_w[cx.volumes <= 0] = -np.inf
    if not np.isfinite(log_w).any():
        raise ValueError("every simplex of the complex has zero volume: nothing to sample from")
    if near is None:
        p = np.exp(log_w - log_w.max())
        return _points_in(cx, rng.choice(len(cx), size=k, p=p / p.sum()), rng)

    w0 = check_weights("near", near, cx.n_d)
    spread = check_float("spread", spread, minimum=0.0, open_min=True)
    two_s2 = 2.0 * spread * spread
    dmin2 = _weight_space_distances(cx, w0)
    log_q = log_w - dmin2 / two_s2
    q = np.exp(log_q - log_q.max())
    q /= q.sum()
    out = np.empty((k, cx.n_d))
    filled, proposed, batch = 0, 0, max(64, 2 * k)
    while filled < k:
        if proposed > MAX_PROPOSALS:
            raise ValueError(
                f"near-sampling accepted only {filled} of {k} samples in {proposed} proposals: "
                f"spread={spread} is too small for this complex; use a larger spread"
            )
        idx = rng.choice(len(cx), size=batch, p=q)
        W = _points_in(cx, idx, rng)
        excess = (np.einsum("kn,kn->k", W - w0, W - w0) - dmin2[idx]) / two_s2
        keep = W[rng.random(batch) < np.exp(-np.clip(excess, 0.0, None))]
        take = min(len(keep), k - filled)
        out[filled : filled + take] = keep[:take]
        filled += take
        proposed += batch
        rate = max(len(keep), 1) / batch
        batch = int(min(1_000_000, max(64, 1.2 * (k - filled) / rate)))
    return out
