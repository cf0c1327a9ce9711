"""A kernel surrogate of the legal region, for choosing questions and labelling points.

GP-style regression on +-1 labels (legal +1, illegal -1) over the weights, with an RBF
kernel on the regular-simplex embedding (unit edges, so one length scale fits every
direction): f(x) = k(x, X) (K + r I)^-1 y is the posterior mean and
s(x)^2 = 1 - k(x, X) (K + r I)^-1 k(X, x) the posterior variance of a unit-amplitude GP.
sign(f) labels a point; |f| / s is how many standard deviations it sits from the
decision boundary, so the smallest |f| / s is the point most likely mislabelled (uncertainty
sampling with the exploration built in: far from every answer s is large and f small); it
shortlists the questions.

The shortlist is ranked by expected error reduction: adding an answer y at x changes the
posterior in closed form (f(q) += c(q, x) (y - f(x)) / (s(x)^2 + r), s(q)^2 -= c(q, x)^2 /
(s(x)^2 + r), c the posterior covariance), so for each candidate x the expected number of
evaluation points labelled wrong afterwards, sum_q Phi(-|f(q)| / s(q)) averaged over y = +-1
with probabilities Phi(+-f(x) / s(x)), costs two matrix products. Asking where that is
smallest spends questions where they fix the most area of the complex (the agreement a user
sees), not only where one point is most uncertain.

The length scale and ridge r are chosen by closed-form leave-one-out squared error
(one factorisation of K + r I per pair of the grid). Everything is a
deterministic function of the training points: no random restarts.

Another embedding of the weights can be given (`basis`, e.g. `metric.drawing_embedding`: the
distances between the drawings the weights blend; or a function of the weights,
`contacts.ContactEmbedding`: how near the blend's curves come to touching), and `choose_basis`
picks among several by the same leave-one-out error. The default strategy keeps the regular
simplex: the drawings' metric was measured better on some sets and worse on others, the contact
features better on contact rules but with a costlier build (benchmarks/README.md, fourth and
sixth sessions).
"""

from __future__ import annotations

import functools
from collections.abc import Callable
from functools import lru_cache

import numpy as np
import scipy.linalg as sl
from scipy.special import ndtr
from threadpoolctl import ThreadpoolController

from ..geometry.simplex import regular_simplex_embedding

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


#: an embedding of the weights: None (the regular simplex), an (n, m) matrix (`metric.drawing_embedding`)
#: or a function of (k, n) weights to (k, m) points (`contacts.ContactEmbedding`)
Basis = np.ndarray | Callable[[np.ndarray], np.ndarray] | None


def embed(weights: np.ndarray, basis: Basis = None) -> np.ndarray:
    """(k, n) barycentric weights -> (k, n-1) points of a regular simplex with unit edges, or
    with `basis` ((n, m), e.g. `metric.drawing_embedding`) the points weights @ basis, or with a
    callable basis (`contacts.ContactEmbedding`) its points."""
    w = np.atleast_2d(np.asarray(weights, dtype=np.float64))
    if callable(basis):
        return np.asarray(basis(w), dtype=np.float64)
    return w @ (_embedding(w.shape[1]) if basis is None else basis)


