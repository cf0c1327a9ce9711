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


def _upload(lab, tmp_path, notebook: str, stem: str, scrambled):
    """Save each scrambled drawing as <stem>-a.svg, -b.svg, ..., show an ImportPanel in ``notebook`` and
    upload the files through its button; returns (page, kernel, panel locator, file paths)."""
    files = []
    for i, s in enumerate(scrambled):
        path = tmp_path / f"{stem}-{'abcdef'[i]}.svg"
        s.drawing.save_svg(path)
        files.append(str(path))
    page, k = lab.run_notebook(notebook, ["from sfwidgets.widgets import ImportPanel\npanel = ImportPanel()\npanel"])
    panel = lab.widget("sfw-import")
    with page.expect_file_chooser() as chooser:
        page.locator(".jp-OutputArea-output .widget-upload").first.click()
    chooser.value.set_files(files)
    n = len(files)
    page.wait_for_function(f'() => document.querySelector("{IMPORT}").dataset.cards === "{n}"', timeout=30_000)
    return page, k, panel, files


@pytest.mark.viewport(1280, 800)
def test_match_automatically_on_scrambled_uploads(lab, tmp_path):
    rng = np.random.default_rng(11)
    scr = [scramble(d, rng, turn_degrees=20) for d in sf.examples.load("flowers").drawings[:3]]
    page, k, panel, files = _upload(lab, tmp_path, "auto.ipynb", "flower", scr)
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


def _two_strokes(d: sf.Drawing, c: int, at: int) -> sf.Drawing:
    """Drawing d with open curve c drawn as two strokes meeting at vertex ``at`` (the second stroke last)."""
    pts = d.curves[c]
    curves = d.curves[:c] + [pts[: at + 1]] + d.curves[c + 1 :] + [pts[at:]]
    return sf.Drawing(curves, closed=d.closed[:c] + [False] + d.closed[c + 1 :] + [False])


