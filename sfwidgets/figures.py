"""Static SVG figures of the paper (Kovar & Gleicher, UIST 2001), for notebooks and documents.

Pure functions over a `Family` or a `SimplicialComplex`: numpy, shapely and the package's
SVG writer, no plotting library and no widget. Each returns an `SVGFigure`, which Jupyter
shows through ``_repr_svg_``, so a figure is stored in a notebook as a static output that
reads on GitHub and in nbconvert HTML without a kernel. Every coordinate is rounded (to
``DECIMALS`` places) and every choice is fixed, so the same input gives the same bytes.

- `simplex_figure`: the interpolation triangle of 3 drawings with the legal complex filled,
  the sample points and in-between drawings placed at their weights with arrows (Fig. 1).
- `subdivision_figure`: the hierarchical subdivision, level by level (Fig. 2).
- `diffusion_figure`: iterations of the Eq. 1 uncertainty values on one level (Fig. 3).
- `complex_figure`: a complex of 3 or 4 drawings in a fixed view, painter's order, tetrahedra
  blue, triangles green, edges red (Fig. 4).
- `strip`: drawings side by side with optional legality frames, handles and arrows (Fig. 6).
- `side_by_side`: several figures in one row (two views of a complex, a strip beside a view).
"""

from __future__ import annotations

import itertools
import re
from typing import Callable, Sequence

import numpy as np
import shapely
from shapely.geometry import Polygon

from .checks import check_int, check_weights, is_int
from .complex import TET_FACES, TET_OPPOSITE, SimplicialComplex, boundary_face_mask
from .geometry.drawing import Drawing
from .geometry.subdivision import subdivision_level
from .geometry.svg_write import curve_elements, fitted_viewbox, strip_svg

__all__ = ["SVGFigure", "simplex_figure", "subdivision_figure", "diffusion_figure", "complex_figure", "strip",
           "side_by_side", "rounded", "COLORS"]

DECIMALS = 2
MAX_RINGS = 1000  # simplex_figure draws the unasked points of a level only up to this many
# Same colours as the ComplexView widget (paper Fig. 4: tetrahedra blue, triangles green, edges red).
COLORS = {
    "tetrahedra": "#1f5fd6", "triangles": "#2ca02c", "edges": "#d62728", "points": "#7b3fa0",
    "legal": "#2ca02c", "illegal": "#d62728", "unknown": "#b8b8b8", "region": "#bfe3bf",
    "outline": "#8a8a8a", "mesh": "#9a9a9a", "path": "#ff8c00", "text": "#333333",
}
FONT = 'font-family="sans-serif"'


class SVGFigure:
    """SVG text with a notebook representation (``_repr_svg_``) and a stable ``repr``."""

    def __init__(self, svg: str, width: float, height: float, title: str = "", info: dict | None = None):
        self.svg = svg
        self.info = dict(info or {})  # what the figure counted (faces drawn, points, ...)
        self.width = width
        self.height = height
        self.title = title

    def _repr_svg_(self) -> str:
        return self.svg

    def __repr__(self) -> str:
        name = f" {self.title!r}" if self.title else ""
        return f"SVGFigure{name} ({_num(self.width)} x {_num(self.height)} px)"

    def save(self, path) -> None:
        """Write the SVG to a file."""
        from pathlib import Path

        Path(path).write_text(self.svg, encoding="utf-8")


# ---------------------------------------------------------------------- SVG text helpers
def _num(v: float) -> str:
    s = f"{round(float(v), DECIMALS) + 0.0:.{DECIMALS}f}".rstrip("0").rstrip(".")
    return "0" if s in ("-0", "") else s


def _coords(P: np.ndarray) -> np.ndarray:
    """(k, 2) points -> (k,) strings "x,y" with DECIMALS places, trailing zeros dropped."""
    P = np.round(np.asarray(P, dtype=np.float64), DECIMALS) + 0.0
    s = np.char.mod(f"%.{DECIMALS}f", P)
    s = np.char.rstrip(np.char.rstrip(s, "0"), ".")
    s = np.where(s == "-0", "0", s)
    return np.char.add(np.char.add(s[:, 0], ","), s[:, 1])


def _pts(P: np.ndarray) -> str:
    return " ".join(_coords(P).tolist())


def _path_d(rings: Sequence[np.ndarray]) -> str:
    return " ".join("M" + " L".join(_coords(r).tolist()) + " Z" for r in rings)


def _esc(text) -> str:
    return str(text).replace("&", "&amp;").replace("<", "&lt;").replace(">", "&gt;").replace('"', "&quot;")


class _Canvas:
    """Collects SVG elements, then wraps them in one ``<svg>``."""

    def __init__(self, width: float, height: float):
        self.width, self.height = float(width), float(height)
        self.parts: list[str] = []

    def add(self, element: str) -> None:
        self.parts.append(element)

    def polygon(self, P, **attrs) -> None:
        self.add(f'<polygon points="{_pts(P)}"{_attrs(attrs)}/>')

    def polyline(self, P, **attrs) -> None:
        self.add(f'<polyline points="{_pts(P)}" fill="none"{_attrs(attrs)}/>')

    def line(self, a, b, **attrs) -> None:
        self.add(f'<line x1="{_num(a[0])}" y1="{_num(a[1])}" x2="{_num(b[0])}" y2="{_num(b[1])}"{_attrs(attrs)}/>')

    def circles(self, P, r: float, **attrs) -> None:
        for x, y in np.round(np.asarray(P, dtype=np.float64).reshape(-1, 2), DECIMALS):
            self.add(f'<circle cx="{_num(x)}" cy="{_num(y)}" r="{_num(r)}"{_attrs(attrs)}/>')

    def rect(self, x, y, w, h, **attrs) -> None:
        self.add(f'<rect x="{_num(x)}" y="{_num(y)}" width="{_num(w)}" height="{_num(h)}"{_attrs(attrs)}/>')

    def text(self, x, y, text, size: float = 12, anchor: str = "middle", **attrs) -> None:
        self.add(f'<text x="{_num(x)}" y="{_num(y)}" font-size="{_num(size)}" text-anchor="{anchor}" {FONT}'
                 f'{_attrs(attrs)}>{_esc(text)}</text>')

    def arrow(self, a, b, color: str, width: float = 1.2, head: float = 7.0, cls: str = "arrow") -> None:
        """A line from a to b with a filled arrowhead at b (no <marker>: ids clash between figures)."""
        a, b = np.asarray(a, float), np.asarray(b, float)
        v = b - a
        n = float(np.hypot(*v))
        if n < 1e-9:
            return
        u = v / n
        base = b - u * min(head, 0.6 * n)
        perp = np.array([-u[1], u[0]]) * head * 0.38
        self.line(a, base, stroke=color, stroke_width=width, cls=cls)
        self.polygon(np.stack([b, base + perp, base - perp]), fill=color, cls=cls + "-head")

    def svg(self, title: str = "") -> SVGFigure:
        head = (f'<svg xmlns="http://www.w3.org/2000/svg" viewBox="0 0 {_num(self.width)} {_num(self.height)}" '
                f'width="{_num(self.width)}" height="{_num(self.height)}">')
        title_el = [f"<title>{_esc(title)}</title>"] if title else []
        text = "\n".join([head, *title_el, *self.parts, "</svg>"]) + "\n"
        return SVGFigure(text, self.width, self.height, title)


