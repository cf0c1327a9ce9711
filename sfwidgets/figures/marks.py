"""What the figures share: the colours, the legend, paths and marks drawn on top, the inputs.

The colours are those of the ComplexView widget (paper Fig. 4: tetrahedra blue, triangles
green, edges red); a legend is laid out in rows that fit the figure's width.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence

import numpy as np

from ..complex import SimplicialComplex
from .svg import Canvas

# Same colours as the ComplexView widget (paper Fig. 4: tetrahedra blue, triangles green, edges red).
COLORS = {
    "tetrahedra": "#1f5fd6",
    "triangles": "#2ca02c",
    "edges": "#d62728",
    "points": "#7b3fa0",
    "legal": "#2ca02c",
    "illegal": "#d62728",
    "unknown": "#b8b8b8",
    "region": "#bfe3bf",
    "outline": "#8a8a8a",
    "mesh": "#9a9a9a",
    "path": "#ff8c00",
    "text": "#333333",
}


def as_complex(source, what: str) -> tuple[SimplicialComplex | None, object]:
    """(complex or None, family or None) from a Family or a SimplicialComplex."""
    if isinstance(source, SimplicialComplex):
        return source, None
    if hasattr(source, "complex") and hasattr(source, "render_drawings"):
        return source.complex, source
    raise TypeError(f"{what} needs a Family or a SimplicialComplex, got {type(source).__name__}")


LEGEND_ROW = 16.0


def legend_rows(items, width: float, size: float = 11, x0: float = 10) -> list[list[tuple[float, tuple]]]:
    """Legend entries placed in rows that fit `width`: [[(x, entry), ...], ...]."""
    rows, row, x = [], [], x0
    for item in items:
        w = 18 + 0.56 * size * len(item[2]) + 14
        if row and x + w - 14 > width - 4:
            rows.append(row)
            row, x = [], x0
        row.append((x, item))
        x += w
    if row:
        rows.append(row)
    return rows


def legend_height(items, width: float, size: float = 11) -> float:
    """The height the legend of these entries takes in a figure of this width (0 without entries)."""
    return 10.0 + LEGEND_ROW * len(legend_rows(items, width, size)) if items else 0.0


def draw_legend(canvas: Canvas, top: float, items: Sequence[tuple[str, str, str]], size: float = 11) -> None:
    """Legend entries (kind, colour, label) in rows from y = top; kind: fill | line | dash | dot | ring."""
    for r, row in enumerate(legend_rows(items, canvas.width, size)):
        y = top + LEGEND_ROW * (r + 1)
        for x, item in row:
            _legend_entry(canvas, x, y, item, size)


def _legend_entry(canvas: Canvas, x: float, y: float, item, size: float) -> None:
    kind, color, label = item
    if kind == "fill":
        canvas.rect(x, y - 8, 14, 10, fill=color, stroke="#555", stroke_width=0.5)
    elif kind == "line":
        canvas.line((x, y - 3), (x + 14, y - 3), stroke=color, stroke_width=2.5)
    elif kind == "dash":
        canvas.line((x, y - 3), (x + 14, y - 3), stroke=color, stroke_width=1.2, stroke_dasharray="3 2")
    elif kind == "ring":
        canvas.circles([(x + 7, y - 3)], 3.2, fill="white", stroke=color, stroke_width=1.2)
    else:
        canvas.circles([(x + 7, y - 3)], 3.2, fill=color)
    canvas.text(x + 18, y, label, size=size, anchor="start", fill=COLORS["text"], cls="legend")


def marks_and_paths(canvas: Canvas, to_px: Callable, paths, marks) -> None:
    """paths: weight arrays (k, n_d), or (weights, colour) / (weights, colour, dasharray);
    marks: weights (n_d,) or (weights, label)."""
    for item in paths:
        if isinstance(item, tuple):
            P, color, dash = (tuple(item) + (None,))[:3]
        else:
            P, color, dash = item, COLORS["path"], None
        P = np.asarray(P, dtype=np.float64)
        canvas.polyline(
            to_px(P), stroke=color, stroke_width=2.2, stroke_linejoin="round", stroke_dasharray=dash, cls="path"
        )
    for m in marks:
        w, label = (m, None) if not isinstance(m, tuple) else m
        xy = to_px(np.asarray(w, dtype=np.float64)[None])[0]
        canvas.circles([xy], 4.5, fill=COLORS["path"], stroke="#000", stroke_width=0.8, cls="mark")
        if label is not None:
            canvas.text(xy[0] + 7, xy[1] - 6, label, size=11, anchor="start", fill="#000")