@pytest.mark.viewport(1280, 800)
def test_apply_the_merge_proposal_of_a_curve_drawn_in_two_strokes(lab, tmp_path):
    """Three scrambled figures, the third's left arm in two strokes: Match automatically lists a merge
    proposal, Apply carries it out, and then every curve is matched in all three drawings; the card's
    Undo last edit takes it back and the merge is proposed again. Screenshots
    go to build/screenshots: the listed proposal (import-proposals.png, and -dark in JupyterLab Dark)
    and the card after Apply (import-proposal-applied-dark.png)."""
    from sfwidgets.importing.curve_edits import kept_curves

    drawings = list(sf.examples.load("figure").drawings[:3])
    drawings[2] = _two_strokes(drawings[2], 2, 10)  # original curves 2 and 6 are the arm's two halves
    rng = np.random.default_rng(3)
    scr = [scramble(d, rng, turn_degrees=20) for d in drawings]
    page, k, panel, _ = _upload(lab, tmp_path, "proposals.ipynb", "figure", scr)

    before = _sent(page)
    panel.locator("[data-testid='sfw-import-auto-match']").click()
    _synced(page, before)
    box = panel.locator("[data-testid='sfw-import-proposals']")
    assert box.is_visible() and box.get_attribute("data-count") == "1"
    apply = box.locator("[data-testid='sfw-import-apply-proposal']")
    assert apply.get_attribute("data-kind") == "merge"
    assert "figure-c.svg: input curves" in box.inner_text() and "merge them" in box.inner_text()
    assert k.value("len(panel.session.left_out(2))") == 1  # the second stroke waits, left out

    lab.open_file_browser()
    box.scroll_into_view_if_needed()
    SHOTS.mkdir(parents=True, exist_ok=True)
    page.screenshot(path=str(SHOTS / "import-proposals.png"))
    # the proposals follow JupyterLab's theme: the same view in JupyterLab Dark
    light = box.evaluate("b => getComputedStyle(b).backgroundColor")
    page.evaluate("() => window.jupyterapp.commands.execute('apputils:change-theme', {theme: 'JupyterLab Dark'})")
    page.wait_for_function("() => document.body.dataset.jpThemeLight === 'false'", timeout=30_000)
    page.wait_for_function(
        "(light) => getComputedStyle(document.querySelector(\"[data-testid='sfw-import-proposals']\"))"
        ".backgroundColor !== light",
        arg=light,
        timeout=30_000,
    )
    page.screenshot(path=str(SHOTS / "import-proposals-dark.png"))

    before = _sent(page)
    apply.click()
    _synced(page, before)
    assert box.is_hidden()
    assert panel.locator("[data-testid='sfw-status']").inner_text().startswith("Applied: figure-c.svg")
    assert k.value("panel.session.report().ok") is True
    assert k.value("[len(panel.session.left_out(i)) for i in range(3)]") == [0, 0, 0]
    edit = k.value("panel.session.curve_edits(2)")[0]
    assert edit["action"] == "merge"
    # every position holds the same original curve in all three drawings (the merged arm counts as curve 2)
    orders = k.value("[panel.session.order(i) for i in range(3)]")
    kept = {new: old for old, new in kept_curves(7, edit).items()}
    first, second = edit["curves"]
    kept[first - (second < first)] = first
    originals = [[int(scr[i].order[b]) for b in orders[i]] for i in range(2)]
    originals.append([{6: 2}.get(int(scr[2].order[kept[b]]), int(scr[2].order[kept[b]])) for b in orders[2]])
    assert originals[0] == originals[1] == originals[2] and sorted(originals[0]) == list(range(6))
    card = panel.locator("[data-testid='sfw-import-card']").nth(2)
    assert card.locator("[data-testid='sfw-import-edits']").inner_text().startswith("Edited: merged file curves")
    assert card.locator(".sfw-curve-row[data-position]").count() == 6
    card.locator("[data-testid='sfw-import-edits']").scroll_into_view_if_needed()
    page.screenshot(path=str(SHOTS / "import-proposal-applied-dark.png"))
    # the curves Match automatically is unsure about (here the merged arm, which swings most) are
    # marked on the cards as the kernel has them
    unsure = k.value("[sorted(panel.unsure.get(panel.session.uid(i), ())) for i in range(3)]")
    cards = panel.locator("[data-testid='sfw-import-card']")
    shown = [
        sorted(int(r.get_attribute("data-file-curve")) for r in cards.nth(i).locator(".sfw-curve-row.sfw-unsure").all())
        for i in range(3)
    ]
    assert shown == unsure and any(unsure)
    assert cards.nth(2).locator(".sfw-unsure .sfw-unsure-note").count() == len(unsure[2])

    # Undo last edit on the card: the strokes come back apart, matching runs again and the merge is
    # proposed again
    before = _sent(page)
    card.locator("[data-testid='sfw-import-edits'] [data-action='undo_edit']").click()
    _synced(page, before)
    assert k.value("panel.session.curve_edits(2)") == []
    assert card.locator("[data-testid='sfw-import-edits']").count() == 0
    assert card.locator(".sfw-curve-row[data-file-curve]").count() == 7
    assert box.is_visible() and box.get_attribute("data-count") == "1"
    assert box.locator("[data-testid='sfw-import-apply-proposal']").get_attribute("data-kind") == "merge"
    assert k.value("len(panel.session.left_out(2))") == 1


def _theme(page, name: str) -> None:
    """Switch JupyterLab to theme ``name`` ("JupyterLab Light" or "JupyterLab Dark") and wait for it."""
    light = "true" if name.endswith("Light") else "false"
    page.evaluate(f"() => window.jupyterapp.commands.execute('apputils:change-theme', {{theme: '{name}'}})")
    page.wait_for_function(f"() => document.body.dataset.jpThemeLight === '{light}'", timeout=30_000)


