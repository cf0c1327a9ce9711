"""TugCanvas in a real JupyterLab: drags move the kernel's Family inside the complex, the JS tug
matches Python's `family.tug`, and Sample / Morph / Reset work."""

from __future__ import annotations

ROOT = "document.querySelector(\"[data-testid='sfw-tug']\")"
SYNCED = f"() => {{ const r = {ROOT}; return r.dataset.sentSeq === r.dataset.echoSeq; }}"


def _wait_synced(page, after: int) -> None:
    """Wait until this view has sent more than `after` updates and Python has echoed the last."""
    page.wait_for_function(
        f"() => {{ const r = {ROOT}; return Number(r.dataset.sentSeq) > {after}"
        f" && r.dataset.sentSeq === r.dataset.echoSeq; }}",
        polling="raf",
        timeout=20_000,
    )


def _sent(page) -> int:
    return int(page.evaluate(f"() => {ROOT}.dataset.sentSeq"))


def _screen(page, xy):
    return page.evaluate(f"([x, y]) => {ROOT}.sfw.toScreen(x, y)", list(xy))


def _drag(page, start, end, steps=12):
    page.mouse.move(*start)
    page.mouse.down()
    page.mouse.move(*end, steps=steps)
    page.mouse.up()


def test_tug_drag_js_equals_python_and_buttons(lab, setup_code, tug_goal_code):
    page, k = lab.run_notebook(
        "tug.ipynb",
        [
            setup_code("hands", answers=200, build=True),
            "from sfwidgets.widgets import TugCanvas\nt = TugCanvas(fam)\nt",
        ],
    )
    w = lab.widget("sfw-tug")
    page.wait_for_function(f"() => {ROOT}.dataset.geometryVersion !== undefined", timeout=20_000)
    k.run(tug_goal_code)  # defines top_centroids() and tug_goal()
    k.run("w0, p, P0, goal = tug_goal(top_simplices(1, 9)[0])")  # the drag goal of part 2
    page.wait_for_function(  # the canvas shows the new current drawing
        f"(w) => {{ const a = ({ROOT}.dataset.weights || '').split(',').map(Number);"
        " return a.length === w.length && a.every((x, i) => x === w[i]); }",
        arg=k.value("fam.current.tolist()"),
        timeout=20_000,
    )
    k.run("""
from sfwidgets.ops.tugging import tug_state
cx = fam.complex
""")

    # ---- 1) the browser's tug_math, on the geometry it decoded from the binary buffers, equals
    # Python's family.tug to 1e-9 on the same start weights (made in Python), points and targets.
    cases = k.value("""(lambda rng: [
        (lambda w, p, tgt: dict(w=w.tolist(), p=int(p), target=tgt.tolist(),
            start=[int(s) for s in [tug_state(fam.space, w)[0]]] + [tug_state(fam.space, w)[1].tolist()],
            expect=fam.tug(w, int(p), tgt).tolist(), blocked=bool(fam.tug_result(w, int(p), tgt).blocked)))(
            w, p, fam.render(w).points[p] + rng.normal(scale=s, size=2))
        for w, p, s in zip(top_centroids(8, 3), rng.integers(0, fam.template.n_points, 8),
                           [2, 5, 10, 20, 40, 80, 300, 1000])])(np.random.default_rng(7))""")
    assert any(c["blocked"] for c in cases) and not all(c["blocked"] for c in cases)
    got = page.evaluate(
        f"""(cases) => {{
        const r = {ROOT}; const m = r.sfw.tugMath; const st = r.sfw.state;
        return cases.map(c => {{
            const out = m.tugStep(st, {{simplex: c.start[0], local: c.start[1]}}, c.p, c.target);
            const loc = m.locate(st, c.w, 1e-9);
            const own = m.tugStep(st, loc, c.p, c.target);
            return [Array.from(out.weights), out.blocked, Array.from(own.weights)];
        }});
    }}""",
        cases,
    )
    for c, (wj, blocked, own) in zip(cases, got):
        assert max(abs(a - b) for a, b in zip(wj, c["expect"])) <= 1e-9, (c, wj)
        assert blocked == c["blocked"]
        # starting from the browser's own point location gives the same drawing weights too
        assert max(abs(a - b) for a, b in zip(own, c["expect"])) <= 1e-6

    # ---- 2) a real drag: press on a point, drag it toward where it is in another example
    P0, goal = k.value("P0.tolist()"), k.value("goal.tolist()")
    before = _sent(page)
    _drag(page, _screen(page, P0), _screen(page, goal), steps=15)
    _wait_synced(page, before)
    grabbed = int(w.get_attribute("data-drag-point"))
    assert k.value(f"bool(np.allclose(fam.render(w0).points[{grabbed}], P0))")  # same spot as p
    res = k.value(f"""dict(moved=float(np.abs(fam.current - w0).sum()),
        inside=bool(cx.contains(fam.current[None])[0]),
        d0=float(np.linalg.norm(P0 - goal)), d1=float(np.linalg.norm(fam.render(fam.current).points[{grabbed}] - goal)))""")
    assert res["moved"] > 1e-6, res
    assert res["inside"], res
    assert res["d1"] < 0.8 * res["d0"], res  # the handle came toward the pointer
    # the browser shows what Python holds
    shown = [float(x) for x in w.get_attribute("data-weights").split(",")]
    assert shown == k.value("fam.current.tolist()")  # float64 through the codec, bit for bit

    # ---- 3) drag far outside the family: held back at the boundary, shown, still inside
    P1 = k.value(f"fam.render(fam.current).points[{grabbed}].tolist()")
    start = _screen(page, P1)
    before = _sent(page)
    page.mouse.move(*start)
    page.mouse.down()
    page.mouse.move(start[0] + 600, start[1] + 500, steps=10)
    page.wait_for_function(f"() => {ROOT}.dataset.blocked === '1'", polling="raf", timeout=10_000)
    assert page.locator("[data-testid='sfw-blocked']").is_visible()
    page.mouse.up()
    _wait_synced(page, before)
    assert k.value("bool(cx.contains(fam.current[None])[0])") is True

    # ---- 4) Sample, Reset and Morph (with play to the end)
    def click_and_wait_weights(name):
        old = w.get_attribute("data-weights")
        w.get_by_role("button", name=name, exact=True).click()
        page.wait_for_function(f"(old) => {ROOT}.dataset.weights !== old", arg=old, polling="raf", timeout=20_000)

    click_and_wait_weights("Sample")
    assert k.value("bool(cx.contains(fam.current[None])[0])") is True
    w.get_by_label("Reset to").select_option("1")
    click_and_wait_weights("Reset")
    assert k.value("fam.current.tolist()") == k.value("t._example_weights(1).tolist()")
    # morph to a sampled drawing (one that a legal morph reaches) and play it to the end
    w.get_by_label("Morph to").select_option("sample")
    w.get_by_role("button", name="Morph", exact=True).click()
    page.wait_for_function(f"() => {ROOT}.dataset.morphSteps !== undefined", timeout=20_000)
    steps = int(w.get_attribute("data-morph-steps"))
    page.wait_for_function(
        f"() => {{ const r = {ROOT}; return r.dataset.playing === '0' && r.dataset.morphIndex === '{steps - 1}'"
        f" && r.dataset.sentSeq === r.dataset.echoSeq; }}",
        polling="raf",
        timeout=30_000,
    )
    k.run("from sfwidgets.widgets.serialize import array_from_json\npath = array_from_json(t.morph_path['weights'])")
    assert k.value("bool(np.abs(fam.current - path[-1]).max() < 1e-12)") is True
    assert k.value("bool(np.abs(path[0] - t._example_weights(1)).max() < 1e-9)") is True
    assert k.value("bool(cx.contains(path).all())") is True
    # scrub back to the middle of the morph
    scrub = w.get_by_label("Morph position")
    before = _sent(page)
    scrub.fill(str(steps // 2))
    _wait_synced(page, before)
    mid = k.value(f"path[{steps // 2}].tolist()")
    assert max(abs(a - b) for a, b in zip(k.value("fam.current.tolist()"), mid)) < 1e-12


def test_intrinsic_tug_renders_in_the_browser_and_equals_python(lab):
    """An intrinsic family's canvas gets the example parameters, not every vertex's image: the
    browser renders (js/intrinsic_map.js) and its tug equals Python's to 1e-9; a drag moves it."""
    page, k = lab.run_notebook(
        "tug_intrinsic.ipynb",
        [
            """
import numpy as np
import sfwidgets as sf
from sfwidgets.family import Family
from sfwidgets.ops.tugging import tug_state
ex = sf.examples.load("hands")
fam = Family(ex.drawings, rendering="intrinsic", oracle=ex.oracle)
fam.classify_with(budget=80)
fam.build()
""",
            "from sfwidgets.widgets import TugCanvas\nt = TugCanvas(fam)\nt",
        ],
    )
    w = lab.widget("sfw-tug")
    page.wait_for_function(f"() => {ROOT}.dataset.geometryVersion !== undefined", timeout=20_000)
    assert k.value("t.geometry['basis'] is None and t.geometry['rendering']['name'] == 'intrinsic'") is True
    cases = k.value("""(lambda rng: [
        (lambda w, p, tgt: dict(w=w.tolist(), p=int(p), target=tgt.tolist(),
            start=[int(tug_state(fam.space, w)[0]), tug_state(fam.space, w)[1].tolist()],
            expect=fam.tug(w, int(p), tgt).tolist()))(
            w, p, fam.render(w).points[p] + rng.normal(scale=s, size=2))
        for w, p, s in zip(fam.sample(6, seed=4), rng.integers(0, fam.template.n_points, 6), [2, 5, 10, 20, 40, 300])
    ])(np.random.default_rng(3))""")
    got = page.evaluate(
        f"""(cases) => {{
        const m = {ROOT}.sfw.tugMath; const st = {ROOT}.sfw.state;
        return cases.map(c => Array.from(m.tugStep(st, {{simplex: c.start[0], local: c.start[1]}}, c.p, c.target).weights));
    }}""",
        cases,
    )
    for c, wj in zip(cases, got):
        assert max(abs(a - b) for a, b in zip(wj, c["expect"])) <= 1e-9, (c, wj)
    # a real drag: the kernel's family follows, inside the complex
    pts = [float(x) for x in page.evaluate(f"() => Array.from({ROOT}.sfw.current.points)")]
    p = 40
    start = _screen(page, pts[2 * p : 2 * p + 2])
    before = _sent(page)
    w0 = k.value("fam.current.tolist()")
    _drag(page, start, (start[0] + 40, start[1] - 30), steps=10)
    _wait_synced(page, before)
    assert k.value(f"float(np.abs(fam.current - np.array({w0})).sum())") > 1e-6
    assert k.value("bool(fam.complex.contains(fam.current[None])[0])") is True
    step_ms = page.evaluate(f"() => {ROOT}.sfw.stats.step.slice()")
    handles_ms = float(w.get_attribute("data-handles-ms"))  # the press rendered the point at every vertex
    assert step_ms and handles_ms > 0
    print(
        f"intrinsic: handles at the press {handles_ms} ms; tug step median {sorted(step_ms)[len(step_ms) // 2]:.2f}"
        f" ms, max {max(step_ms):.2f} ms over {len(step_ms)} frames"
    )
