"""Fig. 3: the Eq. 1 uncertainty values of one level after each of the first iterations."""

from __future__ import annotations

import numpy as np

from ..authoring.diffusion import diffuse
from ..geometry.subdivision import subdivision_level
from .marks import COLORS
from .svg import Canvas, SVGFigure, element, num, segments_data
from .views import TRIANGLE, Frame


def _value_color(v: np.ndarray) -> np.ndarray:
    """Diverging colour of values in [-1, 1]: illegal red .. white .. legal green."""
    v = np.clip(np.asarray(v, dtype=np.float64), -1, 1)
    white = np.array([255.0, 255.0, 255.0])
    red, green = np.array([214.0, 39.0, 40.0]), np.array([44.0, 160.0, 44.0])
    t = np.abs(v)[:, None]
    rgb = np.where(v[:, None] < 0, white + t * (red - white), white + t * (green - white))
    rgb = np.round(rgb).astype(int)
    return np.array([f"#{r:02x}{g:02x}{b:02x}" for r, g, b in rgb])


def diffusion_figure(
    source,
    level: int | None = None,
    iterations: int = 4,
    d: int | None = None,
    panel: float = 210,
    values: bool = False,
    title: str = "",
) -> SVGFigure:
    """The Eq. 1 values after each of the first `iterations` iterations on one level (Fig. 3).

    source: a Family of 3 drawings (its answers at `level`, default the current level) or a
    (p,) status array (+1 legal, -1 illegal, 0 unknown) aligned with
    `subdivision_level(d, level)`, with `d` and `level` given. Colour = value (-1 red, 0 white,
    +1 green); classified points are drawn larger with a dark rim. The last panel rings the
    point the family asks next (with a status array: the unknown point of least |v|).
    values: print each unknown point's value beside it.
    """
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
        raise ValueError(
            f"status must have one entry per level-{level} point ({len(lv.numerators)}), got shape {status.shape}"
        )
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
    canvas = Canvas(panel * iterations, panel + legend_h)
    e = lv.edges()
    U = lv.weights @ TRIANGLE
    for col, v in enumerate(steps):
        frame = Frame.fit(TRIANGLE, col * panel + 14, 26, panel - 28, panel - 36)
        rad = float(np.clip(0.27 * np.sqrt(3) * frame.r / (1 << int(level)), 2.0, 7.0))  # spacing x 0.27
        P = frame(U)
        canvas.add(
            element(
                "path",
                cls="edges",
                d=segments_data(P[e[:, 0]], P[e[:, 1]]),
                stroke="#c4c4c4",
                stroke_width="0.8",
                fill="none",
            )
        )
        colors = _value_color(v)
        for i in np.flatnonzero(unknown):
            canvas.circles(
                P[i],
                rad,
                fill=colors[i],
                stroke="#9a9a9a",
                stroke_width=0.6,
                cls="value unknown",
                data_iteration=col + 1,
                data_point=int(i),
                data_value=num(v[i]),
            )
        for i in np.flatnonzero(~unknown):
            canvas.circles(
                P[i],
                rad * 1.25,
                fill=colors[i],
                stroke="#222222",
                stroke_width=1.2,
                cls="value known",
                data_iteration=col + 1,
                data_point=int(i),
                data_value=num(v[i]),
            )
        if values:
            for i in np.flatnonzero(unknown):
                canvas.text(P[i][0], P[i][1] - rad - 2, num(v[i]), size=7, fill="#444444")
        if col == len(steps) - 1 and pending is not None:
            canvas.circles(
                P[pending],
                rad + 3.5,
                fill="none",
                stroke="#000000",
                stroke_width=1.4,
                cls="next",
                data_point=int(pending),
            )
        canvas.text(col * panel + panel / 2, 16, f"iteration {col + 1}", size=13, fill=COLORS["text"])
    # colour bar
    bar_w, x0, y0 = min(240.0, panel * iterations - 180), 12.0, panel + 10
    stops = np.linspace(-1, 1, 9)
    cols = _value_color(stops)
    for k in range(8):
        canvas.rect(x0 + k * bar_w / 8, y0, bar_w / 8 + 0.3, 10, fill=cols[k] if k < 4 else cols[k + 1])
    canvas.rect(x0, y0, bar_w, 10, fill="none", stroke="#888888", stroke_width=0.6)
    for val, anchor in ((-1, "start"), (0, "middle"), (1, "end")):
        canvas.text(
            x0 + (val + 1) / 2 * bar_w,
            y0 + 22,
            {-1: "-1 illegal", 0: "0", 1: "+1 legal"}[val],
            size=10,
            anchor=anchor,
            fill=COLORS["text"],
        )
    rad = min(rad, 5.0)
    canvas.circles([(x0 + bar_w + 24, y0 + 5)], rad * 1.25, fill="#ffffff", stroke="#222222", stroke_width=1.2)
    canvas.text(x0 + bar_w + 34, y0 + 9, "classified", size=10, anchor="start", fill=COLORS["text"])
    if pending is not None:
        canvas.circles([(x0 + bar_w + 110, y0 + 5)], rad + 2, fill="none", stroke="#000000", stroke_width=1.4)
        canvas.text(x0 + bar_w + 122, y0 + 9, "asked next", size=10, anchor="start", fill=COLORS["text"])
    return canvas.svg(title)
