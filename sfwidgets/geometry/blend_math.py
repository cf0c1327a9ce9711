"""The array arithmetic the rendering maps share: angle wrapping, chunk sizes, blending a few
examples' parameters in a fixed order, and cumulative sums restarting at each curve.

Kept apart from :mod:`sfwidgets.geometry.rendering` so each module does one job; the order of
:func:`blend_params` is the order ``js/intrinsic_map.js`` sums in.
"""

from __future__ import annotations

import numpy as np

__all__ = ["CHUNK_BYTES", "TWO_PI", "blend_params", "rows_per_chunk", "segment_cumsum", "wrap_angle"]

TWO_PI = 2.0 * np.pi


def wrap_angle(a):
    """Angles wrapped into (-pi, pi]."""
    return np.pi - np.mod(np.pi - a, TWO_PI)


#: about this many bytes of temporaries per chunk of rows a map renders at once
CHUNK_BYTES = 32 * 2**20


def rows_per_chunk(values_per_row: int) -> int:
    """Rows of ``values_per_row`` float64 values (times the ~8 temporaries of a render) in CHUNK_BYTES."""
    return max(1, CHUNK_BYTES // (64 * max(1, values_per_row)))


def blend_params(w: np.ndarray, P: np.ndarray) -> np.ndarray:
    """w @ P summed over the few examples in index order, 0 + w_0 P_0 + w_1 P_1 + ...

    The order js/intrinsic_map.js sums in; also faster than a BLAS product with an inner
    dimension of 2-6 (and no thread pool to contend for).
    """
    out = np.zeros((len(w), P.shape[1]))
    for b in range(P.shape[0]):
        out += w[:, b : b + 1] * P[b]
    return out


def segment_cumsum(v: np.ndarray, starts: np.ndarray, seg_of: np.ndarray) -> np.ndarray:
    """Cumulative sums along axis 1 restarting at every index in ``starts``; overwrites ``v``.

    ``starts`` are the sorted first indices of contiguous, non-empty segments (starts[0] == 0) and
    ``seg_of`` the segment of every index. Each segment's total is subtracted at the next start,
    so the running sum stays near zero and its rounding does not grow with the whole length.
    """
    if len(starts) == 1:
        return np.cumsum(v, axis=1, out=v)
    first = v[:, starts]
    totals = np.add.reduceat(v, starts, axis=1)
    v[:, starts[1:]] -= totals[:, :-1]
    np.cumsum(v, axis=1, out=v)
    v -= np.take(v[:, starts] - first, seg_of, axis=1)  # rounding carried over between segments
    return v
