"""Every HTML file the main job writes opens with its widgets and no network (issue #16).

Runs the export step of the main job (``scripts/studio.sh --no-server``: the studio notebook
executed headless, build/studio.html and build/hands-studio.html written), then opens each
HTML file it wrote in Chromium with every request that is not the file itself, a data: or a
blob: URL (the widgets' own modules) aborted and recorded: none may be made, and every widget
view of the page must render (the plotly scene with the legal region, the tug canvas, the
carousel). Screenshots at 1280x800 go to build/screenshots/offline-<page>.png (the page's
top) and offline-<page>-view.png (its 3-D view).
"""

from __future__ import annotations

import os
import subprocess
import sys
import time
from pathlib import Path

import pytest

from sfwidgets.widgets.html_export import STATE_MIME, VIEW_MIME

REPO = Path(__file__).resolve().parents[2]
BUILD = REPO / "build"
SHOTS = BUILD / "screenshots"
LOCAL = ("file:", "data:", "blob:")


@pytest.fixture(scope="module")
def written():
    """The HTML files scripts/studio.sh --no-server writes (those it changed in this run)."""
    start = time.time() - 1
    env = dict(
        os.environ,
        VENV=sys.prefix,
        PYTHONHASHSEED="0",
        PYTHONPATH=os.pathsep.join([str(REPO), os.environ.get("PYTHONPATH", "")]).rstrip(os.pathsep),
    )
    run = subprocess.run(
        ["bash", str(REPO / "scripts" / "studio.sh"), "--no-server"],
        env=env,
        capture_output=True,
        text=True,
        timeout=900,
        check=False,
    )
    assert run.returncode == 0, f"studio.sh --no-server failed:\n{run.stdout[-2000:]}\n{run.stderr[-3000:]}"
    pages = sorted(p for p in BUILD.glob("**/*.html") if p.stat().st_mtime >= start)
    assert {p.name for p in pages} >= {"studio.html", "hands-studio.html"}, pages
    return pages


def test_the_pages_name_no_remote_script(written):
    for path in written:
        text = path.read_text(encoding="utf-8")
        assert f'<script type="{STATE_MIME}">' in text and f'<script type="{VIEW_MIME}">' in text, path.name
        for remote in ("require.js", "embed-amd.js", "cdnjs", "unpkg", "jsdelivr", "mathjax"):
            assert remote not in text.split(f'<script type="{STATE_MIME}">')[0].lower(), (path.name, remote)


def test_every_page_shows_its_widgets_with_the_network_blocked(browser, written):
    SHOTS.mkdir(parents=True, exist_ok=True)
    context = browser.new_context(viewport={"width": 1280, "height": 800})
    outside, errors = [], []

    def guard(route):
        url = route.request.url
        if url.startswith(LOCAL):
            route.continue_()
        else:
            outside.append(url)
            route.abort()

    context.route("**/*", guard)
    context.on("request", lambda r: None if r.url.startswith(LOCAL) else outside.append(r.url))
    try:
        for path in written:
            page = context.new_page()
            page.on("pageerror", lambda e, n=path.name: errors.append(f"{n}: {e}"))
            page.on("console", lambda m, n=path.name: errors.append(f"{n}: {m.text}") if m.type == "error" else None)
            page.goto(path.as_uri())
            views = page.evaluate(f"() => document.querySelectorAll('script[type=\"{VIEW_MIME}\"]').length")
            assert views >= 1, path.name
            page.wait_for_function(
                "() => document.documentElement.dataset.sfwRendered !== undefined"
                " || document.documentElement.dataset.sfwError !== undefined",
                timeout=120_000,
            )
            assert page.evaluate("() => document.documentElement.dataset.sfwError") is None, path.name
            assert page.evaluate("() => document.documentElement.dataset.sfwRendered") == str(views)
            # every view drew something, and nothing says it could not
            empty = page.evaluate(
                "() => [...document.querySelectorAll('.sfw-static-view')].filter((el) => !el.querySelector('*')).length"
            )
            assert empty == 0, f"{path.name}: {empty} widget views drew nothing"
            assert page.locator(".sfw-static-error").count() == 0, page.locator(".sfw-static-error").first.inner_text()
            # the studio's three widgets: the scene with the legal region, the tug canvas, the carousel
            page.wait_for_function(
                "() => { const gd = document.querySelector('.js-plotly-plot');"
                " return gd && gd.data && gd.data.some((t) => t.type === 'mesh3d' && t.i && t.i.length)"
                " && gd.querySelector('canvas'); }",
                timeout=60_000,
            )
            page.wait_for_function(
                "() => { const t = document.querySelector(\"[data-testid='sfw-tug']\");"
                " return t && t.dataset.ready === '1'; }",
                timeout=30_000,
            )
            legal = page.get_by_role("button", name="Legal", exact=True)
            legal.wait_for(timeout=30_000)
            legal.scroll_into_view_if_needed()
            page.wait_for_timeout(500)  # a frame or two for WebGL
            page.screenshot(path=str(SHOTS / f"offline-{path.stem}.png"))
            plot = page.locator(".js-plotly-plot").first
            plot.scroll_into_view_if_needed()
            page.wait_for_timeout(500)
            plot.screenshot(path=str(SHOTS / f"offline-{path.stem}-view.png"))
            page.close()
    finally:
        context.close()
    assert not outside, f"requests that would need the network: {outside[:5]}"
    assert not errors, errors[:5]
