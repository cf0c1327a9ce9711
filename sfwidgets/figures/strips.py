"""Fig. 6 strips and rows of figures: drawings side by side with legality frames, handles and
arrows (`strip`), and several figures in one row (`side_by_side`)."""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

from ..geometry.drawing import Drawing
from ..geometry.svg_write import fitted_viewbox, strip_elements, svg_open_tag
from .marks import COLORS
from .svg import Canvas, SVGFigure, container, num, rounded


def strip(
    drawings: Sequence[Drawing],
    labels: Sequence[str] | None = None,
    columns: int | None = None,
    cell: float = 150,
    legal: Sequence[bool | None] | None = None,
    handles=None,
    arrows=None,
    title: str = "",
) -> SVGFigure:
    """Drawings side by side at one shared scale (`strip_svg`), points rounded.

    legal: per drawing True / False / None: a green or red frame (None: no frame).
    handles: per drawing None or (x, y) in drawing coordinates: an orange dot (a tug's handle).
    arrows: per drawing None or ((x0, y0), (x1, y1)): an arrow (a drag).
    """
    drawings = [rounded(d) for d in drawings]
    if not drawings:
        raise ValueError("strip needs at least one drawing")
    n = len(drawings)
    for name, seq in (("labels", labels), ("legal", legal), ("handles", handles), ("arrows", arrows)):
        if seq is not None and len(seq) != n:
            raise ValueError(f"strip: {name} has {len(seq)} entries for {n} drawings")
    extra = [p for p in (handles or []) if p is not None]
    extra += [q for a in (arrows or []) if a is not None for q in a]
    bounds_src = drawings + ([Drawing([np.asarray(extra, dtype=np.float64)])] if extra else [])
    vb = fitted_viewbox(bounds_src, margin=0.06)
    strip_w, strip_h, strip_parts = strip_elements(drawings, cell=cell, columns=columns, labels=labels, viewbox=vb)
    columns = columns or n
    rows = -(-n // columns)
    label_h = 16.0 if labels else 0.0
    vx, vy, vw, vh = vb
    scale = cell / max(vw, vh)

    def to_px(k, xy):
        r, c = divmod(k, columns)
        return (c * cell + (xy[0] - vx) * scale, r * (cell + label_h) + (xy[1] - vy) * scale)

    canvas = Canvas(columns * cell, rows * (cell + label_h))
    for k in range(n):
        r, c = divmod(k, columns)
        if legal is not None and legal[k] is not None:
            canvas.rect(
                c * cell + 1.5,
                r * (cell + label_h) + 1.5,
                cell - 3,
                cell - 3,
                fill="none",
                rx=4,
                stroke=COLORS["legal"] if legal[k] else COLORS["illegal"],
                stroke_width=2,
                cls="frame legal" if legal[k] else "frame illegal",
            )
        if arrows is not None and arrows[k] is not None:
            a, b = (np.array(to_px(k, p)) for p in arrows[k])
            canvas.arrow(a, b, "#000000", width=1.6, head=9, cls="drag")
        if handles is not None and handles[k] is not None:
            canvas.circles(
                [to_px(k, handles[k])], 4.5, fill=COLORS["path"], stroke="#000000", stroke_width=0.8, cls="handle"
            )
    return SVGFigure.compose(
        svg_open_tag(strip_w, strip_h), strip_parts + canvas.parts, columns * cell, rows * (cell + label_h), title
    )


def side_by_side(
    figures: Sequence[SVGFigure], gap: float = 12, labels: Sequence[str] | None = None, title: str = ""
) -> SVGFigure:
    """Several figures in one row (nested ``<svg>`` elements), optionally captioned below."""
    figures = list(figures)
    if not figures:
        raise ValueError("side_by_side needs at least one figure")
    for i, f in enumerate(figures):
        if not isinstance(f, SVGFigure):
            raise TypeError(f"side_by_side: item {i} is a {type(f).__name__}, not an SVGFigure")
    if labels is not None and len(labels) != len(figures):
        raise ValueError(f"side_by_side: {len(labels)} labels for {len(figures)} figures")
    label_h = 20.0 if labels else 0.0
    width = sum(f.width for f in figures) + gap * (len(figures) - 1)
    height = max(f.height for f in figures) + label_h
    canvas = Canvas(width, height)
    x = 0.0
    for i, f in enumerate(figures):
        canvas.add(
            container(
                "svg",
                f.inner_elements(),
                x=num(x),
                y="0",
                width=num(f.width),
                height=num(f.height),
                viewBox=f"0 0 {num(f.width)} {num(f.height)}",
            )
        )
        if labels:
            canvas.text(x + f.width / 2, height - 5, labels[i], size=12, fill=COLORS["text"])
        x += f.width + gap
    return canvas.svg(title)
