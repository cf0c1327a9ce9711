"""Fig. 2: the hierarchical subdivision of the triangle or the tetrahedron, one panel per level."""

from __future__ import annotations

import numpy as np

from ..checks import check_int, is_int
from ..geometry.subdivision import subdivision_level
from .marks import COLORS
from .svg import Canvas, SVGFigure, element, segments_data
from .views import TETRA, TRIANGLE, Frame, project3, view_basis, weights_xy


def _level_list(levels) -> list[int]:
    if is_int(levels):
        return list(range(check_int("levels", levels, minimum=0) + 1))
    out = [check_int(f"levels[{i}]", v, minimum=0) for i, v in enumerate(levels)]
    if not out:
        raise ValueError(f"levels must be a nonnegative int or a non-empty list of levels, got {levels!r}")
    return out


def subdivision_figure(
    d: int, levels=3, samples: bool = True, panel: float = 190, view=(20.0, 14.0), title: str = ""
) -> SVGFigure:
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
    canvas = Canvas(panel * len(lv_list), panel + label_h)
    basis = view_basis(view) if d == 3 else None
    for col, level in enumerate(lv_list):
        lv = subdivision_level(d, level)
        corners = TRIANGLE if d == 2 else project3(TETRA, basis)[0]
        frame = Frame.fit(corners, col * panel + 14, 14, panel - 28, panel - 28)
        if d == 2:
            U, depth = weights_xy(lv.weights, 3)
        else:
            U, depth = project3(lv.weights @ TETRA, basis)
        P = frame(U)
        e = lv.edges()
        if d == 2:
            canvas.add(
                element(
                    "path",
                    cls="edges",
                    data_level=level,
                    d=segments_data(P[e[:, 0]], P[e[:, 1]]),
                    stroke="#333333",
                    stroke_width="1",
                    fill="none",
                    stroke_linecap="round",
                )
            )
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
                gray = ["#c8c8c8", "#9a9a9a", "#666666", "#333333"][b]
                canvas.add(
                    element(
                        "path",
                        cls="edges",
                        data_level=level,
                        d=segments_data(P[sel[:, 0]], P[sel[:, 1]]),
                        stroke=gray,
                        stroke_width=0.6 + 0.25 * b,
                        fill="none",
                        stroke_linecap="round",
                    )
                )
        n_leaves = len(lv.simplices)
        canvas.text(col * panel + panel / 2, panel + 12, f"level {level}", size=13, fill=COLORS["text"])
        canvas.text(
            col * panel + panel / 2,
            panel + 26,
            f"{len(P)} points, {n_leaves} {'triangles' if d == 2 else 'tetrahedra'}",
            size=10,
            fill="#666666",
        )
    return canvas.svg(title)
