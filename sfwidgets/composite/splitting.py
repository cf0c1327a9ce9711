"""Splitting a drawing into parts by groups of curves (what `ProductFamily.from_drawings` uses).

`split_drawing` gives one Drawing per group; `curve_point_map` says, for every point of the
whole drawing, which (part, point) pairs own it (a curve in several groups is shared).
"""

from __future__ import annotations

import numpy as np

from ..checks import ArgumentTypeError, is_int
from ..geometry.drawing import Drawing

__all__ = ["split_drawing", "curve_point_map"]


def _check_groups(drawing: Drawing, curve_groups, cover: bool) -> list[list[int]]:
    groups = []
    n = len(drawing.curves)
    for g, group in enumerate(curve_groups):
        raw = list(group) if np.ndim(group) else [group]
        if not all(is_int(c) for c in raw):
            raise ArgumentTypeError(f"curve group {g} must name curves by integer index, got {group!r}")
        idx = [int(c) for c in raw]
        if not idx:
            raise ValueError(f"curve group {g} is empty")
        bad = [c for c in idx if not 0 <= c < n]
        if bad:
            raise ValueError(f"curve group {g} names curve(s) {bad}, but the drawing has {n} curves")
        if len(set(idx)) != len(idx):
            raise ValueError(f"curve group {g} names a curve twice: {idx}")
        groups.append(idx)
    if not groups:
        raise ValueError("need at least one curve group")
    missing = sorted(set(range(n)) - {c for g in groups for c in g})
    if cover and missing:
        raise ValueError(f"curves {missing} are in no group; every curve of the drawing must be in a part")
    return groups


def split_drawing(drawing: Drawing, curve_groups) -> list[Drawing]:
    """The parts of a drawing: one Drawing per group of curve indices (styles kept).

    A curve may be in several groups; its points are then shared by those parts. Curves in no
    group are left out (`curve_point_map`, for a product, needs every curve in a group).
    """
    if not isinstance(drawing, Drawing):
        raise TypeError(f"split_drawing needs a Drawing, got {type(drawing).__name__}")
    groups = _check_groups(drawing, curve_groups, cover=False)
    return [
        Drawing(
            [drawing.curves[c] for c in g], closed=[drawing.closed[c] for c in g], style=[drawing.style[c] for c in g]
        )
        for g in groups
    ]


def curve_point_map(drawing: Drawing, curve_groups) -> list[list[tuple[int, int]]]:
    """For every point of `drawing`, the (part, point) pairs of `split_drawing(drawing, curve_groups)` owning it."""
    groups = _check_groups(drawing, curve_groups, cover=True)
    off = drawing.offsets
    owners: list[list[tuple[int, int]]] = [[] for _ in range(drawing.n_points)]
    for p, g in enumerate(groups):
        start = 0
        for c in g:
            for j in range(drawing.counts[c]):
                owners[off[c] + j].append((p, start + j))
            start += drawing.counts[c]
    return owners
