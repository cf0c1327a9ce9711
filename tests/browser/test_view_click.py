"""Clicking a point of the ComplexView's 3-D scene makes it the family's current point, and the
TugCanvas beside it shows that drawing (the card's "clicking a point in the 3D view makes it
the canvas's current drawing"), with a real mouse on plotly's WebGL scene in JupyterLab."""

from __future__ import annotations

import numpy as np

from sfwidgets.widgets.complex_view import T

PLOT = "document.querySelector('.jp-OutputArea-output .js-plotly-plot')"
TUG = "document.querySelector(\"[data-testid='sfw-tug']\")"
CLICKABLE = ("legal", "unclassified", "vertices")  # (a click on an illegal point is refused)
# Points away from the simplex's outer edges: once vertices or not-asked points are shown from the
# legend (they start hidden), plotly's pick on the outer edge gives the outline, drawn earlier, and
# the click selects nothing there (README, limitations; issue #16).


def _hover_at(page, x, y):
    """Move the mouse to (x, y); plotly's hover (after its next frames) or None."""
    page.evaluate("() => { window.__sfwHover = null; }")
    page.mouse.move(x, y)
    return page.evaluate("""() => new Promise((done) => {
        let frames = 0;
        const tick = () => (window.__sfwHover || ++frames > 4) ? done(window.__sfwHover) : requestAnimationFrame(tick);
        requestAnimationFrame(tick); })""")


def test_clicking_a_sample_point_sets_the_canvas_drawing(lab, setup_code):
    page, k = lab.run_notebook("click.ipynb", [
        setup_code("hands", answers=40, build=True),
        "from sfwidgets.widgets import ComplexView, TugCanvas\nv = ComplexView(fam, height=460)\nv",
        "t = TugCanvas(fam, size=300)\nt",
    ])
    page.wait_for_function(f"() => {PLOT} && {PLOT}.data && {PLOT}.data.length === 11", timeout=60_000)
    lab.widget("sfw-tug")
    page.evaluate(f"""() => {{ {PLOT}.on('plotly_hover', (e) => {{
        const p = e.points[0]; window.__sfwHover = {{ curve: p.curveNumber, point: p.pointNumber }}; }}); }}""")
    plot = page.locator(".jp-OutputArea-output .js-plotly-plot").first
    plot.scroll_into_view_if_needed()
    # the complex's vertices and the points not asked are drawn on demand: show them
    k.run(f"v.figure.data[{T['vertices']}].visible = True\nv.figure.data[{T['unclassified']}].visible = True")
    for name in ("vertices", "unclassified"):
        page.wait_for_function(f"() => {PLOT}.data[{T[name]}].visible === true", timeout=10_000)
    box = plot.bounding_box()
    wanted = {T[name] for name in CLICKABLE}

    def weights_of(h):
        name = next(n for n in CLICKABLE if T[n] == h["curve"])
        expr = f"v._vertex_w[{h['point']}]" if name == "vertices" else f"v._sample_w[{name!r}][{h['point']}]"
        return k.value(f"[{expr}.tolist(), bool(fam.complex.contains({expr}[None])[0])]")

    hit = None
    for fy in np.linspace(0.15, 0.85, 12):
        for fx in np.linspace(0.15, 0.85, 16):
            x, y = box["x"] + fx * box["width"], box["y"] + fy * box["height"]
            h = _hover_at(page, x, y)
            if h and h["curve"] in wanted:
                want, inside = weights_of(h)
                if inside and min(want) > 0.02 and not np.allclose(want, k.value("fam.current.tolist()")):
                    hit = (x, y, want)
                    break
        if hit:
            break
    assert hit, "no legal point (inside the complex) found under the pointer in a 16 x 12 scan of the scene"
    x, y, want = hit
    # a press that lasts a few frames, as a hand's click does (plotly's scene ignores a
    # down/up within one frame)
    page.mouse.down()
    page.evaluate("() => new Promise((r) => { let n = 0; const f = () => (++n > 3 ? r() : requestAnimationFrame(f)); f(); })")
    page.mouse.up()
    for _ in range(100):
        if np.allclose(k.value("fam.current.tolist()"), want, atol=1e-12):
            break
        page.wait_for_timeout(50)
    now = np.array(k.value("fam.current.tolist()"))
    np.testing.assert_allclose(now, want, atol=1e-12)  # the clicked point is the current drawing
    # the canvas (browser side) shows that drawing
    try:
        page.wait_for_function(
            f"(w) => {{ const c = {TUG}.sfw.current.weights; return c && w.every((v, i) => Math.abs(c[i] - v) < 1e-9); }}",
            arg=now.tolist(), timeout=20_000)
    except Exception as e:  # say what the canvas holds (a view that never got its state shows no geometry)
        seen = page.evaluate(f"() => [Object.assign({{}}, {TUG}.dataset), Array.from({TUG}.sfw.current.weights || [])]")
        raise AssertionError(f"the canvas did not show the clicked drawing {now.tolist()}: its dataset and "
                             f"weights are {seen}") from e
    pts = np.array(page.evaluate(f"() => Array.from({TUG}.sfw.current.points)")).reshape(-1, 2)
    np.testing.assert_allclose(pts, np.array(k.value("fam.render(fam.current).points.tolist()")), atol=1e-6)
