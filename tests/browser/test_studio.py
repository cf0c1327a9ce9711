"""Studio in a real JupyterLab: the three widgets share one Family, so a change made in one shows
in the others (answers -> 3-D points, Build -> tug geometry and simplices, tug -> 3-D marker)."""

from __future__ import annotations

from sfwidgets.widgets.complex_view import T

PLOT = "document.querySelector('.jp-OutputArea-output .js-plotly-plot')"
CAR = "document.querySelector(\"[data-testid='sfw-carousel']\")"
TUG = "document.querySelector(\"[data-testid='sfw-tug']\")"


def test_studio_widgets_follow_each_other(lab, setup_code, tug_goal_code, tug_drag):
    page, k = lab.run_notebook(
        "studio.ipynb",
        [
            setup_code("hands", answers=200),
            "from sfwidgets.widgets import Studio\ns = Studio(fam)\ns",
        ],
    )
    car = lab.widget("sfw-carousel")
    lab.widget("sfw-tug")
    page.wait_for_function(f"() => {PLOT} && {PLOT}.data && {PLOT}.data.length === {len(T)}", timeout=60_000)
    assert k.value("s.carousel.family is s.canvas.family is s.view.family is fam") is True
    # before a build the canvas cannot tug and says why
    assert "Build" in page.locator("[data-testid='sfw-tug'] [data-testid='sfw-status']").inner_text()

    # answers in the carousel show as classified points in the 3-D view
    for legal in (True, False, True):
        n = int(car.get_attribute("data-answered"))
        car.get_by_role("button", name="Legal" if legal else "Illegal", exact=True).click()
        page.wait_for_function(f"() => {CAR}.dataset.answered === '{n + 1}'", polling="raf", timeout=20_000)
    status = k.value("[int((fam.sample_points()[2] == s).sum()) for s in (1, -1, 0)]")
    page.wait_for_function(
        f"(s) => {{ const d = {PLOT}.data; return d[{T['legal']}].x.length === s[0]"
        f" && d[{T['illegal']}].x.length === s[1] && d[{T['unclassified']}].x.length === s[2]; }}",
        arg=status,
        timeout=20_000,
    )

    # Build in the carousel: the canvas gets the geometry, the view the simplices
    car.get_by_role("button", name="Build", exact=True).click()
    page.wait_for_function(f"() => {TUG}.dataset.geometryVersion === '1'", timeout=60_000)
    faces = k.value("int(fam.complex.counts_by_dim().get(2, 0))")
    assert faces > 0
    page.wait_for_function(f"(f) => {PLOT}.data[{T['triangles']}].i.length === f", arg=faces, timeout=20_000)

    # a tug in the canvas moves the view's current marker to Python's new current point
    k.run(tug_goal_code)
    k.run("w0, p, P0, goal = tug_goal(top_simplices(1, 9)[0])")
    page.wait_for_function(f"() => {TUG}.dataset.sentSeq === {TUG}.dataset.echoSeq", timeout=20_000)
    page.locator("[data-testid='sfw-tug']").scroll_into_view_if_needed()
    tug_drag(page, k.value("P0.tolist()"), k.value("goal.tolist()"), steps=10, synced=True)
    assert k.value("bool(np.abs(fam.current - w0).sum() > 1e-6 and fam.complex.contains(fam.current[None])[0])")
    want = k.value("[c[0] for c in s.view._xyz(fam.current)]")
    page.wait_for_function(
        f"(w) => {{ const c = {PLOT}.data[{T['current']}]; return Math.abs(c.x[0] - w[0]) + Math.abs(c.y[0] - w[1])"
        f" + Math.abs(c.z[0] - w[2]) < 1e-9; }}",
        arg=want,
        timeout=20_000,
    )
