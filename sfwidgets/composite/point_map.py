"""How a product's whole drawing is made of its parts' points: the point map, checked, and the
default one (the parts' points one after another). Read by ``product.ProductFamily``.
"""

from __future__ import annotations

import numpy as np

from ..geometry.drawing import Drawing

__all__ = ["check_point_map", "whole_drawing"]


def whole_drawing(parts, point_map=None, template: Drawing | None = None):
    """(template, owners, whole_of) of a product of ``parts``: the whole drawing's topology and
    styles, the (part, part point) owners of each whole point, and for each part an array of the
    whole point each of its points belongs to.

    Without a point map the whole drawing is the parts' points concatenated, and without a
    template the parts' first drawings' curves one after another.
    """
    counts = [int(f.template.n_points) for f in parts]
    if point_map is None:
        if template is None:
            template = Drawing(
                [c for f in parts for c in f.template.curves],
                closed=[c for f in parts for c in f.template.closed],
                style=[s for f in parts for s in f.template.style],
            )
        point_map = [[(p, j)] for p in range(len(parts)) for j in range(counts[p])]
    elif template is None:
        raise ValueError("a point_map needs the whole drawing's template (its curves, closed flags and styles)")
    if not isinstance(template, Drawing):
        raise TypeError(f"template must be a Drawing, got {type(template).__name__}")
    owners = check_point_map(point_map, counts, template.n_points)
    whole_of = [np.full(c, -1, dtype=np.int64) for c in counts]
    for p_whole, owned in enumerate(owners):
        for part, j in owned:
            whole_of[part][j] = p_whole
    return template, owners, whole_of


def check_point_map(point_map, counts, n_whole) -> list[list[tuple[int, int]]]:
    """The owners of every whole-drawing point, as lists of (part, part point) pairs; a ValueError
    naming the entry when a pair is out of range, used twice, or a part point is left unused."""
    entries = list(point_map)
    if len(entries) != n_whole:
        raise ValueError(f"point_map has {len(entries)} entries but the whole drawing has {n_whole} points")
    used: dict[tuple[int, int], int] = {}
    out = []
    for i, e in enumerate(entries):
        a = np.asarray(e)
        if a.shape == (2,):
            a = a[None]
        if a.ndim != 2 or a.shape[1] != 2 or len(a) == 0 or not np.issubdtype(a.dtype, np.integer):
            raise ValueError(f"point_map entry {i} must be a (part, point) pair of ints or a list of them, got {e!r}")
        owners = []
        for part, j in a.tolist():
            if not 0 <= part < len(counts):
                raise ValueError(f"point_map entry {i} names part {part}; there are {len(counts)} parts")
            if not 0 <= j < counts[part]:
                raise ValueError(f"point_map entry {i} names point {j} of part {part}, which has {counts[part]} points")
            if (part, j) in used:
                raise ValueError(
                    f"point {j} of part {part} is used by whole points {used[(part, j)]} and {i}; "
                    "each part point belongs to one whole point"
                )
            used[(part, j)] = i
            owners.append((int(part), int(j)))
        if len({p for p, _ in owners}) != len(owners):
            raise ValueError(f"point_map entry {i} names one part twice: {owners}")
        out.append(owners)
    for part, c in enumerate(counts):
        unused = [j for j in range(c) if (part, j) not in used]
        if unused:
            raise ValueError(f"points {unused[:10]} of part {part} are used by no whole-drawing point")
    return out
