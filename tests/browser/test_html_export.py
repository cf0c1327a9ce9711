"""Studio.to_html(): the exported page renders offline in a real browser and the tug canvas drags.

No Jupyter server here: the page is a file:// URL, and any request other than the file itself
and the blob: URLs of the widgets' own modules fails the test.
"""

from __future__ import annotations

import json
import re

import numpy as np
import pytest

import sfwidgets as sf
from sfwidgets.widgets.complex_view import LABELS, T
from sfwidgets.widgets.html_export import STATE_MIME, to_html

pytestmark = pytest.mark.browser

TUG = "document.querySelector(\"[data-testid='sfw-tug']\")"


def reachable_goal(fam):
    """A point of the current drawing and where it is halfway along a legal morph to a sample."""
    P = fam.render(fam.current).points
    for w in fam.sample(20, seed=3):
        try:
            path = fam.morph(fam.current, w, steps=21)
        except ValueError:  # in another component: no legal morph
            continue
        mid = fam.render(path[10]).points
        d = np.linalg.norm(mid - P, axis=1)
        if d.max() > 0.02 * np.ptp(fam.example_points):
            p = int(np.argmax(d))
            return p, mid[p]
    raise AssertionError("no sample far enough from the current drawing")


@pytest.fixture(scope="module")
def exported(tmp_path_factory):
    ex = sf.examples.load("hands")
    fam = sf.Family(ex.drawings, oracle=ex.oracle)
    fam.classify_with(budget=60)
    fam.build()
    studio = sf.Studio(fam)
    path = tmp_path_factory.mktemp("export") / "studio.html"
    text = studio.to_html(path, title="hands studio")
    return fam, studio, path, text


def test_the_file_holds_the_standard_state_and_no_remote_reference(exported):
    fam, studio, path, text = exported
    assert path.read_text(encoding="utf-8") == text
    state = json.loads(re.search(rf'<script type="{re.escape(STATE_MIME)}">(.*?)</script>', text, re.S).group(1))[
        "state"
    ]
    assert studio.model_id in state
    names = {entry["model_name"] for entry in state.values()}
    assert {"GridBoxModel", "AnyModel", "LayoutModel"} <= names
    figure = next(e["state"] for e in state.values() if "_widget_data" in e["state"])
    kinds = {t.get("name"): t for t in figure["_widget_data"]}
    assert kinds[LABELS["triangles"]]["type"] == "mesh3d" and kinds[LABELS["triangles"]].get(
        "i"
    )  # the current complex, not the first empty sync
    # JSON strings carry "<" as \u003c, so every literal tag is page markup: none loads anything
    assert not re.search(r"<(script|link|img|iframe)\b[^>]*\b(src|href)=", text)


