"""Fig. 4: a complex of 3 or 4 drawings in a fixed view, painted far to near: tetrahedra blue,
triangles green, edges red."""

from __future__ import annotations

import itertools
import re
from collections.abc import Sequence

import numpy as np
import shapely

from ..complex import TET_FACES, TET_OPPOSITE, boundary_face_mask
from .marks import COLORS, as_complex, draw_legend, legend_height, marks_and_paths
from .svg import Canvas, SVGFigure, element, num, path_data, points_text
from .views import DEFAULT_VIEW, TETRA, TRIANGLE, Frame, view_basis, weights_xy


def _hex_rgb(color: str) -> np.ndarray:
    m = re.fullmatch(r"#([0-9a-fA-F]{6})", color)
    if not m:
        raise ValueError(f"expected a #rrggbb colour, got {color!r}")
    return np.array([int(m.group(1)[i : i + 2], 16) for i in (0, 2, 4)], dtype=np.float64)


def _shade(color: str, light: np.ndarray) -> np.ndarray:
    """(k,) hex colours: `color` darkened/lightened by light factors in [0, 1]."""
    base = _hex_rgb(color)
    rgb = np.where(
        light[:, None] < 0.5, base * (0.45 + 1.1 * light[:, None]), base + (255 - base) * (light[:, None] - 0.5) * 0.9
    )
    rgb = np.clip(np.round(rgb), 0, 255).astype(int)
    return np.array([f"#{r:02x}{g:02x}{b:02x}" for r, g, b in rgb])


def union_rings(triangles: np.ndarray) -> list[list[np.ndarray]]:
    """The union of (k, 3, 2) triangles: per polygon, its exterior ring then its holes.

    The triangles of a complex meet only along shared edges (a coverage), for which shapely's
    coverage union is some 20 times faster than a general union."""
    union = shapely.coverage_union_all(shapely.polygons(triangles))
    polygons = getattr(union, "geoms", [union])
    return [
        [np.asarray(p.exterior.coords)[:-1]] + [np.asarray(h.coords)[:-1] for h in p.interiors]
        for p in polygons
        if not p.is_empty and p.area > 0
    ]


