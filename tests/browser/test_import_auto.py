"""ImportPanel's "Match automatically" in a real JupyterLab: upload three scrambled SVG files (curves
shuffled, reversed, restarted, resampled, the drawings moved, scaled and turned), press the button,
and check kernel-side that every curve went to its true partner, anchors were placed and a manual
Flip still works on top. A screenshot at 1280x800 with the file browser open goes to
build/screenshots/import-auto-match.png."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

import sfwidgets as sf
from sfwidgets.geometry.correspondence.truth import scramble

IMPORT = "[data-testid='sfw-import']"
SHOTS = Path(__file__).resolve().parents[2] / "build" / "screenshots"


def _synced(page, after: int) -> None:
    page.wait_for_function(
        f'() => {{ const r = document.querySelector("{IMPORT}"); return Number(r.dataset.sentSeq) > {after}'
        " && r.dataset.sentSeq === r.dataset.echoSeq; }",
        polling="raf",
        timeout=60_000,
    )


def _sent(page) -> int:
    return int(page.evaluate(f'() => document.querySelector("{IMPORT}").dataset.sentSeq'))


@pytest.mark.viewport(1280, 800)
def test_match_automatically_on_scrambled_uploads(lab, tmp_path):
    rng = np.random.default_rng(11)
    scr = [scramble(d, rng, turn_degrees=20) for d in sf.examples.load("flowers").drawings[:3]]
    files = []
    for k, s in enumerate(scr):
        path = tmp_path / f"flower-{'abc'[k]}.svg"
        s.drawing.save_svg(path)
        files.append(str(path))

    page, k = lab.run_notebook(
        "auto.ipynb", ["from sfwidgets.widgets import ImportPanel\npanel = ImportPanel()\npanel"]
    )
    panel = lab.widget("sfw-import")
    with page.expect_file_chooser() as chooser:
        page.locator(".jp-OutputArea-output .widget-upload").first.click()
    chooser.value.set_files(files)
    page.wait_for_function(f'() => document.querySelector("{IMPORT}").dataset.cards === "3"', timeout=30_000)
    assert k.value("panel.session.report().ok") is False  # shuffled curves do not register as they come

    button = panel.locator("[data-testid='sfw-import-auto-match']")
    before = _sent(page)
    button.click()
    _synced(page, before)
    assert k.value("panel.session.report().ok") is True
    orders = k.value("[panel.session.order(i) for i in range(3)]")
    # every position holds the same original curve in all three drawings
    originals = [[int(scr[i].order[b]) for b in orders[i]] for i in range(3)]
    assert originals[0] == originals[1] == originals[2] and sorted(originals[0]) == list(range(8))
    assert k.value("len(panel.session.anchors)") > 0
    status = panel.locator("[data-testid='sfw-status']").inner_text()
    assert status.startswith("Matched 8 curves across 3 drawings")
    cards = panel.locator("[data-testid='sfw-import-card']")
    assert cards.nth(2).locator(".sfw-curve-row[data-position]").count() == 8

    lab.open_file_browser()
    cards.nth(0).scroll_into_view_if_needed()
    SHOTS.mkdir(parents=True, exist_ok=True)
    page.screenshot(path=str(SHOTS / "import-auto-match.png"))

    # a manual tool on top of the proposal: flip curve 1 of the second drawing back
    flipped = k.value("panel.session.flipped(1)")
    b = orders[1][0]
    name = f"Flip curve 1 of {Path(files[1]).name}"
    before = _sent(page)
    cards.nth(1).get_by_role("button", name=name, exact=True).click()
    _synced(page, before)
    assert k.value("panel.session.flipped(1)")[b] is (not flipped[b])
