"""The paper's uncertainty diffusion (Eq. 1) on one level's sample-point graph.

Legal points hold 1, illegal -1, unknown points start at 0 and are repeatedly set to
v(p) = tanh(mean of the neighbours' values at the start of the iteration). Unknown
points with the smallest |v| sit between legal and illegal neighbours: ask them first.
"""

from __future__ import annotations

from functools import lru_cache

import numpy as np
import scipy.sparse as sp

from ..geometry.subdivision import subdivision_level

DEFAULT_ITERATIONS = 4


@lru_cache(maxsize=32)
def neighbour_operator(d: int, level: int) -> sp.csr_matrix:
    """Row-normalised adjacency (mean over neighbours) of a level's sample points."""
    lv = subdivision_level(d, level)
    e = lv.edges()
    n = len(lv.numerators)
    rows = np.concatenate([e[:, 0], e[:, 1]])
    cols = np.concatenate([e[:, 1], e[:, 0]])
    adj = sp.csr_matrix((np.ones(len(rows)), (rows, cols)), shape=(n, n))
    deg = np.asarray(adj.sum(axis=1)).ravel()
    deg[deg == 0] = 1.0
    return sp.diags(1.0 / deg) @ adj


def diffuse(status: np.ndarray, d: int, level: int, iterations: int = DEFAULT_ITERATIONS, history: bool = False):
    """Diffusion values for a level's points.

    status: (p,) +1 legal, -1 illegal, 0 unknown, aligned with `subdivision_level(d, level)`.
    Returns (p,) values (classified points keep +-1); with ``history`` a list of the
    values after each iteration (for the paper's Fig. 3).
    """
    status = np.asarray(status, dtype=np.float64)
    op = neighbour_operator(d, level)
    unknown = status == 0
    v = status.copy()
    steps = []
    for _ in range(iterations):
        v = np.where(unknown, np.tanh(op @ v), status)
        if history:
            steps.append(v.copy())
    return steps if history else v
