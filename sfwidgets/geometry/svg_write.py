"""Write drawings as SVG: one element per curve, viewBox fitted, styles kept.

Closed curves become ``<polygon>``, open ones ``<polyline>``; coordinates are written
with ``repr`` precision so that reading the file back gives the same points.
"""

from __future__ import annotations

from collections.abc import Sequence
from xml.sax.saxutils import quoteattr

import numpy as np
import resvg_py

from ..checks import check_float, check_int
from .drawing import DEFAULT_STYLE, Drawing, provide_svg_io

# The presentation attributes a curve style may set (js/svg_render.js STYLE_KEYS is the twin).
STYLE_ATTRS = (
    "stroke",
    "fill",
    "stroke-width",
    "opacity",
    "fill-opacity",
    "stroke-opacity",
    "stroke-linejoin",
    "stroke-linecap",
    "stroke-dasharray",
    "fill-rule",
)


def _fmt(v: float) -> str:
    r = repr(float(v))
    return r[:-2] if r.endswith(".0") else r


def _points_attr(curve: np.ndarray) -> str:
    return " ".join(f"{_fmt(x)},{_fmt(y)}" for x, y in curve)


def _style_attrs(style: dict) -> str:
    merged = {**DEFAULT_STYLE, **style}
    parts = []
    for key in STYLE_ATTRS:
        if key in merged and merged[key] is not None:
            parts.append(f"{key}={quoteattr(str(merged[key]))}")
    for key, value in style.items():
        if key not in STYLE_ATTRS and value is not None and key.replace("-", "").isalpha():
            parts.append(f"{key}={quoteattr(str(value))}")
    return " ".join(parts)


def curve_elements(drawing: Drawing, transform: str | None = None) -> str:
    """The drawing's curves as SVG elements (no ``<svg>`` wrapper)."""
    lines = []
    for i, (curve, closed, style) in enumerate(zip(drawing.curves, drawing.closed, drawing.style)):
        tag = "polygon" if closed else "polyline"
        lines.append(f'<{tag} data-curve="{i}" points="{_points_attr(curve)}" {_style_attrs(style)}/>')
    body = "\n".join(lines)
    if transform:
        body = f'<g transform="{transform}">\n{body}\n</g>'
    return body


def fitted_viewbox(drawings: Sequence[Drawing], margin: float = 0.05) -> tuple[float, float, float, float]:
    """(x, y, width, height) around all drawings with a relative margin (stroke room)."""
    pts = np.concatenate([d.points for d in drawings])
    lo, hi = pts.min(axis=0), pts.max(axis=0)
    size = np.maximum(hi - lo, 1e-9)
    pad = margin * float(size.max())
    return (float(lo[0] - pad), float(lo[1] - pad), float(size[0] + 2 * pad), float(size[1] + 2 * pad))


def drawing_to_svg(
    drawing: Drawing,
    width: float | None = None,
    height: float | None = None,
    viewbox: tuple[float, float, float, float] | None = None,
    title: str | None = None,
) -> str:
    """Standalone SVG text for one drawing.

    ``viewbox`` defaults to the drawing's bounds plus a margin; ``width``/``height``
    set the displayed size in px (one of them is enough, the other follows the aspect).
    """
    vx, vy, vw, vh = viewbox if viewbox is not None else fitted_viewbox([drawing])
    size = ""
    if width is not None and height is None:
        height = width * vh / vw
    elif height is not None and width is None:
        width = height * vw / vh
    if width is not None and height is not None:  # both or neither: one is derived from the other above
        size = f' width="{_fmt(round(width, 2))}" height="{_fmt(round(height, 2))}"'
    head = f'<svg xmlns="http://www.w3.org/2000/svg" viewBox="{_fmt(vx)} {_fmt(vy)} {_fmt(vw)} {_fmt(vh)}"{size}>'
    title_el = f"<title>{_escape(title)}</title>\n" if title else ""
    return f"{head}\n{title_el}{curve_elements(drawing)}\n</svg>\n"


def svg_open_tag(width: float, height: float) -> str:
    """The opening ``<svg>`` tag of a width x height px document whose viewBox is the same."""
    return (
        f'<svg xmlns="http://www.w3.org/2000/svg" viewBox="0 0 {_fmt(width)} {_fmt(height)}" '
        f'width="{_fmt(width)}" height="{_fmt(height)}">'
    )


