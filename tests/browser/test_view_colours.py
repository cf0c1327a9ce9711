"""The 3-D view as a newcomer sees it (issue #16): the legal region of a 3-drawing family shows
its legend colour on screen (no vertex markers over the fill), the legend lists only what is
there, and resetting the camera returns to the first view."""

from __future__ import annotations

import math

import pytest

from sfwidgets.widgets.complex_view import COLORS, LABELS, T

PLOT = "document.querySelector('.jp-OutputArea-output .js-plotly-plot')"

# a point of the complex with a legal disc around it (radius RHO in the view's units, edge 1:
# over 20 px on screen),
# made the current drawing so that its marker shows where it is on screen
INSIDE_CODE = """
from sfwidgets.widgets.complex_view import embedding
E = embedding(3)
M = np.vstack([E[:, :2].T, np.ones(3)])
RHO = 0.1
ang = np.linspace(0, 2 * np.pi, 36, endpoint=False)
def disc_is_legal(w, rho):
    q = (w @ E)[:2] + rho * np.column_stack([np.cos(ang), np.sin(ang)])
    W = np.linalg.solve(M, np.vstack([q.T, np.ones(len(q))])).T
    return bool((W > 0).all() and fam.complex.contains(W).all())
cands = fam.complex.points[np.random.default_rng(0).permutation(len(fam.complex.points))[:3000]]
inside = next(w for w in cands if disc_is_legal(w, RHO))
fam.current = inside
"""


def hex_rgb(color: str) -> list[int]:
    return [int(color[i : i + 2], 16) for i in (1, 3, 5)]


@pytest.mark.viewport(1280, 800)
def test_legal_region_shows_the_legend_colour(lab, setup_code):
    page, k = lab.run_notebook(
        "colours.ipynb",
        [
            setup_code("hands", answers=60, build=True) + INSIDE_CODE,
            "v = sf.ComplexView(fam, height=420)\nv",
        ],
    )
    lab.open_file_browser()
    page.wait_for_function(
        f"() => {PLOT} && {PLOT}.data && {PLOT}.data.length === {len(T)} && {PLOT}.data[{T['triangles']}].i.length > 0",
        timeout=60_000,
    )
    plot = page.locator(".jp-OutputArea-output .js-plotly-plot").first
    plot.scroll_into_view_if_needed()
    # the legend: what a 3-drawing family has, in words
    legend = page.locator(".jp-OutputArea-output .js-plotly-plot .legendtext").all_text_contents()
    assert LABELS["triangles"] in legend and LABELS["current"] in legend
    assert LABELS["tetrahedra"] not in legend
    has_points = k.value("bool((fam.complex.sizes == 1).any())")
    assert (LABELS["points"] in legend) == has_points
    # the current marker (orange) shows where `inside` is; around it the fill is the legend's green
    orange = hex_rgb(COLORS["current"])
    pbox, lbox = plot.bounding_box(), plot.locator(".legend").first.bounding_box()
    for _ in range(100):
        png = plot.screenshot()
        hit = lab.find_color(png, orange, tol=30, max_x=lbox["x"] - pbox["x"])  # not the legend's swatch
        if hit["n"] >= 10:
            break
        page.wait_for_timeout(200)
    assert hit["n"] >= 10, "the current-drawing marker is not on screen"

    r = 18  # pixels: outside the marker (a diamond about 26 px across), inside the legal disc
    ring = [(hit["x"] + r * math.cos(a / 12 * math.pi), hit["y"] + r * math.sin(a / 12 * math.pi)) for a in range(24)]
    seen = lab.pixels(png, ring)
    want = hex_rgb(COLORS["triangles"])
    off = [p for p in seen if max(abs(a - b) for a, b in zip(p, want)) > 12]
    assert not off, f"pixels in the legal region are {off[:5]}, not the legend's {COLORS['triangles']} {want}"


@pytest.mark.viewport(1280, 800)
def test_reset_camera_returns_to_the_first_view(lab, setup_code):
    page, k = lab.run_notebook(
        "camera.ipynb",
        [
            setup_code("hands", answers=40, build=True),
            "v = sf.ComplexView(fam, height=420)\nv",
        ],
    )
    page.wait_for_function(f"() => {PLOT} && {PLOT}.data && {PLOT}.data.length === {len(T)}", timeout=60_000)
    eye = f"() => {{ const e = {PLOT}._fullLayout.scene.camera.eye; return [e.x, e.y, e.z]; }}"
    first = page.evaluate(eye)
    assert first == pytest.approx([0.0, 0.0, 2.0])
    scene = page.locator(".jp-OutputArea-output .js-plotly-plot .gl-container canvas").first
    scene.scroll_into_view_if_needed()
    box = scene.bounding_box()
    cx, cy = box["x"] + box["width"] / 2, box["y"] + box["height"] / 2
    page.mouse.move(cx, cy)
    page.mouse.down()
    page.mouse.move(cx + 120, cy + 60, steps=8)
    page.mouse.up()
    page.wait_for_function(
        f"(f) => {{ const e = ({eye})(); return Math.abs(e[0] - f[0]) + Math.abs(e[1] - f[1])"
        " + Math.abs(e[2] - f[2]) > 0.1; }",
        arg=first,
        timeout=10_000,
    )
    plot = page.locator(".jp-OutputArea-output .js-plotly-plot").first
    plot.hover()
    # only the reset that goes back to the view the figure opened with
    assert plot.locator(".modebar-btn[data-title='Reset camera to default']").count() == 0
    plot.locator(".modebar-btn[data-title='Reset camera to last save']").click()
    page.wait_for_function(
        f"(f) => {{ const e = ({eye})(); return Math.abs(e[0] - f[0]) + Math.abs(e[1] - f[1])"
        " + Math.abs(e[2] - f[2]) < 1e-6; }",
        arg=first,
        timeout=10_000,
    )
