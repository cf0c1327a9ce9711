"""The built documentation site in Chromium with the network blocked: the index, a notebook page
and an API page open from file:// with no request leaving the machine, and on the notebook page
the studio renders from its saved widget state and its tug canvas drags.

Every request that is not file://, blob: or data: is aborted and recorded (the test fails on
any). Screenshots at 1280x800 go to build/screenshots/docs-*.png.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

pytestmark = [pytest.mark.browser, pytest.mark.slow]

SHOTS = Path(__file__).resolve().parents[2] / "build" / "screenshots"
LOCAL = ("file://", "blob:", "data:")
# pydata-sphinx-theme logs this on a first visit, before any mode is stored (not an error of ours)
THEME_NOISE = ("Got invalid theme mode",)
TUG = "document.querySelector(\"[data-testid='sfw-tug']\")"


@pytest.fixture
def offline(browser):
    """A 1280x800 page whose requests off the machine are aborted; yields (page, blocked, errors)."""
    ctx = browser.new_context(viewport={"width": 1280, "height": 800})
    blocked: list[str] = []
    errors: list[str] = []

    def route(r):
        if r.request.url.startswith(LOCAL):
            r.continue_()
        else:
            blocked.append(r.request.url)
            r.abort()

    ctx.route("**/*", route)
    page = ctx.new_page()
    page.on("pageerror", lambda e: errors.append(str(e)))
    page.on(
        "console", lambda m: errors.append(m.text) if m.type == "error" and not m.text.startswith(THEME_NOISE) else None
    )
    try:
        yield page, blocked, errors
    finally:
        ctx.close()
    assert not blocked, f"requests left the machine: {blocked[:5]}"
    assert not errors, f"page errors: {errors[:5]}"


def shot(page, name: str) -> None:
    SHOTS.mkdir(parents=True, exist_ok=True)
    page.screenshot(path=str(SHOTS / f"docs-{name}.png"))


def test_index_and_api_page_offline(offline, docs_site):
    page, blocked, errors = offline
    page.goto((docs_site / "index.html").as_uri())
    page.get_by_role("heading", name="sfwidgets", exact=True).wait_for()
    # the figure is drawn (a broken image has no natural width)
    assert page.evaluate("() => [...document.images].every((i) => i.complete && i.naturalWidth > 0)")
    for link in ("Getting started", "Notebooks", "Gallery", "API reference", "Benchmarks"):
        assert page.get_by_role("link", name=link, exact=True).first.is_visible(), link
    shot(page, "index")

    page.goto((docs_site / "api" / "family.html").as_uri())
    page.locator("[id='sfwidgets.family.Family']").wait_for()
    page.locator("[id='sfwidgets.family.Family.sample']").wait_for(state="attached")
    shot(page, "api-family")
    # the signature links to the documented Drawing on another layer's page
    href = page.locator("[id='sfwidgets.family.Family'] a.reference").first.get_attribute("href")
    assert "geometry.html#sfwidgets.geometry.drawing.Drawing" in href


def test_notebook_page_renders_math_figures_and_a_working_studio(offline, docs_site, tug_drag):
    page, blocked, errors = offline
    page.goto((docs_site / "notebooks" / "fig1-hands.html").as_uri())
    page.wait_for_function("() => document.querySelectorAll('mjx-container').length > 0", timeout=30_000)
    assert (
        page.evaluate(
            "() => [...document.querySelectorAll('.cell_output img')].filter((i) => i.naturalWidth > 0).length"
        )
        >= 3
    )

    page.goto((docs_site / "notebooks" / "studio.html").as_uri())
    page.wait_for_function(
        "() => document.documentElement.dataset.sfwRendered === '1'"
        " || document.documentElement.dataset.sfwError !== undefined",
        timeout=60_000,
    )
    assert page.evaluate("() => document.documentElement.dataset.sfwError") is None
    page.get_by_role("button", name="Legal", exact=True).wait_for(timeout=30_000)
    page.wait_for_function(
        "() => { const gd = document.querySelector('.js-plotly-plot');"
        " return gd && gd.data && gd.data.some((t) => t.type === 'mesh3d' && t.i && t.i.length); }",
        timeout=60_000,
    )
    page.wait_for_function(f"() => {TUG} && {TUG}.dataset.ready === '1' && {TUG}.sfw.state", timeout=30_000)
    page.locator("[data-testid='sfw-tug']").scroll_into_view_if_needed()
    # the studio fits the page: the tug canvas is wholly inside the window's width
    box = page.locator("[data-testid='sfw-tug']").bounding_box()
    assert box["x"] >= 0 and box["x"] + box["width"] <= 1280

    # a point and a nearby target that a tug step moves toward (found with the page's own math)
    before = np.array(page.evaluate(f"() => Array.from({TUG}.sfw.current.weights)"))
    p, target = page.evaluate(f"""() => {{
        const s = {TUG}.sfw, w = Array.from(s.current.weights), P = s.current.points;
        const n = P.length / 2;
        let span = 0; for (let i = 0; i < n; i++) span = Math.max(span, Math.abs(P[2 * i] - P[0]), Math.abs(P[2 * i + 1] - P[1]));
        for (let i = 0; i < n; i += 7) for (const [dx, dy] of [[1, 0], [-1, 0], [0, 1], [0, -1]]) {{
            const t = [P[2 * i] + 0.08 * span * dx, P[2 * i + 1] + 0.08 * span * dy];
            const r = s.tugWhole(w, i, t);
            if (r && Math.hypot(r.points[2 * i] - P[2 * i], r.points[2 * i + 1] - P[2 * i + 1]) > 0.02 * span) return [i, t];
        }}
        return [null, null];
    }}""")
    assert p is not None, "no point of the current drawing can be tugged"
    pts = np.array(page.evaluate(f"() => Array.from({TUG}.sfw.current.points)")).reshape(-1, 2)
    after, moved = tug_drag(page, pts[p], target, steps=12)
    assert not np.allclose(after, before)
    assert after.min() >= -1e-9 and abs(after.sum() - 1) < 1e-9
    assert np.linalg.norm(moved[p] - target) < np.linalg.norm(pts[p] - target)
    shot(page, "notebook-studio")