def _attrs(attrs: dict) -> str:
    out = []
    for key, value in attrs.items():
        if value is None:
            continue
        name = "class" if key == "cls" else key.replace("_", "-")
        out.append(f' {name}="{_num(value) if isinstance(value, (float, np.floating)) else _esc(value)}"')
    return "".join(out)


def rounded(drawing: Drawing, decimals: int = DECIMALS) -> Drawing:
    """The drawing with its points rounded, so its SVG text is the same on every machine."""
    return drawing.with_points(np.round(drawing.points, decimals) + 0.0)


def _drawing_in_box(drawing: Drawing, x: float, y: float, w: float, h: float, viewbox=None) -> str:
    """The drawing's curves scaled (aspect kept) and centred into the box (x, y, w, h)."""
    d = rounded(drawing)
    vx, vy, vw, vh = viewbox if viewbox is not None else fitted_viewbox([d])
    s = min(w / vw, h / vh)
    ox, oy = x + (w - s * vw) / 2, y + (h - s * vh) / 2
    tf = f"translate({_num(ox)},{_num(oy)}) scale({s:.6g}) translate({_num(-vx)},{_num(-vy)})"
    return curve_elements(d, transform=tf)


# ---------------------------------------------------------------------- geometry of the views
# Corners of the interpolation triangle in figure units (circumradius 1, y down): drawing 1 on
# top, 2 bottom left, 3 bottom right.
_TRIANGLE = np.array([[0.0, -1.0], [-np.sqrt(3) / 2, 0.5], [np.sqrt(3) / 2, 0.5]])
# A regular tetrahedron with circumradius 1 standing on a face (z up): drawing 1 on top.
_TETRA = np.vstack([[0.0, 0.0, 1.0], np.column_stack([
    np.sqrt(8 / 9) * np.cos(np.radians([-90.0, 30.0, 150.0])),
    np.sqrt(8 / 9) * np.sin(np.radians([-90.0, 30.0, 150.0])), np.full(3, -1.0 / 3)])])


#: the (azimuth, elevation) in degrees complex_figure draws a tetrahedron from by default
DEFAULT_VIEW = (24.0, 16.0)


def corner_positions(n_d: int) -> np.ndarray:
    """(n_d, 3) where the figures put the corner of drawing i, for 3 or 4 drawings, scaled to
    edge length 1: x right, y up; the triangle lies in z = 0 with drawing 1 on top, the
    tetrahedron stands on a face (z up) with drawing 1 on top. The 3-D view uses the same
    positions, so the interactive and the static figures show one orientation."""
    if n_d == 3:
        U = np.column_stack([_TRIANGLE[:, 0], -_TRIANGLE[:, 1], np.zeros(3)])  # figures' y points down
    elif n_d == 4:
        U = _TETRA
    else:
        raise ValueError(f"corner_positions is for 3 or 4 drawings, got {n_d}")
    return U / np.linalg.norm(U[0] - U[1])


def view_direction(view=DEFAULT_VIEW) -> np.ndarray:
    """The unit vector from the centre toward the viewer for a view (azimuth, elevation) in degrees."""
    return _view_basis(view)[2]


def _view_basis(view) -> np.ndarray:
    """(3, 3) rows: screen right, screen up and the direction toward the viewer, for a view
    (azimuth, elevation) in degrees (orthographic; world z is up)."""
    try:
        az, el = (float(v) for v in view)
    except (TypeError, ValueError):
        raise ValueError(f"view must be (azimuth, elevation) in degrees, got {view!r}") from None
    a, e = np.radians(az), np.radians(el)
    right = np.array([-np.sin(a), np.cos(a), 0.0])
    toward = np.array([np.cos(e) * np.cos(a), np.cos(e) * np.sin(a), np.sin(e)])
    up = np.cross(toward, right)
    return np.stack([right, up, toward])