def test_the_page_renders_offline_and_tugging_works(browser, exported, tug_drag):
    fam, studio, path, _ = exported
    page = browser.new_page(viewport={"width": 1400, "height": 1000})
    errors, requests = [], []
    page.on("pageerror", lambda e: errors.append(str(e)))
    page.on("console", lambda m: errors.append(m.text) if m.type == "error" else None)
    page.on("request", lambda r: requests.append(r.url))
    try:
        page.goto(path.as_uri())
        page.wait_for_function(
            "() => document.documentElement.dataset.sfwRendered === '1'"
            " || document.documentElement.dataset.sfwError !== undefined",
            timeout=60_000,
        )
        assert page.evaluate("() => document.documentElement.dataset.sfwError") is None
        # all three widgets are on the page: carousel buttons, the plotly scene, the tug canvas
        page.get_by_role("button", name="Legal", exact=True).wait_for(timeout=30_000)
        page.wait_for_function(
            "() => { const gd = document.querySelector('.js-plotly-plot');"
            " return gd && gd.data && gd.data.some((t) => t.type === 'mesh3d' && t.i && t.i.length); }",
            timeout=60_000,
        )
        page.wait_for_function(f"() => {TUG} && {TUG}.dataset.ready === '1' && {TUG}.sfw.state", timeout=30_000)

        before = np.array(page.evaluate(f"() => Array.from({TUG}.sfw.current.weights)"))
        np.testing.assert_allclose(before, fam.current, atol=1e-12)
        pts = np.array(page.evaluate(f"() => Array.from({TUG}.sfw.current.points)")).reshape(-1, 2)
        p, goal = reachable_goal(fam)
        after, moved = tug_drag(page, pts[p], goal, steps=15)
        assert not np.allclose(after, before)
        assert fam.complex.contains(after[None], tol=1e-9)[0]  # the browser's tug stayed legal
        assert np.linalg.norm(moved[p] - goal) < np.linalg.norm(pts[p] - goal)
        # the 3-D view's current marker follows the drag, as Python would move it
        want = (after @ studio.view._E).tolist()
        page.wait_for_function(
            f"(w) => {{ const c = document.querySelector('.js-plotly-plot').data[{T['current']}];"
            " return Math.abs(c.x[0] - w[0]) + Math.abs(c.y[0] - w[1]) + Math.abs(c.z[0] - w[2]) < 1e-6; }",
            arg=want,
            timeout=10_000,
        )
        # what needs Python is marked so, with the reason on hover and on click
        car = page.locator("[data-testid='sfw-carousel']")
        for name in ("Legal", "Illegal", "Undo", "Build"):
            b = car.get_by_role("button", name=name, exact=True)
            assert b.get_attribute("aria-disabled") == "true"
            assert "Needs a running Jupyter kernel" in b.get_attribute("title")
        answered = car.get_attribute("data-answered")
        car.get_by_role("button", name="Build", exact=True).click(force=True)  # aria-disabled: a click still lands
        status = car.locator("[data-testid='sfw-status']")
        assert "Needs a running Jupyter kernel" in status.inner_text() and "Building" not in status.inner_text()
        car.get_by_role("button", name="Legal", exact=True).click(force=True)
        assert car.get_attribute("data-answered") == answered and car.locator(".sfw-sent").count() == 0
        tug = page.locator("[data-testid='sfw-tug']")
        tug.get_by_role("button", name="Sample", exact=True).click(force=True)
        assert "Needs a running Jupyter kernel" in tug.locator("[data-testid='sfw-status']").inner_text()
    finally:
        page.close()
    assert not errors, errors[:5]
    outside = [u for u in requests if not (u.startswith("blob:") or u == path.as_uri())]
    assert not outside, outside[:5]


def test_bad_targets_are_refused(tmp_path):
    with pytest.raises(TypeError, match="exports an ipywidgets widget"):
        to_html(object())
    ex = sf.examples.load("hands")
    studio = sf.Studio(sf.Family(ex.drawings))
    with pytest.raises(OSError, match="could not write the HTML export"):
        studio.to_html(tmp_path / "missing" / "x.html")


@pytest.mark.slow  # builds and exports a second family (Studio.to_html: 20-40 s on 2 loaded cores)
def test_an_intrinsic_export_is_as_small_as_a_linear_one_and_tugs_offline(browser, exported, tmp_path, tug_drag):
    """Issue #20 item 13: the page held every mesh vertex's rendered image (36.5 MB for hands);
    it now holds the example parameters and the offline page renders them (js/intrinsic_map.js)."""
    _, _, _, linear_text = exported
    ex = sf.examples.load("hands")
    fam = sf.Family(ex.drawings, rendering="intrinsic", oracle=ex.oracle)
    fam.classify_with(budget=60)
    fam.build()
    path = tmp_path / "intrinsic.html"
    text = sf.Studio(fam).to_html(path)
    print(f"export: intrinsic {len(text) / 1e6:.2f} MB, linear {len(linear_text) / 1e6:.2f} MB")
    assert len(text) < 1.3 * len(linear_text)
    page = browser.new_page(viewport={"width": 1400, "height": 1000})
    errors = []
    page.on("pageerror", lambda e: errors.append(str(e)))
    try:
        page.goto(path.as_uri())
        page.wait_for_function(f"() => {TUG} && {TUG}.dataset.ready === '1' && {TUG}.sfw.state", timeout=60_000)
        pts = np.array(page.evaluate(f"() => Array.from({TUG}.sfw.current.points)")).reshape(-1, 2)
        np.testing.assert_allclose(pts, fam.render(fam.current).points, atol=1e-9)  # rendered in the page
        before = np.array(page.evaluate(f"() => Array.from({TUG}.sfw.current.weights)"))
        p, goal = reachable_goal(fam)
        after, moved = tug_drag(page, pts[p], goal, steps=10)
        assert not np.allclose(after, before)
        assert fam.complex.contains(after[None], tol=1e-9)[0]
        assert np.linalg.norm(moved[p] - goal) < np.linalg.norm(pts[p] - goal)
    finally:
        page.close()
    assert not errors, errors[:5]
