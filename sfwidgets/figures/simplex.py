"""Fig. 1: the interpolation triangle of 3 drawings with the legal complex filled, the sample
points, and in-between drawings placed around it at their weights with arrows."""

from __future__ import annotations

from collections.abc import Callable, Sequence

import numpy as np
import shapely
from shapely.geometry import Polygon

from ..checks import check_weights
from ..geometry.drawing import Drawing
from ..geometry.svg_write import fitted_viewbox
from .marks import COLORS, as_complex, draw_legend, legend_height, marks_and_paths
from .svg import Canvas, SVGFigure, drawing_in_box, element, num, path_data, rounded, segments_data
from .views import TRIANGLE, Frame, weights_xy

MAX_RINGS = 1000  # simplex_figure draws the unasked points of a level only up to this many


def simplex_figure(
    source,
    level: int | None = None,
    samples: bool = True,
    inbetweens=(),
    oracle: Callable[[Drawing], bool] | None = None,
    examples: bool = True,
    mesh: bool = False,
    paths=(),
    marks=(),
    size: float = 620,
    thumb: float = 96,
    labels: Sequence[str] | None = None,
    legend: bool = True,
    title: str = "",
) -> SVGFigure:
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
    cx, fam = as_complex(source, "simplex_figure")
    n_d = cx.n_d if cx is not None else fam.n_d
    if n_d != 3:
        raise ValueError(
            f"simplex_figure shows the triangle of 3 drawings, this family has {n_d}; use complex_figure for 4 drawings"
        )
    W_in = (
        check_weights("inbetweens", np.atleast_2d(np.asarray(inbetweens, dtype=np.float64)), 3, rows=True)
        if len(inbetweens)
        else np.zeros((0, 3))
    )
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
    legend_h = legend_height(entries, size)
    height = size + legend_h
    ring = 1.0 + (thumb * 0.78) / (size * 0.22) if show_thumbs else 1.0
    r = (size / 2 - (thumb * 0.62 if show_thumbs else 24)) / ring
    if show_thumbs:
        frame = Frame(size / 2, size / 2 + 0.08 * r, r)
    else:
        frame = Frame.fit(TRIANGLE, 24, 24, size - 48, size - 48)
        r = frame.r
    to_px = lambda W: frame(weights_xy(W, 3)[0])  # noqa: E731
    canvas = Canvas(size, height)
    corners = frame(TRIANGLE)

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
            canvas.add(
                element(
                    "path",
                    cls="region",
                    d=path_data(rings),
                    fill=COLORS["region"],
                    fill_rule="evenodd",
                    stroke=COLORS["triangles"],
                    stroke_width="1.2",
                )
            )
            if mesh:
                e = cx.edges
                canvas.add(
                    element(
                        "path",
                        cls="mesh",
                        d=segments_data(P[e[:, 0]], P[e[:, 1]]),
                        stroke=COLORS["mesh"],
                        stroke_width="0.4",
                        fill="none",
                    )
                )
        for j in np.flatnonzero(k == 2):
            a, b = to_px(cx.simplex_points(int(j)))
            canvas.line(a, b, stroke=COLORS["edges"], stroke_width=2, cls="edge")
        for j in np.flatnonzero(k == 1):
            canvas.circles(to_px(cx.simplex_points(int(j))), 3, fill=COLORS["edges"], cls="vertex")
    # the boundary of the interpolation space (dotted, as in the paper)
    canvas.polygon(
        corners, fill="none", stroke=COLORS["outline"], stroke_width=1.2, stroke_dasharray="2 3", cls="outline"
    )

    # sample points
    if sample_data is not None:
        ids, W, status = sample_data
        P = to_px(W)
        radius = float(np.clip(0.3 * np.sqrt(3) * r / (1 << min(int(level), 5)), 1.3, 4.0))
        for s in (0, -1, 1):
            sel = status == s
            if sel.any():
                if s == 0:
                    canvas.circles(
                        P[sel],
                        0.7 * radius,
                        fill="white",
                        stroke=COLORS["unknown"],
                        stroke_width=0.7,
                        cls="sample unknown",
                    )
                else:
                    canvas.circles(
                        P[sel],
                        radius,
                        fill=COLORS["legal"] if s > 0 else COLORS["illegal"],
                        cls="sample legal" if s > 0 else "sample illegal",
                    )

    marks_and_paths(canvas, to_px, paths, marks)

    # drawings around the triangle, with arrows to their weights
    if show_thumbs:
        names = list(labels) if labels is not None else [str(i + 1) for i in range(3)]
        items = []  # (angle, weights, label, is_example)
        if examples:
            for i in range(3):
                items.append((np.arctan2(*(TRIANGLE[i][::-1])), np.eye(3)[i], names[i], True))
        for w in W_in:
            u = w @ TRIANGLE
            ang = np.arctan2(u[1], u[0]) if np.hypot(*u) > 1e-6 else np.pi / 2
            items.append((ang, w, "(" + ", ".join(num(v) for v in w) + ")", False))
        angles = _spread_angles(
            np.array([it[0] for it in items]), np.array([it[3] for it in items]), min_sep=1.12 * thumb / (r * ring)
        )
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
            canvas.rect(
                x0,
                y0,
                thumb,
                thumb,
                fill="white",
                stroke=color,
                stroke_width=1.4,
                rx=4,
                stroke_dasharray=dash,
                cls=("thumb example" if is_ex else "thumb inbetween") + state,
            )
            canvas.add(drawing_in_box(d, x0 + 3, y0 + 3, thumb - 6, thumb - 18, viewbox=vb))
            canvas.text(
                centre[0],
                y0 + thumb - 4,
                label,
                size=10 if not is_ex else 12,
                fill=COLORS["text"],
                font_weight=None if not is_ex else "bold",
            )
            target = to_px(w[None])[0]
            start = _box_exit(centre, target, thumb / 2 + 2)
            if start is not None:
                canvas.arrow(start, target, "#555555" if is_ex else color, width=1.0)
    if entries:
        draw_legend(canvas, size, entries)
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