def complex_figure(
    source,
    view=DEFAULT_VIEW,
    size: float = 420,
    outline: bool = True,
    legend: bool = True,
    labels: Sequence[str] | None = None,
    paths=(),
    marks=(),
    title: str = "",
) -> SVGFigure:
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
    cx, fam = as_complex(source, "complex_figure")
    if cx is None:
        raise ValueError("complex_figure: the family has no complex yet; call build() first")
    n_d = cx.n_d
    if n_d not in (3, 4):
        raise ValueError(f"complex_figure shows complexes of 3 or 4 drawings, this one has {n_d}")
    basis = view_basis(view) if n_d == 4 else None
    entries = []
    if legend:
        c = cx.counts_by_dim()
        if n_d == 4:
            entries.append(("fill", COLORS["tetrahedra"], f"tetrahedra ({c.get(3, 0)})"))
        entries += [
            ("fill", COLORS["triangles"], f"triangles ({c.get(2, 0)})"),
            ("line", COLORS["edges"], f"edges ({c.get(1, 0)})"),
        ]
        if c.get(0, 0):
            entries.append(("dot", COLORS["points"], f"points ({c[0]})"))
    legend_h = legend_height(entries, size, 10.5)
    canvas = Canvas(size, size + legend_h)
    pad = 26.0
    frame = Frame.fit(weights_xy(np.eye(n_d), n_d, basis)[0], pad, pad, size - 2 * pad, size - 2 * pad)
    U, depth = weights_xy(cx.points, n_d, basis)
    P = frame(U)
    X = cx.points @ TETRA if n_d == 4 else np.column_stack([cx.points @ TRIANGLE, np.zeros(len(cx.points))])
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
            prims.append(
                (
                    float(depth[f].mean()),
                    next(order),
                    element(
                        "polygon",
                        cls="face",
                        points=points_text(P[f]),
                        fill=c,
                        stroke=c,
                        stroke_width="0.5",
                        stroke_linejoin="round",
                    ),
                )
            )
    tris = cx.simplex_array[sizes == 3, :3]
    if len(tris) and n_d == 3:
        # flat and all one colour: the union of the triangles as region paths (a fine complex
        # has tens of thousands of triangles, its region a handful of polygons)
        colour = _shade(COLORS["triangles"], np.array([0.62]))[0]
        for rings in union_rings(P[tris]):
            prims.append(
                (
                    0.0,
                    next(order),
                    element(
                        "path",
                        cls="region",
                        d=path_data(rings),
                        fill=colour,
                        fill_opacity="0.9",
                        fill_rule="evenodd",
                        stroke=colour,
                        stroke_width="0.5",
                        stroke_linejoin="round",
                    ),
                )
            )
    elif len(tris):
        A, B, C = X[tris[:, 0]], X[tris[:, 1]], X[tris[:, 2]]
        nrm = np.cross(B - A, C - A)
        nrm /= np.maximum(np.linalg.norm(nrm, axis=1, keepdims=True), 1e-300)
        light = np.clip(0.35 + 0.65 * np.abs(nrm @ light_dir), 0, 1) if n_d == 4 else np.full(len(tris), 0.62)
        cols = _shade(COLORS["triangles"], light)
        for f, c in zip(tris, cols):
            prims.append(
                (
                    float(depth[f].mean()),
                    next(order),
                    element(
                        "polygon",
                        cls="triangle",
                        points=points_text(P[f]),
                        fill=c,
                        fill_opacity="0.9",
                        stroke=c,
                        stroke_width="0.5",
                        stroke_linejoin="round",
                    ),
                )
            )
    segs = cx.simplex_array[sizes == 2, :2]
    for s in segs:
        a, b = P[s]
        prims.append(
            (
                float(depth[s].mean()) + 1e-6,
                next(order),
                element(
                    "line",
                    cls="edge",
                    x1=num(a[0]),
                    y1=num(a[1]),
                    x2=num(b[0]),
                    y2=num(b[1]),
                    stroke=COLORS["edges"],
                    stroke_width="2.2",
                    stroke_linecap="round",
                ),
            )
        )
    for s in cx.simplex_array[sizes == 1, :1]:
        x, y = P[s[0]]
        prims.append(
            (
                float(depth[s[0]]) + 2e-6,
                next(order),
                element("circle", cls="vertex", cx=num(x), cy=num(y), r="2.6", fill=COLORS["points"]),
            )
        )

    corner_U, corner_depth = weights_xy(np.eye(n_d), n_d, basis)
    corner_P = frame(corner_U)
    if outline:
        pairs = list(itertools.combinations(range(n_d), 2))
        if n_d == 4:  # hidden outline edges dashed and behind, the others drawn in depth order
            mid = np.array([corner_depth[list(p)].mean() for p in pairs])
            for i, j in pairs:
                canvas.line(
                    corner_P[i], corner_P[j], stroke=COLORS["outline"], stroke_width=0.9, stroke_dasharray="3 3"
                )
            for (i, j), dm in zip(pairs, mid):
                if dm > np.median(corner_depth):
                    prims.append(
                        (
                            float(dm),
                            next(order),
                            element(
                                "line",
                                x1=num(corner_P[i][0]),
                                y1=num(corner_P[i][1]),
                                x2=num(corner_P[j][0]),
                                y2=num(corner_P[j][1]),
                                stroke=COLORS["outline"],
                                stroke_width="0.9",
                                stroke_opacity="0.8",
                            ),
                        )
                    )
        else:
            canvas.polygon(corner_P, fill="none", stroke=COLORS["outline"], stroke_width=1.2, stroke_dasharray="2 3")
    prims.sort(key=lambda t: (t[0], t[1]))
    for _, _, el in prims:
        canvas.add(el)
    to_px = lambda W: frame(weights_xy(W, n_d, basis)[0])  # noqa: E731
    marks_and_paths(canvas, to_px, paths, marks)
    if outline:
        names = list(labels) if labels is not None else [str(i + 1) for i in range(n_d)]
        centre = corner_P.mean(axis=0)
        hidden = int(np.argmin(corner_depth)) if n_d == 4 else -1  # the corner at the back
        for i in range(n_d):
            v = corner_P[i] - centre
            pos = corner_P[i] + 14 * v / max(np.hypot(*v), 1e-9)
            canvas.text(
                pos[0],
                pos[1] + 4,
                names[i],
                size=13,
                fill="#9a9a9a" if i == hidden else COLORS["text"],
                font_weight="bold",
            )
    if entries:
        draw_legend(canvas, size - 4, entries, size=10.5)
    fig = canvas.svg(title)
    fig.info.update(faces=n_faces, counts_by_dim=cx.counts_by_dim())
    return fig
