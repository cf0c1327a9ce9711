"""Clicking a point of the ComplexView's 3-D scene makes it the family's current point, and the
TugCanvas beside it shows that drawing (the card's "clicking a point in the 3D view makes it
the canvas's current drawing"), with a real mouse on plotly's WebGL scene in JupyterLab.

The point clicked lies on the outer edge of the interpolation triangle, and the complex's
vertices and the points not asked are first shown from the legend (they start hidden): there,
plotly's pick once gave the outline under the point and the click selected nothing (issue #16)."""

from __future__ import annotations

import numpy as np

from sfwidgets.widgets.complex_view import LABELS, T

PLOT = "document.querySelector('.jp-OutputArea-output .js-plotly-plot')"
TUG = "document.querySelector(\"[data-testid='sfw-tug']\")"
CLICKABLE = ("legal", "unclassified", "vertices")  # (a click on an illegal point is refused)
# Screen position of scene points (x, y, z), as plotly's gl3d scene projects them.
PROJECT = f"""(pts) => {{ const gd = {PLOT}; const sc = gd._fullLayout.scene._scene;
  const cp = sc.glplot.cameraParams, ds = sc.dataScale, r = gd.querySelector('canvas').getBoundingClientRect();
  const mul = (M, v) => [0, 1, 2, 3].map((j) => M[j] * v[0] + M[4 + j] * v[1] + M[8 + j] * v[2] + M[12 + j] * v[3]);
  return pts.map((p) => {{ let q = [p[0] * ds[0], p[1] * ds[1], p[2] * ds[2], 1];
    q = mul(cp.projection, mul(cp.view, mul(cp.model, q)));
    return [r.x + (q[0] / q[3] + 1) / 2 * r.width, r.y + (1 - q[1] / q[3]) / 2 * r.height]; }}); }}"""


def _hover_at(page, x, y):
    """Move the mouse to (x, y); plotly's hover (after its next frames) or None."""
    page.evaluate("() => { window.__sfwHover = null; }")
    page.mouse.move(x, y)
    return page.evaluate("""() => new Promise((done) => {
        let frames = 0;
        const tick = () => (window.__sfwHover || ++frames > 4) ? done(window.__sfwHover) : requestAnimationFrame(tick);
        requestAnimationFrame(tick); })""")


def test_clicking_a_sample_point_sets_the_canvas_drawing(lab, setup_code):
    page, k = lab.run_notebook(
        "click.ipynb",
        [
            setup_code("hands", answers=40, build=True),
            "from sfwidgets.widgets import ComplexView, TugCanvas\nv = ComplexView(fam, height=460)\nv",
            "t = TugCanvas(fam, size=300)\nt",
        ],
    )
    page.wait_for_function(f"() => {PLOT} && {PLOT}.data && {PLOT}.data.length === {len(T)}", timeout=60_000)
    lab.widget("sfw-tug")
    page.evaluate(f"""() => {{ {PLOT}.on('plotly_hover', (e) => {{
        const p = e.points[0]; window.__sfwHover = {{ curve: p.curveNumber, point: p.pointNumber, xyz: [p.x, p.y, p.z] }};
        }}); }}""")
    plot = page.locator(".jp-OutputArea-output .js-plotly-plot").first
    plot.scroll_into_view_if_needed()
    # the complex's vertices and the points not asked are drawn on demand: show them from the legend
    for name in ("vertices", "unclassified"):
        item = plot.locator("g.legend g.traces").filter(has_text=LABELS[name])
        item.locator("rect.legendtoggle").click()
        page.wait_for_function(f"() => {PLOT}.data[{T[name]}].visible === true", timeout=10_000)
    page.wait_for_timeout(500)  # the new traces' first frames
    wanted = {T[name] for name in CLICKABLE}
    k.run("import numpy as np")
    # candidates: legal points (inside the complex) on the triangle's outer edge, not the current one
    edge = k.value("""[[n, i, w.tolist()] for n, W in (("vertices", v._vertex_w), ("unclassified", v._sample_w["unclassified"]),
                      ("legal", v._sample_w["legal"])) for i, w in enumerate(W)
                     if w.min() < 1e-9 and w.max() < 1 - 1e-9 and fam.complex.contains(w[None])[0]
                     and not np.allclose(w, fam.current)][:400:7]""")
    assert len(edge) >= 5, f"only {len(edge)} legal points on the outer edge to click"
    E = np.array(k.value("v._E.tolist()"))
    screen = page.evaluate(PROJECT, [(np.array(w) @ E).tolist() for _, _, w in edge])

    # a point is picked under the pointer: that point or a neighbour a pixel away (the complex's
    # vertices are that dense there), never nothing; plotly's pick gave the outline (which takes
    # no hover or click) for about 40 % of them before the outline became the first trace
    to_weights = np.linalg.inv(np.vstack([E[:, :2].T, np.ones(3)]))
    tried = list(zip(screen, edge))[:12]
    seen, picked = [], []
    for (x, y), (_, _, w) in tried:
        h = _hover_at(page, x, y)
        seen.append(h and (h["curve"], round(float(np.linalg.norm(np.array(h["xyz"]) - np.array(w) @ E)), 4)))
        if h and h["curve"] in wanted and np.linalg.norm(np.array(h["xyz"]) - np.array(w) @ E) < 0.02:
            picked.append((x, y, to_weights @ np.array([h["xyz"][0], h["xyz"][1], 1.0])))
    assert len(picked) >= len(tried) - 1, (
        f"{len(tried) - len(picked)} of {len(tried)} outer-edge points pick nothing: {seen}"
    )
    on_edge = [p for p in picked if p[2].min() < 1e-9]
    assert on_edge, f"no point on the outer edge itself is picked: {seen}"
    x, y, want = on_edge[0]
    h = _hover_at(page, x, y)
    assert h and h["curve"] in wanted
    # a press that lasts a few frames, as a hand's click does (plotly's scene ignores a
    # down/up within one frame)
    page.mouse.down()
    page.evaluate(
        "() => new Promise((r) => { let n = 0; const f = () => (++n > 3 ? r() : requestAnimationFrame(f)); f(); })"
    )
    page.mouse.up()
    for _ in range(100):
        if np.allclose(k.value("fam.current.tolist()"), want, atol=1e-9):
            break
        page.wait_for_timeout(50)
    now = np.array(k.value("fam.current.tolist()"))
    np.testing.assert_allclose(now, want, atol=1e-9)  # the clicked point is the current drawing
    # the canvas (browser side) shows that drawing
    try:
        page.wait_for_function(
            f"(w) => {{ const c = {TUG}.sfw.current.weights; return c && w.every((v, i) => Math.abs(c[i] - v) < 1e-9); }}",
            arg=now.tolist(),
            timeout=20_000,
        )
    except Exception as e:  # say what the canvas holds (a view that never got its state shows no geometry)
        seen = page.evaluate(f"() => [Object.assign({{}}, {TUG}.dataset), Array.from({TUG}.sfw.current.weights || [])]")
        raise AssertionError(
            f"the canvas did not show the clicked drawing {now.tolist()}: its dataset and weights are {seen}"
        ) from e
    pts = np.array(page.evaluate(f"() => Array.from({TUG}.sfw.current.points)")).reshape(-1, 2)
    np.testing.assert_allclose(pts, np.array(k.value("fam.render(fam.current).points.tolist()")), atol=1e-6)