def strip_svg(
    drawings: Sequence[Drawing],
    cell: float = 160.0,
    columns: int | None = None,
    labels: Sequence[str] | None = None,
    viewbox=None,
) -> str:
    """Several drawings side by side in one SVG (a gallery or a morph strip), shared scale."""
    width, height, elements = strip_elements(drawings, cell, columns, labels, viewbox)
    return "\n".join([svg_open_tag(width, height), *elements, "</svg>\n"])


def strip_elements(
    drawings: Sequence[Drawing],
    cell: float = 160.0,
    columns: int | None = None,
    labels: Sequence[str] | None = None,
    viewbox=None,
) -> tuple[float, float, list[str]]:
    """The width, height and elements (one ``<g>`` per drawing, its label) of `strip_svg`, for
    figures that draw more over the strip."""
    drawings = list(drawings)
    if not drawings:
        raise ValueError("strip_svg needs at least one drawing")
    cell = check_float("cell", cell, minimum=0.0, open_min=True)
    vx, vy, vw, vh = viewbox if viewbox is not None else fitted_viewbox(drawings)
    columns = len(drawings) if columns is None else check_int("columns", columns, minimum=1)
    rows = -(-len(drawings) // columns)
    scale = cell / max(vw, vh)
    label_h = 16.0 if labels else 0.0
    W, H = columns * cell, rows * (cell + label_h)
    parts = []
    for k, d in enumerate(drawings):
        r, c = divmod(k, columns)
        ox, oy = c * cell, r * (cell + label_h)
        tf = f"translate({_fmt(ox)},{_fmt(oy)}) scale({_fmt(scale)}) translate({_fmt(-vx)},{_fmt(-vy)})"
        parts.append(curve_elements(d, transform=tf))
        if labels:
            parts.append(
                f'<text x="{_fmt(ox + cell / 2)}" y="{_fmt(oy + cell + 12)}" text-anchor="middle" '
                f'font-size="12" font-family="sans-serif">{_escape(str(labels[k]))}</text>'
            )
    return W, H, parts


def _escape(text: str) -> str:
    return text.replace("&", "&amp;").replace("<", "&lt;").replace(">", "&gt;")


def animated_svg(
    drawings: Sequence[Drawing],
    duration: float = 2.0,
    loop: bool = True,
    width: float | None = 320,
    bounce: bool = False,
) -> str:
    """One SVG that plays the drawings in order (a morph): SMIL ``<animate>`` of every curve's
    ``points``, so it plays in any browser and on GitHub without script.

    All drawings must share one topology; the first one's styles are used. ``bounce`` plays
    forward then back.
    """
    drawings = list(drawings)
    if len(drawings) < 2:
        raise ValueError("animated_svg needs at least two drawings")
    first = drawings[0]
    for i, d in enumerate(drawings[1:], start=1):
        if not first.same_topology(d):
            raise ValueError(f"drawing {i} has point counts {d.counts}, drawing 0 has {first.counts}")
    duration = check_float("duration", duration, minimum=0.0, open_min=True)
    frames = drawings + drawings[-2:0:-1] if bounce else drawings
    vx, vy, vw, vh = fitted_viewbox(drawings)
    size = f' width="{_fmt(round(width, 2))}" height="{_fmt(round(width * vh / vw, 2))}"' if width else ""
    repeat = "indefinite" if loop else "1"
    parts = [f'<svg xmlns="http://www.w3.org/2000/svg" viewBox="{_fmt(vx)} {_fmt(vy)} {_fmt(vw)} {_fmt(vh)}"{size}>']
    for c, (closed, style) in enumerate(zip(first.closed, first.style)):
        tag = "polygon" if closed else "polyline"
        values = ";".join(_points_attr(f.curves[c]) for f in frames)
        parts.append(
            f'<{tag} data-curve="{c}" points="{_points_attr(first.curves[c])}" {_style_attrs(style)}>'
            f'<animate attributeName="points" dur="{_fmt(duration)}s" repeatCount="{repeat}" '
            f'fill="freeze" values="{values}"/></{tag}>'
        )
    parts.append("</svg>\n")
    return "\n".join(parts)


def svg_to_png(svg: str) -> bytes:
    """SVG text rasterised at its own size (transparent background), as PNG bytes.

    Notebooks store this beside the SVG: JupyterLab shows stored SVG only in a notebook it
    trusts (SVG may hold scripts), but shows PNG in any notebook.
    """
    return bytes(resvg_py.svg_to_bytes(svg_string=svg))


provide_svg_io(write=drawing_to_svg, png=svg_to_png)
