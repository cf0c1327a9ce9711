"""Simplex math shared by every layer: volumes, barycentric coordinates, embeddings."""

from __future__ import annotations

import math

import numpy as np


def simplex_volumes(vertices: np.ndarray) -> np.ndarray:
    """k-dimensional volumes of simplices given as (s, k+1, D) vertex arrays (Gram determinant).

    vol = sqrt(det(E E^T)) / k!, E = rows v_i - v_0. Works for any embedding dimension D >= k;
    a single vertex (k = 0) has volume 1 by convention (a point counts once).
    """
    v = np.asarray(vertices, dtype=np.float64)
    if v.ndim != 3:
        raise ValueError(f"expected (s, k+1, D) vertices, got shape {v.shape}")
    k = v.shape[1] - 1
    if k == 0:
        return np.ones(v.shape[0])
    e = v[:, 1:, :] - v[:, :1, :]
    gram = e @ np.swapaxes(e, 1, 2)
    det = np.linalg.det(gram)
    return np.sqrt(np.clip(det, 0.0, None)) / math.factorial(k)


def regular_simplex_embedding(n: int) -> np.ndarray:
    """(n, n-1) coordinates of a regular simplex with unit edges, centred at the origin.

    Barycentric weights W (k, n) map to W @ E: 3 drawings give an equilateral triangle,
    4 a regular tetrahedron.
    """
    if n < 1:
        raise ValueError("n must be at least 1")
    if n == 1:
        return np.zeros((1, 0))
    # Centre the standard basis of R^n and take an orthonormal basis of the plane sum = 0.
    centred = np.eye(n) - 1.0 / n
    u, _, _ = np.linalg.svd(centred)
    coords = centred @ u[:, : n - 1]
    return coords / math.sqrt(2.0)


def barycentric_in(points: np.ndarray, vertices: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Affine coordinates of ``points`` (q, D) with respect to one simplex's ``vertices`` (k, D).

    Returns (lam (q, k) summing to 1, residual distance (q,)) from a least-squares fit,
    so points off the simplex's affine hull get a positive residual.
    """
    p = np.atleast_2d(np.asarray(points, dtype=np.float64))
    v = np.asarray(vertices, dtype=np.float64)
    if len(v) == 1:
        return np.ones((len(p), 1)), np.linalg.norm(p - v[0], axis=1)
    d = (v[1:] - v[0]).T  # (D, k-1)
    coef, *_ = np.linalg.lstsq(d, (p - v[0]).T, rcond=None)
    lam = np.vstack([1.0 - coef.sum(axis=0), coef]).T
    resid = np.linalg.norm(lam @ v - p, axis=1)
    return lam, resid


def uniform_simplex_weights(k: int, n: int, rng: np.random.Generator) -> np.ndarray:
    """k weight vectors drawn uniformly from the (n-1)-simplex (Dirichlet(1, ..., 1))."""
    return rng.dirichlet(np.ones(n), size=k)
