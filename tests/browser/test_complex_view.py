"""ComplexView in a real JupyterLab: plotly traces per simplex dimension after a build, point traces
after answers, and the current-point marker following a tug in the TugCanvas."""

from __future__ import annotations

from sfwidgets.widgets.complex_view import TRACES, T

PLOT = "document.querySelector('.jp-OutputArea-output .js-plotly-plot')"
TUG = "document.querySelector(\"[data-testid='sfw-tug']\")"


def _traces(page):
    return page.evaluate(f"""() => {PLOT}.data.map(t => ({{
        type: t.type, name: t.name, n: (t.x || []).length, faces: (t.i || []).length,
        mode: t.mode || null, x: t.x ? Array.from(t.x).slice(0, 1) : [], y: t.y ? Array.from(t.y).slice(0, 1) : [],
        z: t.z ? Array.from(t.z).slice(0, 1) : [] }}))""")


def test_traces_per_dimension_updates_and_marker_after_tug(lab, setup_code, tug_goal_code, tug_drag):
    page, k = lab.run_notebook(
        "view.ipynb",
        [
            setup_code("flowers", answers=60, build=True),
            "from sfwidgets.widgets import ComplexView, TugCanvas\nv = ComplexView(fam)\nv",
        ],
    )
    page.locator(".jp-OutputArea-output .js-plotly-plot").first.wait_for(timeout=60_000)
    page.wait_for_function(f"() => {PLOT} && {PLOT}.data && {PLOT}.data.length === {len(TRACES)}", timeout=60_000)
    # the canvas once the view has rendered, as a person runs cells: anywidget 0.11 gives a widget's
    # front end 2 s to load and then drops every update it is sent (README, Limitations); the
    # 32,000-tetrahedron view rendering in software WebGL can hold the page that long under load
    lab.append_cell("t = TugCanvas(fam, size=360)\nt")
    k.run("import numpy as np\nfrom sfwidgets.widgets.complex_view import boundary_faces")
    counts = k.value("{str(d): n for d, n in fam.complex.counts_by_dim().items()}")
    assert counts.get("3", 0) > 0, counts  # the flowers complex has tetrahedra
    tr = dict(zip(TRACES, _traces(page)))
    # one trace per dimension, of the right kind
    outer = k.value(f"len(v.figure.data[{T['tetrahedra']}].i)")  # the solid's outer faces
    assert tr["tetrahedra"]["type"] == "mesh3d" and tr["tetrahedra"]["faces"] == outer > 0
    assert tr["triangles"]["type"] == "mesh3d" and tr["triangles"]["faces"] == counts.get("2", 0)
    assert tr["edges"]["type"] == "scatter3d" and tr["edges"]["mode"] == "lines"
    assert tr["edges"]["n"] == 3 * counts.get("1", 0)  # two ends and a gap per edge
    assert tr["points"]["type"] == "scatter3d" and tr["points"]["n"] == counts.get("0", 0)
    for name in ("legal", "illegal", "unclassified", "current"):
        assert tr[name]["type"] == "scatter3d" and tr[name]["mode"] == "markers"
    status = k.value("[int((fam.sample_points()[2] == s).sum()) for s in (1, -1, 0)]")
    assert [tr["legal"]["n"], tr["illegal"]["n"], tr["unclassified"]["n"]] == status
    # the example drawings label the corners
    assert page.evaluate(f"() => {PLOT}.data[{T['examples']}].text.length") == 4
    # the scene is WebGL-rendered (a canvas in the plot)
    assert page.locator(".jp-OutputArea-output .js-plotly-plot .gl-container canvas").count() >= 1

    # answers update the point traces in place (no rebuild of the figure)
    page.evaluate(f"() => {{ {PLOT}.__sfwMark = 1; }}")
    k.run("for q in fam.upcoming(3):\n    fam.answer(q.id, False)")
    status = k.value("[int((fam.sample_points()[2] == s).sum()) for s in (1, -1, 0)]")
    page.wait_for_function(
        f"(s) => {{ const d = {PLOT}.data; return d[{T['legal']}].x.length === s[0]"
        f" && d[{T['illegal']}].x.length === s[1] && d[{T['unclassified']}].x.length === s[2]; }}",
        arg=status,
        timeout=20_000,
    )
    assert page.evaluate(f"() => {PLOT}.__sfwMark") == 1  # same plot element

    # a build updates the simplex traces
    k.run("fam.classify_with(budget=60)\nfam.build()")
    outer = k.value("len(boundary_faces(fam.complex.simplex_array[fam.complex.sizes == 4, :4]))")
    page.wait_for_function(f"(f) => {PLOT}.data[{T['tetrahedra']}].i.length === f", arg=outer, timeout=20_000)

    # a tug in the TugCanvas moves the current-point marker of the 3-D view
    tug = lab.widget("sfw-tug")
    page.wait_for_function(
        f"() => {TUG}.dataset.geometryVersion === '{k.value('fam.complex_version')}'", timeout=20_000
    )
    k.run(tug_goal_code)  # defines top_simplices() and tug_goal()
    k.run("w0, p, P0, goal = tug_goal(top_simplices(1, 9)[0])")
    assert k.value("float(np.linalg.norm(goal - P0) / np.ptp(fam.example_points))") > 0.005
    page.wait_for_function(f"() => {TUG}.dataset.sentSeq === {TUG}.dataset.echoSeq", timeout=20_000)
    page.wait_for_function(
        f"(w) => {{ const c = {PLOT}.data[{T['current']}]; return Math.abs(c.x[0] - w[0]) < 1e-9; }}",
        arg=k.value("[c[0] for c in v._xyz(fam.current)]"),
        timeout=20_000,
    )
    before = _traces(page)[T["current"]]
    tug.scroll_into_view_if_needed()
    tug_drag(page, k.value("P0.tolist()"), k.value("goal.tolist()"), synced=True)
    assert k.value("bool(np.abs(fam.current - w0).sum() > 1e-6)") is True
    want = k.value("[c[0] for c in v._xyz(fam.current)]")
    page.wait_for_function(
        f"(w) => {{ const c = {PLOT}.data[{T['current']}]; return Math.abs(c.x[0] - w[0]) + Math.abs(c.y[0] - w[1])"
        f" + Math.abs(c.z[0] - w[2]) < 1e-9; }}",
        arg=want,
        timeout=20_000,
    )
    after = _traces(page)[T["current"]]
    assert (after["x"], after["y"], after["z"]) != (before["x"], before["y"], before["z"])
