"""The surrogate's metric on the weights: how far apart the drawings they blend are.

A linear blend P(w) = sum_i w_i P_i is linear in the weights, so for two weight vectors
||P(w) - P(w')||^2 = (w - w')^T G (w - w'), with G the Gram matrix of the examples' flattened
points, centred (any common offset cancels: w - w' sums to 0). Weights that give nearly the
same drawing are near in this metric, whatever their barycentric distance, and a legality rule
is a rule on drawings. `drawing_embedding` gives a matrix E with w @ E a point whose euclidean
distances are that metric, scaled so the root-mean-square distance between two examples is 1:
the regular simplex's unit edges, so the surrogate's length-scale grid keeps its meaning.

`mix` keeps a share of the regular simplex's own metric (edges of length 1): at 1 the
embedding is the regular simplex's distances exactly, at 0 the drawings' alone. A little of it
keeps E full rank when two examples are nearly the same drawing.
"""

from __future__ import annotations

import numpy as np

from .contacts import CONTACT_AMPLITUDES, ContactEmbedding, ContactFeatures
from .surrogate import Basis


def drawing_embedding(points: np.ndarray, mix: float = 0.0) -> np.ndarray:
    """(n, n) matrix E: (k, n) weights W -> W @ E, whose distances are those of the blended
    drawings of `points` ((n, N, 2) or (n, m) example coordinates), RMS example distance 1,
    mixed with a share `mix` in [0, 1] of the regular simplex's unit-edge metric."""
    flat = np.asarray(points, dtype=np.float64)
    flat = flat.reshape(len(flat), -1)
    n = len(flat)
    if n < 2:
        raise ValueError(f"a metric needs at least 2 example drawings, got {n}")
    if not 0.0 <= mix <= 1.0:
        raise ValueError(f"mix must be in [0, 1], got {mix}")
    centred = flat - flat.mean(axis=0)
    gram = centred @ centred.T
    # squared distance between examples i and j: G_ii + G_jj - 2 G_ij; normalise their mean to 1
    sq = np.diag(gram)[:, None] + np.diag(gram)[None, :] - 2.0 * gram
    mean_sq = sq[np.triu_indices(n, 1)].mean()
    if not np.isfinite(mean_sq) or mean_sq <= 0.0:
        raise ValueError("the example drawings are all the same: no metric between their blends")
    # the regular simplex with unit edges: (e_i - e_j)^T (I / 2) (e_i - e_j) = 1
    metric = (1.0 - mix) * gram / mean_sq + mix * 0.5 * np.eye(n)
    values, vectors = np.linalg.eigh(metric)
    return vectors * np.sqrt(np.maximum(values, 0.0))[None, :]


#: the drawings' metric as `Family(surrogate="drawings")` uses it: half the regular simplex's kept
#: (mix 0.5: at mix 0 a rule the drawings barely show is lost; benchmarks/README.md, fourth session)
DRAWINGS_MIX = 0.5
#: the surrogate's embeddings a family may ask for (`surrogate_bases`)
SURROGATES = ("simplex", "drawings", "auto", "contacts", "auto+contacts")


def surrogate_bases(kind: str, points: np.ndarray, counts=None, closed=None) -> list[Basis]:
    """The embeddings for `AuthoringState.bases` of a surrogate `kind` (one of SURROGATES):
    "simplex" the regular simplex's (None), "drawings" the drawings' metric with DRAWINGS_MIX,
    "auto" both, one chosen by leave-one-out on the first answers (`questions.BASIS_ANSWERS`);
    "contacts" the regular simplex with the blends' contact features (`contacts.ContactEmbedding`,
    one basis per amplitude of CONTACT_AMPLITUDES, chosen by leave-one-out), "auto+contacts" all of
    them and "auto"'s two. counts, closed: the curves (point counts, closed flags), for the contacts."""
    if kind not in SURROGATES:
        raise ValueError(f"unknown surrogate {kind!r}; choose one of {', '.join(map(repr, SURROGATES))}")
    bases: list[Basis] = []
    if kind in ("simplex", "auto", "auto+contacts"):
        bases.append(None)
    if kind in ("drawings", "auto", "auto+contacts"):
        bases.append(drawing_embedding(points, DRAWINGS_MIX))
    if kind in ("contacts", "auto+contacts"):
        if counts is None or closed is None:
            raise ValueError(f"surrogate {kind!r} needs the curves' point counts and closed flags")
        features = ContactFeatures(points, counts, closed)
        bases += [ContactEmbedding(features, a) for a in CONTACT_AMPLITUDES]
    return bases
