"""The studio fits the page it gets (issue #16): at 1280 x 800 with JupyterLab's file browser
open nothing scrolls sideways and the Legal / Illegal buttons stay in view, before and after
answering and building; the same in Notebook 7. The screenshot of the studio is saved for the
README (docs/img/studio.png) when SFW_SCREENSHOTS names a folder."""

from __future__ import annotations

import os
from pathlib import Path

import pytest

CAR = "document.querySelector(\"[data-testid='sfw-carousel']\")"
# Every horizontally scrollable box on the page that scrolls: its class and overflow in px.
SIDEWAYS_JS = """() => {
    const out = [];
    const boxes = [...document.querySelectorAll('.jp-WindowedPanel-outer, .jp-Notebook, .jp-OutputArea-output,'
        + ' .jp-OutputArea-output *')];
    for (const b of boxes) {
        const s = getComputedStyle(b);
        const scrolls = b.classList.contains('jp-WindowedPanel-outer') || /(auto|scroll)/.test(s.overflowX);
        if (scrolls && b.scrollWidth > b.clientWidth + 1) out.push([b.className.toString().slice(0, 60),
            b.scrollWidth - b.clientWidth, [...b.children].map(c => [c.className.toString().slice(0, 40),
                                                                     c.getBoundingClientRect().width])]);
    }
    return out;
}"""

# The Legal and Illegal buttons' boxes against the visible part of the notebook.
BUTTONS_JS = """() => {
    const panel = document.querySelector('.jp-WindowedPanel-outer') || document.querySelector('.jp-Notebook');
    const p = panel.getBoundingClientRect();
    return [...document.querySelectorAll("[data-testid='sfw-carousel'] button.sfw-legal,"
        + " [data-testid='sfw-carousel'] button.sfw-illegal")].map(b => {
        const r = b.getBoundingClientRect();
        return {text: b.textContent, left: r.left, right: r.right, width: r.width, pl: p.left, pr: p.right};
    });
}"""


def check_fits(page, when: str) -> None:
    sideways = page.evaluate(SIDEWAYS_JS)
    assert not sideways, f"{when}: these scroll sideways (class, overflow px): {sideways[:5]}"
    buttons = page.evaluate(BUTTONS_JS)
    assert [b["text"] for b in buttons] == ["Legal", "Illegal"], buttons
    for b in buttons:
        assert b["width"] > 0 and b["left"] >= b["pl"] and b["right"] <= b["pr"], f"{when}: {b} is out of view"


def wait_for_scene(page) -> None:
    """The 3-D view has drawn its scene (a WebGL canvas) with the legal region in it."""
    page.wait_for_function(
        "() => { const gd = document.querySelector('.jp-OutputArea-output .js-plotly-plot');"
        " return gd && gd._fullLayout && gd._fullLayout.scene && gd.querySelector('.gl-container canvas')"
        " && gd.data.some(t => t.type === 'mesh3d' && t.i && t.i.length); }",
        timeout=60_000,
    )


def answer_and_build(lab) -> None:
    page = lab.page
    car = lab.widget("sfw-carousel")
    for legal in (True, False, True):
        n = int(car.get_attribute("data-answered"))
        car.get_by_role("button", name="Legal" if legal else "Illegal", exact=True).click()
        page.wait_for_function(f"() => {CAR}.dataset.answered === '{n + 1}'", polling="raf", timeout=20_000)
    version = car.get_attribute("data-complex-version")
    car.get_by_role("button", name="Build", exact=True).click()
    page.wait_for_function(f"(v) => {CAR}.dataset.complexVersion !== v", arg=version, timeout=60_000)


@pytest.mark.viewport(1280, 800)
def test_studio_fits_jupyterlab_with_the_file_browser_open(lab, setup_code):
    lab.server.write_notebook(
        "fit.ipynb", [setup_code("hands", answers=40, build=True), "studio = sf.Studio(fam)\nstudio"]
    )
    lab.open("fit.ipynb")
    lab.open_file_browser()
    lab.run_all()
    page = lab.page
    lab.widget("sfw-carousel")
    lab.widget("sfw-tug")
    page.locator(".jp-OutputArea-output .js-plotly-plot").first.wait_for(timeout=60_000)
    check_fits(page, "after opening")
    answer_and_build(lab)
    check_fits(page, "after answering and building")
    shots = Path(os.environ.get("SFW_SCREENSHOTS") or lab.server.root)
    shots.mkdir(parents=True, exist_ok=True)
    page.screenshot(path=str(lab.server.root / "studio-lab-1280x800.png"))
    wait_for_scene(page)
    # the README's picture: the same page, tall enough to show the whole studio
    page.set_viewport_size({"width": 1280, "height": 1560})
    page.locator(".jp-OutputArea-output .widget-gridbox").first.evaluate("el => el.scrollIntoView({block: 'start'})")
    check_fits(page, "at 1280 x 1560")
    wait_for_scene(page)
    page.screenshot(path=str(shots / "studio.png"))


@pytest.mark.viewport(1280, 800)
def test_studio_fits_notebook7(lab, setup_code):
    lab.server.write_notebook(
        "fit7.ipynb", [setup_code("hands", answers=40, build=True), "studio = sf.Studio(fam)\nstudio"]
    )
    page = lab.page
    lab.open("fit7.ipynb", app="notebook")
    page.get_by_role("menuitem", name="Run", exact=True).click()
    page.locator("li.lm-Menu-item[data-command='runmenu:run-all']").click()
    lab.wait_idle()
    lab.assert_no_cell_errors()
    lab.widget("sfw-carousel")
    lab.widget("sfw-tug")
    page.locator(".jp-OutputArea-output .js-plotly-plot").first.wait_for(timeout=60_000)
    check_fits(page, "Notebook 7, after opening")
    answer_and_build(lab)
    check_fits(page, "Notebook 7, after answering and building")
    page.screenshot(path=str(lab.server.root / "studio-nb7-1280x800.png"))