def _project3(X: np.ndarray, basis: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """3-D points -> ((k, 2) screen x/y with y down, (k,) depth: larger is nearer)."""
    S = X @ basis.T
    return np.column_stack([S[:, 0], -S[:, 1]]), S[:, 2]


class _Frame:
    """Maps unit figure coordinates to pixels: centre (cx, cy), scale r."""

    def __init__(self, cx: float, cy: float, r: float):
        self.c = np.array([cx, cy])
        self.r = r

    def __call__(self, U) -> np.ndarray:
        return self.c + self.r * np.asarray(U, dtype=np.float64)

    @classmethod
    def fit(cls, U, x: float, y: float, w: float, h: float) -> "_Frame":
        """The frame that fits unit points U (k, 2) centred into the box (x, y, w, h)."""
        U = np.asarray(U, dtype=np.float64)
        lo, hi = U.min(axis=0), U.max(axis=0)
        r = min(w / max(hi[0] - lo[0], 1e-9), h / max(hi[1] - lo[1], 1e-9))
        mid = (lo + hi) / 2
        return cls(x + w / 2 - r * mid[0], y + h / 2 - r * mid[1], r)


def _weights_xy(W, n_d: int, basis=None) -> tuple[np.ndarray, np.ndarray]:
    """Weights (k, n_d) -> unit figure coordinates (k, 2) and depth (k,) (0 for the triangle)."""
    W = np.atleast_2d(np.asarray(W, dtype=np.float64))
    if W.shape[1] != n_d:
        raise ValueError(f"weights must have {n_d} columns (one per drawing), got shape {W.shape}")
    if n_d == 3:
        return W @ _TRIANGLE, np.zeros(len(W))
    if n_d == 4:
        return _project3(W @ _TETRA, basis)
    raise ValueError(f"figures show 3 or 4 drawings (a triangle or a tetrahedron), got {n_d}")


# ---------------------------------------------------------------------- inputs
def _as_complex(source, what: str) -> tuple[SimplicialComplex | None, object]:
    """(complex or None, family or None) from a Family or a SimplicialComplex."""
    if isinstance(source, SimplicialComplex):
        return source, None
    if hasattr(source, "complex") and hasattr(source, "render_drawings"):
        return source.complex, source
    raise TypeError(f"{what} needs a Family or a SimplicialComplex, got {type(source).__name__}")


LEGEND_ROW = 16.0


def _legend_rows(items, width: float, size: float = 11, x0: float = 10) -> list[list[tuple[float, tuple]]]:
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


def _legend_height(items, width: float, size: float = 11) -> float:
    return 10.0 + LEGEND_ROW * len(_legend_rows(items, width, size)) if items else 0.0


def _legend(canvas: _Canvas, top: float, items: Sequence[tuple[str, str, str]], size: float = 11) -> None:
    """Legend entries (kind, colour, label) in rows from y = top; kind: fill | line | dash | dot | ring."""
    for r, row in enumerate(_legend_rows(items, canvas.width, size)):
        y = top + LEGEND_ROW * (r + 1)
        for x, item in row:
            _legend_entry(canvas, x, y, item, size)


def _legend_entry(canvas: _Canvas, x: float, y: float, item, size: float) -> None:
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


def _marks_and_paths(canvas: _Canvas, to_px: Callable, paths, marks) -> None:
    """paths: weight arrays (k, n_d), or (weights, colour) / (weights, colour, dasharray);
    marks: weights (n_d,) or (weights, label)."""
    for item in paths:
        if isinstance(item, tuple):
            P, color, dash = (tuple(item) + (None,))[:3]
        else:
            P, color, dash = item, COLORS["path"], None
        P = np.asarray(P, dtype=np.float64)
        canvas.polyline(to_px(P), stroke=color, stroke_width=2.2, stroke_linejoin="round", stroke_dasharray=dash,
                        cls="path")
    for m in marks:
        w, label = (m, None) if not isinstance(m, tuple) else m
        xy = to_px(np.asarray(w, dtype=np.float64)[None])[0]
        canvas.circles([xy], 4.5, fill=COLORS["path"], stroke="#000", stroke_width=0.8, cls="mark")
        if label is not None:
            canvas.text(xy[0] + 7, xy[1] - 6, label, size=11, anchor="start", fill="#000")


# ---------------------------------------------------------------------- Fig. 1
def simplex_figure(source, level: int | None = None, samples: bool = True, inbetweens=(),
                   oracle: Callable[[Drawing], bool] | None = None, examples: bool = True, mesh: bool = False,
                   paths=(), marks=(), size: float = 620, thumb: float = 96, labels: Sequence[str] | None = None,
                   legend: bool = True, title: str = "") -> SVGFigure:
    """The interpolation triangle of 3 drawings: legal region, sample points, in-betweens (Fig. 1).

    source: a Family of 3 drawings (the complex of its last build is filled; without a build
    only the sample points show) or a SimplicialComplex (no drawings then).
    level: whose sample points to show (default: what the 3-D view shows for "adaptive", its
    coarser grid of candidates and every answer; otherwise the deepest level with an answer;
    when that is more than MAX_RINGS points, only the answered ones); answered points are dots
    (legal green, illegal red), points not asked small grey rings.
    inbetweens: weights of drawings to show around the triangle, each with an arrow to its
    point; its frame is green if legal, red if not (by `oracle`, default: inside the complex).
    examples: show the example drawings at the corners. mesh: draw the complex's edges too.
    paths / marks: weight polylines (k, 3) (or (weights, colour[, dasharray])) and points (3,)
    (or (weights, label)) drawn on top.
    """
    cx, fam = _as_complex(source, "simplex_figure")
    n_d = cx.n_d if cx is not None else fam.n_d
    if n_d != 3:
        raise ValueError(f"simplex_figure shows the triangle of 3 drawings, this family has {n_d}; "
                         "use complex_figure for 4 drawings")
    W_in = check_weights("inbetweens", np.atleast_2d(np.asarray(inbetweens, dtype=np.float64)), 3, rows=True) \
        if len(inbetweens) else np.zeros((0, 3))
    if (len(W_in) or examples) and fam is None:
        W_in, examples = np.zeros((0, 3)), False  # a bare complex has no drawings to show
    show_thumbs = bool(len(W_in)) or examples
    sample_data = None
    if samples and fam is not None:
        chosen = level is not None
        if chosen:
            ids, W_s, status = fam.sample_points(int(level))
        elif fam.strategy == "adaptive":
            ids, W_s, status = fam.sample_points()
            level = fam.view_level
        else:
            level = _deepest_answered_level(fam)
            ids, W_s, status = fam.sample_points(level)
        if not chosen and len(ids) > MAX_RINGS:  # too many rings: the answered points only
            keep = status != 0
            ids, W_s, status = ids[keep], W_s[keep], status[keep]
        sample_data = ids, W_s, status
    entries = []
    if legend:
        entries = [("fill", COLORS["region"], "legal complex"), ("dash", COLORS["outline"], "interpolation space")]
        if sample_data is not None:
            st = sample_data[2]
            entries += [("dot", COLORS["legal"], "legal"), ("dot", COLORS["illegal"], "illegal")]
            if (st == 0).any():
                entries.append(("ring", COLORS["unknown"], "not asked"))
        if cx is not None and (cx.sizes == 2).any():
            entries.append(("line", COLORS["edges"], "edges"))
    legend_h = _legend_height(entries, size)
    height = size + legend_h
    ring = 1.0 + (thumb * 0.78) / (size * 0.22) if show_thumbs else 1.0
    r = (size / 2 - (thumb * 0.62 if show_thumbs else 24)) / ring
    if show_thumbs:
        frame = _Frame(size / 2, size / 2 + 0.08 * r, r)
    else:
        frame = _Frame.fit(_TRIANGLE, 24, 24, size - 48, size - 48)
        r = frame.r
    to_px = lambda W: frame(_weights_xy(W, 3)[0])  # noqa: E731
    canvas = _Canvas(size, height)
    corners = frame(_TRIANGLE)

    # the legal region
    if cx is not None and len(cx):
        k = cx.sizes
        tris = cx.simplex_array[k == 3, :3]
        if len(tris):
            P = to_px(cx.points)
            polys = shapely.polygons(P[tris])
            # the leaves of a conforming subdivision share whole edges: a coverage, merged fast;
            # a complex made by hand may not be one
            region = shapely.coverage_union_all(polys) if cx.hierarchy is not None else shapely.union_all(polys)
            polys = list(getattr(region, "geoms", [region]))
            rings = []
            for poly in polys:
                if isinstance(poly, Polygon) and not poly.is_empty:
                    rings.append(np.asarray(poly.exterior.coords)[:-1])
                    rings.extend(np.asarray(h.coords)[:-1] for h in poly.interiors)
            canvas.add(f'<path class="region" d="{_path_d(rings)}" fill="{COLORS["region"]}" fill-rule="evenodd" '
                       f'stroke="{COLORS["triangles"]}" stroke-width="1.2"/>')
            if mesh:
                e = cx.edges
                segs = " ".join(f"M{a} L{b}" for a, b in zip(_coords(P[e[:, 0]]), _coords(P[e[:, 1]])))
                canvas.add(f'<path class="mesh" d="{segs}" stroke="{COLORS["mesh"]}" stroke-width="0.4" fill="none"/>')
        for j in np.flatnonzero(k == 2):
            a, b = to_px(cx.simplex_points(int(j)))
            canvas.line(a, b, stroke=COLORS["edges"], stroke_width=2, cls="edge")
        for j in np.flatnonzero(k == 1):
            canvas.circles(to_px(cx.simplex_points(int(j))), 3, fill=COLORS["edges"], cls="vertex")
    # the boundary of the interpolation space (dotted, as in the paper)
    canvas.polygon(corners, fill="none", stroke=COLORS["outline"], stroke_width=1.2, stroke_dasharray="2 3",
                   cls="outline")

    # sample points
    if sample_data is not None:
        ids, W, status = sample_data
        P = to_px(W)
        radius = float(np.clip(0.3 * np.sqrt(3) * r / (1 << min(int(level), 5)), 1.3, 4.0))
        for s in (0, -1, 1):
            sel = status == s
            if sel.any():
                if s == 0:
                    canvas.circles(P[sel], 0.7 * radius, fill="white", stroke=COLORS["unknown"], stroke_width=0.7,
                                   cls="sample unknown")
                else:
                    canvas.circles(P[sel], radius, fill=COLORS["legal"] if s > 0 else COLORS["illegal"],
                                   cls="sample legal" if s > 0 else "sample illegal")

    _marks_and_paths(canvas, to_px, paths, marks)

    # drawings around the triangle, with arrows to their weights
    if show_thumbs:
        names = list(labels) if labels is not None else [str(i + 1) for i in range(3)]
        items = []  # (angle, weights, label, is_example)
        if examples:
            for i in range(3):
                items.append((np.arctan2(*(_TRIANGLE[i][::-1])), np.eye(3)[i], names[i], True))
        for w in W_in:
            u = w @ _TRIANGLE
            ang = np.arctan2(u[1], u[0]) if np.hypot(*u) > 1e-6 else np.pi / 2
            items.append((ang, w, "(" + ", ".join(_num(v) for v in w) + ")", False))
        angles = _spread_angles(np.array([it[0] for it in items]), np.array([it[3] for it in items]),
                                min_sep=1.12 * thumb / (r * ring))
        drawings = fam.render_drawings(np.array([it[1] for it in items]))
        vb = fitted_viewbox([rounded(d) for d in drawings])
        legal = None
        if len(W_in):
            if oracle is not None:
                legal = [bool(oracle(d)) for d in drawings]
            elif cx is not None and len(cx):
                legal = list(cx.contains(np.array([it[1] for it in items])))
        for n, ((_, w, label, is_ex), ang, d) in enumerate(zip(items, angles, drawings)):
            centre = frame.c + r * ring * np.array([np.cos(ang), np.sin(ang)])
            x0, y0 = centre - thumb / 2
            ok = None
            if is_ex:
                color, dash = "#444444", None
            else:
                ok = None if legal is None else legal[n]
                color = "#777777" if ok is None else (COLORS["legal"] if ok else COLORS["illegal"])
                dash = "4 2"
            state = "" if is_ex or ok is None else (" legal" if ok else " illegal")
            canvas.rect(x0, y0, thumb, thumb, fill="white", stroke=color, stroke_width=1.4, rx=4,
                        stroke_dasharray=dash, cls=("thumb example" if is_ex else "thumb inbetween") + state)
            canvas.add(_drawing_in_box(d, x0 + 3, y0 + 3, thumb - 6, thumb - 18, viewbox=vb))
            canvas.text(centre[0], y0 + thumb - 4, label, size=10 if not is_ex else 12,
                        fill=COLORS["text"], font_weight=None if not is_ex else "bold")
            target = to_px(w[None])[0]
            start = _box_exit(centre, target, thumb / 2 + 2)
            if start is not None:
                canvas.arrow(start, target, "#555555" if is_ex else color, width=1.0)
    if entries:
        _legend(canvas, size, entries)
    return canvas.svg(title)


def _deepest_answered_level(fam) -> int:
    """The deepest level with an answered point born there (1 before any answer)."""
    known = [int(np.count_nonzero(fam.sample_points(L)[2])) for L in range(fam.max_level + 1)]
    deeper = [L for L in range(1, fam.max_level + 1) if known[L] > known[L - 1]]
    return deeper[-1] if deeper else 1


def _spread_angles(angles: np.ndarray, fixed: np.ndarray, min_sep: float, sweeps: int = 200) -> np.ndarray:
    """Angles nudged apart (cyclically) to at least min_sep where possible; fixed ones stay."""
    a = np.mod(np.asarray(angles, dtype=np.float64), 2 * np.pi)
    n = len(a)
    if n < 2:
        return a
    min_sep = min(min_sep, 2 * np.pi / n)
    for _ in range(sweeps):
        order = np.argsort(a, kind="stable")
        gaps = np.diff(np.concatenate([a[order], a[order[:1]] + 2 * np.pi]))
        if gaps.min() >= min_sep - 1e-9:
            break
        for i in np.flatnonzero(gaps < min_sep - 1e-9):
            p, q = order[i], order[(i + 1) % n]
            push = (min_sep - gaps[i]) / 2 + 1e-6
            if fixed[p] and fixed[q]:
                continue
            if fixed[p]:
                a[q] += 2 * push
            elif fixed[q]:
                a[p] -= 2 * push
            else:
                a[p] -= push
                a[q] += push
        a = np.mod(a, 2 * np.pi)
    return a


def _box_exit(centre: np.ndarray, target: np.ndarray, half: float):
    """Where the ray from a square's centre toward target leaves the square (None if inside)."""
    v = target - centre
    m = np.abs(v).max()
    if m <= half:
        return None
    return centre + v * (half / m)


# ---------------------------------------------------------------------- Fig. 2
def _level_list(levels) -> list[int]:
    if is_int(levels):
        return list(range(check_int("levels", levels, minimum=0) + 1))
    out = [check_int(f"levels[{i}]", v, minimum=0) for i, v in enumerate(levels)]
    if not out:
        raise ValueError(f"levels must be a nonnegative int or a non-empty list of levels, got {levels!r}")
    return out


def subdivision_figure(d: int, levels=3, samples: bool = True, panel: float = 190,
                       view=(20.0, 14.0), title: str = "") -> SVGFigure:
    """The hierarchical subdivision of the d-simplex level by level (Fig. 2), one panel per level.

    d = 2: triangles, with the sample points (points of coarser levels dark, i.e. classified
    before this level is asked; the level's new points light). d = 3: the tetrahedron's edges
    in a fixed orthographic view from an oblique angle (`view` = (azimuth, elevation) in
    degrees), nearer edges darker, points left out for clarity as in the paper.
    levels: an int L (levels 0..L) or a list of levels.
    """
    if d not in (2, 3):
        raise ValueError(f"subdivision_figure draws a triangle (d=2) or a tetrahedron (d=3), got d={d}")
    lv_list = _level_list(levels)
    if max(lv_list) > 5:
        raise ValueError(f"levels deeper than 5 are too fine to draw ({max(lv_list)} asked)")
    label_h = 30.0
    canvas = _Canvas(panel * len(lv_list), panel + label_h)
    basis = _view_basis(view) if d == 3 else None
    for col, level in enumerate(lv_list):
        lv = subdivision_level(d, level)
        corners = _TRIANGLE if d == 2 else _project3(_TETRA, basis)[0]
        frame = _Frame.fit(corners, col * panel + 14, 14, panel - 28, panel - 28)
        if d == 2:
            U, depth = _weights_xy(lv.weights, 3)
        else:
            U, depth = _project3(lv.weights @ _TETRA, basis)
        P = frame(U)
        e = lv.edges()
        if d == 2:
            segs = " ".join(f"M{a} L{b}" for a, b in zip(_coords(P[e[:, 0]]), _coords(P[e[:, 1]])))
            canvas.add(f'<path class="edges" data-level="{level}" d="{segs}" stroke="#333333" stroke-width="1" '
                       'fill="none" stroke-linecap="round"/>')
            if samples:
                old = (lv.numerators % 2 == 0).all(axis=1) if level > 0 else np.ones(len(P), bool)
                canvas.circles(P[old], 3.2, fill="#222222", cls="point old")
                if (~old).any():
                    canvas.circles(P[~old], 3.2, fill="#ffffff", stroke="#777777", stroke_width=1, cls="point new")
        else:
            de = depth[e].mean(axis=1)
            lo, hi = depth.min(), depth.max()
            t = (de - lo) / max(hi - lo, 1e-12)  # 0 far .. 1 near
            bins = np.minimum((t * 4).astype(int), 3)
            for b in range(4):  # four depth bins: far edges light and thin, near ones dark
                sel = e[bins == b]
                if len(sel) == 0:
                    continue
                segs = " ".join(f"M{a} L{c}" for a, c in zip(_coords(P[sel[:, 0]]), _coords(P[sel[:, 1]])))
                gray = ["#c8c8c8", "#9a9a9a", "#666666", "#333333"][b]
                canvas.add(f'<path class="edges" data-level="{level}" d="{segs}" stroke="{gray}" '
                           f'stroke-width="{_num(0.6 + 0.25 * b)}" fill="none" '
                           f'stroke-linecap="round"/>')
        n_leaves = len(lv.simplices)
        canvas.text(col * panel + panel / 2, panel + 12, f"level {level}", size=13, fill=COLORS["text"])
        canvas.text(col * panel + panel / 2, panel + 26,
                    f"{len(P)} points, {n_leaves} {'triangles' if d == 2 else 'tetrahedra'}", size=10,
                    fill="#666666")
    return canvas.svg(title)


# ---------------------------------------------------------------------- Fig. 3
def _value_color(v: np.ndarray) -> np.ndarray:
    """Diverging colour of values in [-1, 1]: illegal red .. white .. legal green."""
    v = np.clip(np.asarray(v, dtype=np.float64), -1, 1)
    white = np.array([255.0, 255.0, 255.0])
    red, green = np.array([214.0, 39.0, 40.0]), np.array([44.0, 160.0, 44.0])
    t = np.abs(v)[:, None]
    rgb = np.where(v[:, None] < 0, white + t * (red - white), white + t * (green - white))
    rgb = np.round(rgb).astype(int)
    return np.array([f"#{r:02x}{g:02x}{b:02x}" for r, g, b in rgb])


def diffusion_figure(source, level: int | None = None, iterations: int = 4, d: int | None = None,
                     panel: float = 210, values: bool = False, title: str = "") -> SVGFigure:
    """The Eq. 1 values after each of the first `iterations` iterations on one level (Fig. 3).

    source: a Family of 3 drawings (its answers at `level`, default the current level) or a
    (p,) status array (+1 legal, -1 illegal, 0 unknown) aligned with
    `subdivision_level(d, level)`, with `d` and `level` given. Colour = value (-1 red, 0 white,
    +1 green); classified points are drawn larger with a dark rim. The last panel rings the
    point the family asks next (with a status array: the unknown point of least |v|).
    values: print each unknown point's value beside it.
    """
    from .authoring.diffusion import diffuse

    pending = None
    if hasattr(source, "sample_points"):
        fam = source
        if fam.n_d != 3:
            raise ValueError(f"diffusion_figure draws the triangle of 3 drawings, this family has {fam.n_d}")
        d = 2
        ids, _, status = fam.sample_points(level)
        level = fam.progress()["level"] if level is None else int(level)
        q = fam.pending
        if q is not None and q.level <= level:
            hit = np.flatnonzero(ids == q.id)
            pending = int(hit[0]) if len(hit) else None
    else:
        if d is None or level is None:
            raise ValueError("diffusion_figure(status, ...) needs d= and level= to know the grid")
        if d != 2:
            raise ValueError(f"diffusion_figure draws a triangle (d=2), got d={d}")
        status = np.asarray(source)
    lv = subdivision_level(d, int(level))
    status = np.asarray(status, dtype=np.float64)
    if status.shape != (len(lv.numerators),):
        raise ValueError(f"status must have one entry per level-{level} point ({len(lv.numerators)}), "
                         f"got shape {status.shape}")
    if not np.isin(status, (-1, 0, 1)).all():
        raise ValueError("status entries must be +1 (legal), -1 (illegal) or 0 (unknown)")
    if iterations < 1:
        raise ValueError(f"iterations must be >= 1, got {iterations}")
    steps = diffuse(status, d, int(level), iterations=int(iterations), history=True)
    unknown = status == 0
    if pending is None and unknown.any():
        last = np.abs(steps[-1])
        pending = int(np.flatnonzero(unknown)[np.argmin(last[unknown])])
    legend_h = 34.0
    canvas = _Canvas(panel * iterations, panel + legend_h)
    e = lv.edges()
    U = lv.weights @ _TRIANGLE
    for col, v in enumerate(steps):
        frame = _Frame.fit(_TRIANGLE, col * panel + 14, 26, panel - 28, panel - 36)
        rad = float(np.clip(0.27 * np.sqrt(3) * frame.r / (1 << int(level)), 2.0, 7.0))  # spacing x 0.27
        P = frame(U)
        segs = " ".join(f"M{a} L{b}" for a, b in zip(_coords(P[e[:, 0]]), _coords(P[e[:, 1]])))
        canvas.add(f'<path class="edges" d="{segs}" stroke="#c4c4c4" stroke-width="0.8" fill="none"/>')
        colors = _value_color(v)
        for i in np.flatnonzero(unknown):
            canvas.circles(P[i], rad, fill=colors[i], stroke="#9a9a9a", stroke_width=0.6, cls="value unknown",
                           data_iteration=col + 1, data_point=int(i), data_value=_num(v[i]))
        for i in np.flatnonzero(~unknown):
            canvas.circles(P[i], rad * 1.25, fill=colors[i], stroke="#222222", stroke_width=1.2, cls="value known",
                           data_iteration=col + 1, data_point=int(i), data_value=_num(v[i]))
        if values:
            for i in np.flatnonzero(unknown):
                canvas.text(P[i][0], P[i][1] - rad - 2, _num(v[i]), size=7, fill="#444444")
        if col == len(steps) - 1 and pending is not None:
            canvas.circles(P[pending], rad + 3.5, fill="none", stroke="#000000", stroke_width=1.4, cls="next",
                           data_point=int(pending))
        canvas.text(col * panel + panel / 2, 16, f"iteration {col + 1}", size=13, fill=COLORS["text"])
    # colour bar
    bar_w, x0, y0 = min(240.0, panel * iterations - 180), 12.0, panel + 10
    stops = np.linspace(-1, 1, 9)
    cols = _value_color(stops)
    for k in range(8):
        canvas.rect(x0 + k * bar_w / 8, y0, bar_w / 8 + 0.3, 10, fill=cols[k] if k < 4 else cols[k + 1])
    canvas.rect(x0, y0, bar_w, 10, fill="none", stroke="#888888", stroke_width=0.6)
    for val, anchor in ((-1, "start"), (0, "middle"), (1, "end")):
        canvas.text(x0 + (val + 1) / 2 * bar_w, y0 + 22, {-1: "-1 illegal", 0: "0", 1: "+1 legal"}[val],
                    size=10, anchor=anchor, fill=COLORS["text"])
    rad = min(rad, 5.0)
    canvas.circles([(x0 + bar_w + 24, y0 + 5)], rad * 1.25, fill="#ffffff", stroke="#222222", stroke_width=1.2)
    canvas.text(x0 + bar_w + 34, y0 + 9, "classified", size=10, anchor="start", fill=COLORS["text"])
    if pending is not None:
        canvas.circles([(x0 + bar_w + 110, y0 + 5)], rad + 2, fill="none", stroke="#000000", stroke_width=1.4)
        canvas.text(x0 + bar_w + 122, y0 + 9, "asked next", size=10, anchor="start", fill=COLORS["text"])
    return canvas.svg(title)


# ---------------------------------------------------------------------- Fig. 4
def _hex_rgb(color: str) -> np.ndarray:
    m = re.fullmatch(r"#([0-9a-fA-F]{6})", color)
    if not m:
        raise ValueError(f"expected a #rrggbb colour, got {color!r}")
    return np.array([int(m.group(1)[i:i + 2], 16) for i in (0, 2, 4)], dtype=np.float64)


def _shade(color: str, light: np.ndarray) -> np.ndarray:
    """(k,) hex colours: `color` darkened/lightened by light factors in [0, 1]."""
    base = _hex_rgb(color)
    rgb = np.where(light[:, None] < 0.5, base * (0.45 + 1.1 * light[:, None]),
                   base + (255 - base) * (light[:, None] - 0.5) * 0.9)
    rgb = np.clip(np.round(rgb), 0, 255).astype(int)
    return np.array([f"#{r:02x}{g:02x}{b:02x}" for r, g, b in rgb])


def _union_rings(triangles: np.ndarray) -> list[list[np.ndarray]]:
    """The union of (k, 3, 2) triangles: per polygon, its exterior ring then its holes.

    The triangles of a complex meet only along shared edges (a coverage), for which shapely's
    coverage union is some 20 times faster than a general union."""
    union = shapely.coverage_union_all(shapely.polygons(triangles))
    polygons = getattr(union, "geoms", [union])
    return [[np.asarray(p.exterior.coords)[:-1]] + [np.asarray(h.coords)[:-1] for h in p.interiors]
            for p in polygons if not p.is_empty and p.area > 0]


def complex_figure(source, view=DEFAULT_VIEW, size: float = 420, outline: bool = True, legend: bool = True,
                   labels: Sequence[str] | None = None, paths=(), marks=(), title: str = "") -> SVGFigure:
    """A complex of 3 or 4 drawings, tetrahedra blue, triangles green, edges red (Fig. 4).

    4 drawings: the regular tetrahedron of weights (drawing 1 on top) in a fixed orthographic
    view, `view` = (azimuth, elevation) in degrees; tetrahedra are drawn by their boundary faces
    (faces not shared by two tetrahedra) facing the viewer, shaded by their normal, and every
    face, triangle, edge and point is painted far to near (painter's algorithm). 3 drawings: the
    flat triangle (view ignored), its triangles drawn as the region they cover (one path per
    polygon, with its holes). source: a SimplicialComplex or a built Family.
    paths / marks: weight polylines (or (weights, colour[, dasharray])) and points (or
    (weights, label)) drawn on top.
    """
    cx, fam = _as_complex(source, "complex_figure")
    if cx is None:
        raise ValueError("complex_figure: the family has no complex yet; call build() first")
    n_d = cx.n_d
    if n_d not in (3, 4):
        raise ValueError(f"complex_figure shows complexes of 3 or 4 drawings, this one has {n_d}")
    basis = _view_basis(view) if n_d == 4 else None
    entries = []
    if legend:
        c = cx.counts_by_dim()
        if n_d == 4:
            entries.append(("fill", COLORS["tetrahedra"], f"tetrahedra ({c.get(3, 0)})"))
        entries += [("fill", COLORS["triangles"], f"triangles ({c.get(2, 0)})"),
                    ("line", COLORS["edges"], f"edges ({c.get(1, 0)})")]
        if c.get(0, 0):
            entries.append(("dot", COLORS["points"], f"points ({c[0]})"))
    legend_h = _legend_height(entries, size, 10.5)
    canvas = _Canvas(size, size + legend_h)
    pad = 26.0
    frame = _Frame.fit(_weights_xy(np.eye(n_d), n_d, basis)[0], pad, pad, size - 2 * pad, size - 2 * pad)
    U, depth = _weights_xy(cx.points, n_d, basis)
    P = frame(U)
    X = cx.points @ _TETRA if n_d == 4 else np.column_stack([cx.points @ _TRIANGLE, np.zeros(len(cx.points))])
    toward = basis[2] if n_d == 4 else np.array([0.0, 0.0, 1.0])
    light_dir = (basis.T @ np.array([-0.45, 0.6, 0.66])) if n_d == 4 else toward
    light_dir = light_dir / np.linalg.norm(light_dir)
    prims = []  # (depth, order, svg element)
    order = itertools.count()
    sizes = cx.sizes

    tets = cx.simplex_array[sizes == 4, :4]
    n_faces = 0
    if len(tets):
        F = tets[:, TET_FACES].reshape(-1, 3)
        opp = tets[:, TET_OPPOSITE].reshape(-1)
        boundary = boundary_face_mask(tets)
        F, opp = F[boundary], opp[boundary]
        A, B, C = X[F[:, 0]], X[F[:, 1]], X[F[:, 2]]
        nrm = np.cross(B - A, C - A)
        flip = np.einsum("ij,ij->i", nrm, X[opp] - A) > 0
        nrm[flip] *= -1
        nrm /= np.linalg.norm(nrm, axis=1, keepdims=True)
        front = nrm @ toward > 1e-9
        F, nrm = F[front], nrm[front]
        n_faces = len(F)
        light = np.clip(0.5 + 0.5 * (nrm @ light_dir), 0, 1)
        cols = _shade(COLORS["tetrahedra"], light)
        for f, c in zip(F, cols):
            prims.append((float(depth[f].mean()), next(order),
                          f'<polygon class="face" points="{_pts(P[f])}" fill="{c}" stroke="{c}" stroke-width="0.5" '
                          'stroke-linejoin="round"/>'))
    tris = cx.simplex_array[sizes == 3, :3]
    if len(tris) and n_d == 3:
        # flat and all one colour: the union of the triangles as region paths (a fine complex
        # has tens of thousands of triangles, its region a handful of polygons)
        colour = _shade(COLORS["triangles"], np.array([0.62]))[0]
        for rings in _union_rings(P[tris]):
            prims.append((0.0, next(order),
                          f'<path class="region" d="{_path_d(rings)}" fill="{colour}" fill-opacity="0.9" '
                          f'fill-rule="evenodd" stroke="{colour}" stroke-width="0.5" stroke-linejoin="round"/>'))
    elif len(tris):
        A, B, C = X[tris[:, 0]], X[tris[:, 1]], X[tris[:, 2]]
        nrm = np.cross(B - A, C - A)
        nrm /= np.maximum(np.linalg.norm(nrm, axis=1, keepdims=True), 1e-300)
        light = np.clip(0.35 + 0.65 * np.abs(nrm @ light_dir), 0, 1) if n_d == 4 else np.full(len(tris), 0.62)
        cols = _shade(COLORS["triangles"], light)
        for f, c in zip(tris, cols):
            prims.append((float(depth[f].mean()), next(order),
                          f'<polygon class="triangle" points="{_pts(P[f])}" fill="{c}" fill-opacity="0.9" stroke="{c}" '
                          'stroke-width="0.5" stroke-linejoin="round"/>'))
    segs = cx.simplex_array[sizes == 2, :2]
    for s in segs:
        a, b = P[s]
        prims.append((float(depth[s].mean()) + 1e-6, next(order),
                      f'<line class="edge" x1="{_num(a[0])}" y1="{_num(a[1])}" x2="{_num(b[0])}" y2="{_num(b[1])}" '
                      f'stroke="{COLORS["edges"]}" stroke-width="2.2" stroke-linecap="round"/>'))
    for s in cx.simplex_array[sizes == 1, :1]:
        x, y = P[s[0]]
        prims.append((float(depth[s[0]]) + 2e-6, next(order),
                      f'<circle class="vertex" cx="{_num(x)}" cy="{_num(y)}" r="2.6" fill="{COLORS["points"]}"/>'))

    corner_U, corner_depth = _weights_xy(np.eye(n_d), n_d, basis)
    corner_P = frame(corner_U)
    if outline:
        pairs = list(itertools.combinations(range(n_d), 2))
        if n_d == 4:  # hidden outline edges dashed and behind, the others drawn in depth order
            mid = np.array([corner_depth[list(p)].mean() for p in pairs])
            for (i, j), dm in zip(pairs, mid):
                canvas.line(corner_P[i], corner_P[j], stroke=COLORS["outline"], stroke_width=0.9,
                            stroke_dasharray="3 3")
            for (i, j), dm in zip(pairs, mid):
                if dm > np.median(corner_depth):
                    prims.append((float(dm), next(order),
                                  f'<line x1="{_num(corner_P[i][0])}" y1="{_num(corner_P[i][1])}" '
                                  f'x2="{_num(corner_P[j][0])}" y2="{_num(corner_P[j][1])}" '
                                  f'stroke="{COLORS["outline"]}" stroke-width="0.9" stroke-opacity="0.8"/>'))
        else:
            canvas.polygon(corner_P, fill="none", stroke=COLORS["outline"], stroke_width=1.2,
                           stroke_dasharray="2 3")
    prims.sort(key=lambda t: (t[0], t[1]))
    for _, _, el in prims:
        canvas.add(el)
    to_px = lambda W: frame(_weights_xy(W, n_d, basis)[0])  # noqa: E731
    _marks_and_paths(canvas, to_px, paths, marks)
    if outline:
        names = list(labels) if labels is not None else [str(i + 1) for i in range(n_d)]
        centre = corner_P.mean(axis=0)
        hidden = int(np.argmin(corner_depth)) if n_d == 4 else -1  # the corner at the back
        for i in range(n_d):
            v = corner_P[i] - centre
            pos = corner_P[i] + 14 * v / max(np.hypot(*v), 1e-9)
            canvas.text(pos[0], pos[1] + 4, names[i], size=13, fill="#9a9a9a" if i == hidden else COLORS["text"],
                        font_weight="bold")
    if entries:
        _legend(canvas, size - 4, entries, size=10.5)
    fig = canvas.svg(title)
    fig.info.update(faces=n_faces, counts_by_dim=cx.counts_by_dim())
    return fig


# ---------------------------------------------------------------------- Fig. 6 strips
def strip(drawings: Sequence[Drawing], labels: Sequence[str] | None = None, columns: int | None = None,
          cell: float = 150, legal: Sequence[bool | None] | None = None, handles=None, arrows=None,
          title: str = "") -> SVGFigure:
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
    text = strip_svg(drawings, cell=cell, columns=columns, labels=labels, viewbox=vb)
    columns = columns or n
    rows = -(-n // columns)
    label_h = 16.0 if labels else 0.0
    vx, vy, vw, vh = vb
    scale = cell / max(vw, vh)

    def to_px(k, xy):
        r, c = divmod(k, columns)
        return (c * cell + (xy[0] - vx) * scale, r * (cell + label_h) + (xy[1] - vy) * scale)

    canvas = _Canvas(columns * cell, rows * (cell + label_h))
    for k in range(n):
        r, c = divmod(k, columns)
        if legal is not None and legal[k] is not None:
            canvas.rect(c * cell + 1.5, r * (cell + label_h) + 1.5, cell - 3, cell - 3, fill="none", rx=4,
                        stroke=COLORS["legal"] if legal[k] else COLORS["illegal"], stroke_width=2,
                        cls="frame legal" if legal[k] else "frame illegal")
        if arrows is not None and arrows[k] is not None:
            a, b = (np.array(to_px(k, p)) for p in arrows[k])
            canvas.arrow(a, b, "#000000", width=1.6, head=9, cls="drag")
        if handles is not None and handles[k] is not None:
            canvas.circles([to_px(k, handles[k])], 4.5, fill=COLORS["path"], stroke="#000000", stroke_width=0.8,
                           cls="handle")
    over = canvas.parts
    if title:
        text = text.replace(">\n", f">\n<title>{_esc(title)}</title>\n", 1)
    text = text.replace("</svg>\n", "\n".join(over) + ("\n" if over else "") + "</svg>\n")
    return SVGFigure(text, columns * cell, rows * (cell + label_h), title)


def side_by_side(figures: Sequence[SVGFigure], gap: float = 12, labels: Sequence[str] | None = None,
                 title: str = "") -> SVGFigure:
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
    canvas = _Canvas(width, height)
    x = 0.0
    for i, f in enumerate(figures):
        inner = re.sub(r"^<svg[^>]*>", "", f.svg.strip(), count=1)
        inner = re.sub(r"</svg>$", "", inner)
        canvas.add(f'<svg x="{_num(x)}" y="0" width="{_num(f.width)}" height="{_num(f.height)}" '
                   f'viewBox="0 0 {_num(f.width)} {_num(f.height)}">{inner}</svg>')
        if labels:
            canvas.text(x + f.width / 2, height - 5, labels[i], size=12, fill=COLORS["text"])
        x += f.width + gap
    return canvas.svg(title)
