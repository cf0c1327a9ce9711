"""Proposing subsets of a large set of drawings: groups of drawings close in image space.

Candidates are compact groups: every drawing with its nearest neighbours, and the maximal
cliques of the k-nearest-neighbour graph (networkx). A greedy cover then grows a chain of
candidates from the most compact of the largest ones, each new subset sharing ``overlap``
drawings (a face) with one already chosen and covering the most drawings not yet covered (ties: the
smaller diameter). When no candidate overlaps that much, the overlap asked for drops; when
none overlaps at all, the cheapest edge of the minimum spanning tree between covered and
uncovered drawings seeds a bridging subset. So every drawing is in a subset and the
subsets are connected through shared drawings.
"""

from __future__ import annotations

import networkx as nx
import numpy as np
from scipy.spatial.distance import pdist, squareform

from ..checks import check_int
from ..geometry.drawing import Drawing, stack_points

__all__ = ["propose_subsets", "image_distances"]


def image_distances(drawings) -> np.ndarray:
    """(n, n) L2 distances between drawings (Drawings, (n, N, 2) points or (n, D) image vectors).

    Rounded to 9 significant digits of the largest distance, so that distances equal up to
    floating-point noise (symmetric sets of drawings) tie and ties go to the lower index.
    """
    if isinstance(drawings, (list, tuple)) and drawings and isinstance(drawings[0], Drawing):
        X = stack_points(drawings).reshape(len(drawings), -1)
    else:
        X = np.asarray(drawings, dtype=np.float64)
        X = X.reshape(len(X), -1)
    if not np.all(np.isfinite(X)):
        raise ValueError("a drawing has a NaN or infinite coordinate")
    D = squareform(pdist(X))
    scale = float(D.max()) if D.size else 0.0
    return np.round(D / scale, 9) * scale if scale > 0 else D


def _diameter(D: np.ndarray, s: tuple[int, ...]) -> float:
    idx = list(s)
    return float(D[np.ix_(idx, idx)].max())


def _nearest(D: np.ndarray, v: int, pool, k: int) -> list[int]:
    pool = np.array([p for p in pool if p != v], dtype=np.int64)
    order = pool[np.argsort(D[v, pool], kind="stable")]
    return order[:k].tolist()


def propose_subsets(
    drawings, max_size: int = 4, overlap: int = 2, neighbours: int | None = None
) -> list[tuple[int, ...]]:
    """Subsets (sorted index tuples of 2..max_size drawings) covering every drawing.

    drawings: registered Drawings, (n, N, 2) points or (n, D) image vectors. overlap: how many
    drawings a new subset should share with the chosen ones (2 = an edge, so morphs and tugs
    can cross between subsets away from a single shared drawing). neighbours: k of the
    k-nearest-neighbour graph (default max_size - 1).
    """
    D = image_distances(drawings)
    n = len(D)
    if n < 2:
        raise ValueError(f"need at least 2 drawings, got {n}")
    max_size = check_int("max_size", max_size, minimum=2, maximum=6)  # one complex covers at most 6 drawings
    overlap = check_int("overlap", overlap, minimum=1, maximum=max_size - 1)
    if n <= max_size:
        return [tuple(range(n))]
    k = max_size - 1 if neighbours is None else check_int("neighbours", neighbours, minimum=1, maximum=n - 1)

    candidates: set[tuple[int, ...]] = set()
    for v in range(n):
        candidates.add(tuple(sorted([v] + _nearest(D, v, range(n), max_size - 1))))
    knn = nx.Graph()
    knn.add_nodes_from(range(n))
    knn.add_edges_from((v, u) for v in range(n) for u in _nearest(D, v, range(n), k))
    for clique in nx.find_cliques(knn):
        if len(clique) < 2:
            continue
        if len(clique) <= max_size:
            candidates.add(tuple(sorted(clique)))
        else:
            for v in clique:
                candidates.add(tuple(sorted([v] + _nearest(D, v, clique, max_size - 1))))
    cands = sorted(candidates, key=lambda s: (_diameter(D, s), s))
    diam = {s: _diameter(D, s) for s in cands}

    seed = min(cands, key=lambda s: (-len(s), diam[s], s))  # the most compact of the largest
    chosen = [seed]
    covered = set(seed)
    mst = nx.minimum_spanning_tree(nx.from_numpy_array(D))
    while len(covered) < n:
        pick = None
        for need in range(int(overlap), 0, -1):
            ok = [s for s in cands if set(s) - covered and any(len(set(s) & set(c)) >= need for c in chosen)]
            if ok:
                pick = min(ok, key=lambda s: (-len(set(s) - covered), diam[s], s))
                break
        if pick is None:  # nothing touches the covered drawings: bridge along the spanning tree
            a, b = min(
                ((a, b) if a in covered else (b, a) for a, b in mst.edges if (a in covered) != (b in covered)),
                key=lambda e: (D[e], e),
            )
            pick = tuple(sorted([a, b] + _nearest(D, b, set(range(n)) - {a}, max_size - 2)))
        chosen.append(pick)
        covered |= set(pick)
    return [
        s
        for i, s in enumerate(chosen)
        if not any(j != i and set(s) <= set(t) and (len(s) < len(t) or j < i) for j, t in enumerate(chosen))
    ]