@pytest.mark.viewport(1280, 800)
def test_apply_all_then_undo_gives_back_the_anchors(lab, tmp_path):
    """Three scrambled figures, the third's left arm in two strokes and an extra doodle in the second and
    third: Match automatically proposes a drop, a merge and a drop; the author adds an anchor on the arm;
    Apply all carries out all three (the matching after it replaces the arm's anchors), and Undo last edit
    on one card takes back the whole Apply all: the curves, the order and every anchor, the author's too,
    come back exactly as they were, and the proposals are listed again. Screenshots go to
    build/screenshots: after Apply all (import-apply-all.png, JupyterLab Light) and after Undo
    (import-apply-all-undone-dark.png, JupyterLab Dark)."""
    drawings = list(sf.examples.load("figure").drawings[:3])
    drawings[2] = _two_strokes(drawings[2], 2, 10)
    doodle = np.array([[500.0, 500.0], [520.0, 530.0], [540.0, 505.0]])
    for i, extra in ((1, doodle), (2, doodle - [300.0, -40.0])):
        drawings[i] = sf.Drawing(drawings[i].curves + [extra], closed=drawings[i].closed + [False])
    rng = np.random.default_rng(3)
    scr = [scramble(d, rng, turn_degrees=20) for d in drawings]
    page, k, panel, files = _upload(lab, tmp_path, "apply-all.ipynb", "doodle", scr)

    before = _sent(page)
    panel.locator("[data-testid='sfw-import-auto-match']").click()
    _synced(page, before)
    box = panel.locator("[data-testid='sfw-import-proposals']")
    assert box.get_attribute("data-count") == "3"
    assert sorted(k.value("[[p.action, p.drawing] for p in panel.proposals]")) == [
        ["drop", 1],
        ["drop", 2],
        ["merge", 2],
    ]
    # the author's own anchor on the arm the merge changes (as the CorrespondenceEditor would place it)
    k.run(
        "_m = next(p for p in panel.proposals if p.action == 'merge')\n"
        "_arm = next(p for p, c in enumerate(panel.session.order(2)) if c in _m.curves)\n"
        "_mine = panel.session.add_anchor(_arm, [0.3, 0.35, 0.25])"
    )
    state = "[panel.session.anchors, [[panel.session.order(i), panel.session.flipped(i)] for i in range(3)]]"
    start = k.value(state)
    assert k.value("_mine") in [a["id"] for a in start[0]]

    before = _sent(page)
    box.locator("[data-testid='sfw-import-apply-all']").click()
    _synced(page, before)
    assert box.is_hidden()
    assert panel.locator("[data-testid='sfw-status']").inner_text().startswith("Applied: ")
    assert k.value("panel.session.report().ok") is True
    edits = k.value("[sorted(r['action'] for r in panel.session.curve_edits(i)) for i in range(3)]")
    assert edits == [[], ["drop"], ["drop", "merge"]]
    assert k.value("[len(panel.session.order(i)) for i in range(3)]") == [6, 6, 6]
    applied = k.value(state)
    assert applied[0] != start[0] and k.value("_mine") not in [a["id"] for a in applied[0]]
    cards = panel.locator("[data-testid='sfw-import-card']")
    for i, count in ((1, "1"), (2, "2")):
        assert cards.nth(i).locator("[data-testid='sfw-import-edits']").get_attribute("data-count") == count
        assert cards.nth(i).locator(".sfw-curve-row[data-position]").count() == 6
    assert cards.nth(0).locator("[data-testid='sfw-import-edits']").count() == 0
    # each edited card says that its Undo takes back the other card's edits of the same Apply all
    for i, other in ((1, "doodle-c.svg"), (2, "doodle-b.svg")):
        note = cards.nth(i).locator("[data-testid='sfw-import-undo-with']").inner_text()
        assert note.strip() == f"Undo also takes back the edits of {other} (applied together)."

    _theme(page, "JupyterLab Light")
    lab.open_file_browser()
    cards.nth(2).locator("[data-testid='sfw-import-edits']").scroll_into_view_if_needed()
    SHOTS.mkdir(parents=True, exist_ok=True)
    page.screenshot(path=str(SHOTS / "import-apply-all.png"))

    # Undo last edit on the second card: the whole Apply all goes back, the author's anchor too
    before = _sent(page)
    cards.nth(1).locator("[data-testid='sfw-import-edits'] [data-action='undo_edit']").click()
    _synced(page, before)
    assert k.value(state) == start
    assert k.value("[panel.session.curve_edits(i) for i in range(3)]") == [[], [], []]
    status = panel.locator("[data-testid='sfw-status']").inner_text()
    assert "Undone with it (applied together)" in status and "as they were before" in status
    assert panel.locator("[data-testid='sfw-import-edits']").count() == 0
    assert box.is_visible() and box.get_attribute("data-count") == "3"
    _theme(page, "JupyterLab Dark")
    box.scroll_into_view_if_needed()
    page.screenshot(path=str(SHOTS / "import-apply-all-undone-dark.png"))
    _theme(page, "JupyterLab Light")  # the theme is a server setting: leave it as the other tests expect
