"""A kernel surrogate of the legal region, for choosing questions and labelling points.

GP-style regression on +-1 labels (legal +1, illegal -1) over the weights, with an RBF
kernel on the regular-simplex embedding (unit edges, so one length scale fits every
direction): f(x) = k(x, X) (K + r I)^-1 y is the posterior mean and
s(x)^2 = 1 - k(x, X) (K + r I)^-1 k(X, x) the posterior variance of a unit-amplitude GP.
sign(f) labels a point; |f| / s is how many standard deviations it sits from the
decision boundary, so the smallest |f| / s is the point most likely mislabelled (uncertainty
sampling with the exploration built in: far from every answer s is large and f small).

The length scale and ridge r are chosen by closed-form leave-one-out squared error
(one eigendecomposition of K per length scale covers every ridge). Everything is a
deterministic function of the training points: no random restarts.
"""

from __future__ import annotations

import functools
from functools import lru_cache

import numpy as np
import scipy.linalg as sl

from ..geometry.simplex import regular_simplex_embedding

from threadpoolctl import ThreadpoolController

LENGTH_SCALES = tuple(np.geomspace(0.05, 0.6, 8))  # in weight space, simplex edges of length 1
RIDGES = (1e-3, 1e-2, 1e-1, 0.3)
DEFAULT_LENGTH_SCALE = 0.2  # used while every label is the same (leave-one-out cannot tell)
DEFAULT_RIDGE = 1e-2
TOLERANCE = 0.05  # leave-one-out errors this close to the best count as equal


@lru_cache(maxsize=1)
def _controller() -> ThreadpoolController:
    return ThreadpoolController()


def one_blas_thread(fn):
    """Run `fn` with BLAS/LAPACK limited to one thread: the matrices here have a few hundred
    rows, and on a busy machine threaded OpenBLAS spends 100-1000x longer waiting than working."""

    @functools.wraps(fn)
    def wrapper(*args, **kwargs):
        with _controller().limit(limits=1):
            return fn(*args, **kwargs)

    return wrapper


@lru_cache(maxsize=8)
def _embedding(n: int) -> np.ndarray:
    return regular_simplex_embedding(n)


def embed(weights: np.ndarray) -> np.ndarray:
    """(k, n) barycentric weights -> (k, n-1) points of a regular simplex with unit edges."""
    w = np.atleast_2d(np.asarray(weights, dtype=np.float64))
    return w @ _embedding(w.shape[1])


def squared_distances(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    d2 = (a * a).sum(axis=1)[:, None] + (b * b).sum(axis=1)[None, :] - 2.0 * (a @ b.T)
    return np.maximum(d2, 0.0)


def rbf(a: np.ndarray, b: np.ndarray, length_scale: float) -> np.ndarray:
    return np.exp(squared_distances(a, b) * (-0.5 / length_scale ** 2))


@one_blas_thread
def tune(x: np.ndarray, y: np.ndarray) -> tuple[float, float]:
    """(length scale, ridge) with the smallest leave-one-out squared error on (x, y).

    For A = K + r I and alpha = A^-1 y, the leave-one-out residual of point i is
    alpha_i / (A^-1)_ii (no refits). Near-ties go to the smoother fit.
    """
    y = np.asarray(y, dtype=np.float64)
    if len(y) < 3 or np.all(y == y[0]):
        return DEFAULT_LENGTH_SCALE, DEFAULT_RIDGE
    d2 = squared_distances(x, x)
    scores = []
    diag = np.diag_indices(len(y))
    for h in LENGTH_SCALES[::-1]:
        k = np.exp(d2 * (-0.5 / h ** 2))
        for r in RIDGES:
            a = k.copy()
            a[diag] += r
            c, info = sl.lapack.dpotrf(a, lower=1)
            if info != 0:
                continue
            alpha = sl.cho_solve((c, True), y, check_finite=False)
            inv, info = sl.lapack.dpotri(c, lower=1)
            if info != 0:
                continue
            residual = alpha / np.diag(inv)
            scores.append((float(residual @ residual), float(h), float(r)))
    if not scores:
        return DEFAULT_LENGTH_SCALE, DEFAULT_RIDGE
    # the smoothest fit (largest length scale, then largest ridge) within TOLERANCE of the best
    low = min(e for e, _, _ in scores)
    return max(((h, r) for e, h, r in scores if e <= low * (1.0 + TOLERANCE)))


class Surrogate:
    """The fitted regression: posterior mean and standard deviation at any weights."""

    @one_blas_thread
    def __init__(self, weights: np.ndarray, labels: np.ndarray, length_scale: float, ridge: float):
        self.x = embed(weights)
        self.y = np.where(np.asarray(labels, dtype=bool), 1.0, -1.0)
        self.length_scale = float(length_scale)
        self.ridge = float(ridge)
        k = rbf(self.x, self.x, self.length_scale)
        k[np.diag_indices_from(k)] += self.ridge
        self._chol = sl.cho_factor(k, lower=True)
        self.alpha = sl.cho_solve(self._chol, self.y)

    @one_blas_thread
    def kernel_to(self, weights: np.ndarray) -> np.ndarray:
        return rbf(embed(weights), self.x, self.length_scale)

    @one_blas_thread
    def mean(self, weights: np.ndarray, chunk: int = 8192) -> np.ndarray:
        """f at each weight vector (legal where f > 0); chunked to bound memory."""
        w = np.atleast_2d(weights)
        return np.concatenate([self.kernel_to(w[i:i + chunk]) @ self.alpha for i in range(0, len(w), chunk)]) \
            if len(w) else np.zeros(0)

    @one_blas_thread
    def mean_from_kernel(self, kq: np.ndarray) -> np.ndarray:
        return kq @ self.alpha

    @one_blas_thread
    def std_from_kernel(self, kq: np.ndarray) -> np.ndarray:
        """Posterior standard deviation given k(q, X) rows (see module docstring)."""
        v = sl.solve_triangular(self._chol[0], kq.T, lower=True, check_finite=False)
        return np.sqrt(np.maximum(1.0 - np.sum(v * v, axis=0), 1e-12))