def squared_distances(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    d2 = (a * a).sum(axis=1)[:, None] + (b * b).sum(axis=1)[None, :] - 2.0 * (a @ b.T)
    return np.maximum(d2, 0.0)


def rbf(a: np.ndarray, b: np.ndarray, length_scale: float) -> np.ndarray:
    return np.exp(squared_distances(a, b) * (-0.5 / length_scale**2))


def _loo_scores(x: np.ndarray, y: np.ndarray) -> list[tuple[float, float, float]]:
    """(leave-one-out squared error, length scale, ridge) of every pair of the grid that factors.

    For A = K + r I and alpha = A^-1 y, the leave-one-out residual of point i is
    alpha_i / (A^-1)_ii (no refits)."""
    d2 = squared_distances(x, x)
    scores = []
    diag = np.diag_indices(len(y))
    for h in LENGTH_SCALES[::-1]:
        k = np.exp(d2 * (-0.5 / h**2))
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
    return scores


def _learnable(y: np.ndarray) -> bool:
    return len(y) >= 3 and not np.all(y == y[0])


@one_blas_thread
def tune(x: np.ndarray, y: np.ndarray) -> tuple[float, float]:
    """(length scale, ridge) with the smallest leave-one-out squared error on (x, y).
    Near-ties go to the smoother fit."""
    y = np.asarray(y, dtype=np.float64)
    scores = _loo_scores(x, y) if _learnable(y) else []
    if not scores:
        return DEFAULT_LENGTH_SCALE, DEFAULT_RIDGE
    # the smoothest fit (largest length scale, then largest ridge) within TOLERANCE of the best
    low = min(e for e, _, _ in scores)
    return max(((h, r) for e, h, r in scores if e <= low * (1.0 + TOLERANCE)))


@one_blas_thread
def choose_basis(weights: np.ndarray, y: np.ndarray, bases) -> int:
    """Index of the embedding among `bases` (each None, the regular simplex, or an (n, m) basis
    of `embed`) whose best leave-one-out error on (weights, y) is smallest; the first wins
    ties, and while every label is the same (nothing to learn)."""
    y = np.asarray(y, dtype=np.float64)
    if len(bases) < 2 or not _learnable(y):
        return 0
    errors = [min((e for e, _, _ in _loo_scores(embed(weights, b), y)), default=np.inf) for b in bases]
    return int(np.argmin(errors))


class Surrogate:
    """The fitted regression: posterior mean and standard deviation at any weights."""

    @one_blas_thread
    def __init__(
        self,
        weights: np.ndarray,
        labels: np.ndarray,
        length_scale: float,
        ridge: float,
        basis: Basis = None,
    ):
        self.basis = basis  # the embedding of the weights (`embed`): None for the regular simplex
        self.x = embed(weights, basis)
        self.y = np.where(np.asarray(labels, dtype=bool), 1.0, -1.0)
        self.length_scale = float(length_scale)
        self.ridge = float(ridge)
        k = rbf(self.x, self.x, self.length_scale)
        k[np.diag_indices_from(k)] += self.ridge
        self._chol = sl.cho_factor(k, lower=True)
        self.alpha = sl.cho_solve(self._chol, self.y)

    @one_blas_thread
    def kernel_to(self, weights: np.ndarray) -> np.ndarray:
        return rbf(embed(weights, self.basis), self.x, self.length_scale)

    @one_blas_thread
    def mean(self, weights: np.ndarray, chunk: int = 8192) -> np.ndarray:
        """f at each weight vector (legal where f > 0); chunked to bound memory."""
        w = np.atleast_2d(weights)
        return (
            np.concatenate([self.kernel_to(w[i : i + chunk]) @ self.alpha for i in range(0, len(w), chunk)])
            if len(w)
            else np.zeros(0)
        )

    @one_blas_thread
    def posterior(self, weights: np.ndarray) -> Posterior:
        """Mean, standard deviation and what rank-one updates need, at (g, n) weights."""
        x = embed(weights, self.basis)
        k = rbf(x, self.x, self.length_scale)
        v = sl.solve_triangular(self._chol[0], k.T, lower=True, check_finite=False)  # L^-1 k(X, q), K + rI = L L^T
        return Posterior(self, x, k @ self.alpha, np.maximum(1.0 - np.sum(v * v, axis=0), 1e-12), v)


class Posterior:
    """The surrogate at a fixed set of points (see `Surrogate.posterior`)."""

    def __init__(self, surrogate: Surrogate, x: np.ndarray, mean: np.ndarray, variance: np.ndarray, v: np.ndarray):
        self.surrogate, self.x, self.mean, self.variance, self._v = surrogate, x, mean, variance, v

    @property
    def std(self) -> np.ndarray:
        return np.sqrt(self.variance)

    @one_blas_thread
    def expected_errors(self, choices: np.ndarray) -> np.ndarray:
        """For each point `choices` indexes: the expected number of these points whose
        sign(f) is wrong once that point's answer is added.

        A point's chance of being wrong is Phi(-|f| / s); the answer is +1 with probability
        Phi(f(x) / s(x)). Closed-form rank-one updates (module docstring), no refits.
        """
        sur = self.surrogate
        choices = np.asarray(choices, dtype=np.int64)
        fc, var_c = self.mean[choices], self.variance[choices]
        cov = rbf(self.x, self.x[choices], sur.length_scale) - self._v.T @ self._v[:, choices]  # (g, c)
        gain = cov / (var_c + sur.ridge)
        s_new = np.sqrt(np.maximum(self.variance[:, None] - cov * gain, 1e-12))
        p_legal = ndtr(fc / np.sqrt(var_c))
        total = np.zeros(len(choices))
        for answer, p in ((1.0, p_legal), (-1.0, 1.0 - p_legal)):
            f_new = self.mean[:, None] + gain * (answer - fc)
            total += p * ndtr(-np.abs(f_new) / s_new).sum(axis=0)
        return total
