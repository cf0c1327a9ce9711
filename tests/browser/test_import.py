"""ImportPanel + CorrespondenceEditor in a real JupyterLab: upload three Inkscape-style SVG files
whose curves come in different orders, fix the order, flip and restart curves, place anchors by
clicks, drag and delete one, make the family, and check the registered drawings kernel-side."""

from __future__ import annotations

import os
from pathlib import Path

DATA = Path(__file__).resolve().parent.parent / "data" / "import"
FACES = [str(DATA / f"face-{c}.svg") for c in "abc"]
# the file curves of face-b / face-c in the order of face-a (head, left eye, right eye, nose, mouth)
FIX = {1: [1, 3, 2, 4, 0], 2: [2, 0, 3, 4, 1]}
HEAD, NOSE = 0, 3
IMPORT = "[data-testid='sfw-import']"
EDITOR = "[data-testid='sfw-correspond']"


def _root(sel: str) -> str:
    return f'document.querySelector("{sel}")'


def _sent(page, sel: str) -> int:
    return int(page.evaluate(f"() => {_root(sel)}.dataset.sentSeq"))


def _wait_synced(page, sel: str, after: int) -> None:
    """Until the view has sent more than `after` messages and Python has echoed the last one."""
    page.wait_for_function(
        f"() => {{ const r = {_root(sel)}; return Number(r.dataset.sentSeq) > {after}"
        f" && r.dataset.sentSeq === r.dataset.echoSeq; }}",
        polling="raf",
        timeout=30_000,
    )


def _act(page, sel: str, action) -> None:
    """Do one interaction that sends one message, and wait until Python has handled it."""
    before = _sent(page, sel)
    action()
    _wait_synced(page, sel, before)


def _screen(page, sel: str, uid: int, xy) -> tuple[float, float]:
    x, y = page.evaluate(f"([u, x, y]) => {_root(sel)}.sfw.toScreen(u, x, y)", [uid, *map(float, xy)])
    return x, y


def test_upload_fix_order_anchor_by_clicks_and_make_family(lab):
    page, k = lab.run_notebook(
        "import.ipynb",
        [
            "from sfwidgets.widgets import ImportPanel\npanel = ImportPanel()\npanel",
            "editor = panel.correspondence()\neditor",
        ],
    )
    panel = lab.widget("sfw-import")

    # ---- 1) upload three files through the FileUpload button (its <input type=file> is detached)
    with page.expect_file_chooser() as chooser:
        page.locator(".jp-OutputArea-output .widget-upload").first.click()
    chooser.value.set_files(FACES)
    page.wait_for_function(f"() => {_root(IMPORT)}.dataset.cards === '3'", polling="raf", timeout=30_000)
    assert k.value("panel.session.names") == ["face-a.svg", "face-b.svg", "face-c.svg"]
    cards = panel.locator("[data-testid='sfw-import-card']")
    uids = [int(cards.nth(i).get_attribute("data-uid")) for i in range(3)]
    # every mismatch in plain words next to its drawing: b and c list their curves in other orders,
    # c's <text> was ignored
    report_b = cards.nth(1).locator("[data-testid='sfw-import-report']").inner_text()
    assert "Curve 1 is open here but closed in \u201cface-a.svg\u201d" in report_b
    report_c = cards.nth(2).locator("[data-testid='sfw-import-report']").inner_text()
    assert 'Ignored 1 element that is not a curve: <text id="text1">' in report_c
    assert cards.nth(0).locator(".sfw-issue").count() == 0
    make = panel.locator("[data-testid='sfw-import-make-family']")
    assert make.is_disabled()

    # ---- 2) fix the order with the position selects (each puts a file curve at a position)
    for i in (1, 2):
        for position, file_curve in enumerate(FIX[i]):
            sel = cards.nth(i).locator(f"select[data-file-curve='{file_curve}']")
            if sel.input_value() != str(position + 1):  # options read 1, 2, ... like the curve numbers
                _act(page, IMPORT, lambda: sel.select_option(str(position + 1)))
    assert k.value("[panel.session.order(i) for i in (1, 2)]") == [FIX[1], FIX[2]]
    assert cards.nth(1).locator(".sfw-issue-error").count() == 0

    # ---- 3) face-b: flip its nose; flip its head and start it at the top (Start, then a click)
    for name in ("Flip curve 4 of face-b.svg", "Flip curve 1 of face-b.svg"):
        _act(page, IMPORT, lambda: cards.nth(1).get_by_role("button", name=name, exact=True).click())
    k.run("import numpy as np")
    top = k.value("int(np.argmin(panel.session.source_drawing(1).curves[1][:, 1]))")
    top_xy = k.value(f"panel.session.source_drawing(1).curves[1][{top}].tolist()")
    cards.nth(1).get_by_role("button", name="Set the start of curve 1 of face-b.svg", exact=True).click()
    stage_b = cards.nth(1).locator("[data-testid='sfw-import-stage']")
    stage_b.scroll_into_view_if_needed()
    _act(page, IMPORT, lambda: page.mouse.click(*_screen(page, IMPORT, uids[1], top_xy)))
    assert k.value("panel.session.flipped(1)") == [False, True, False, False, True]
    assert k.value("panel.session.starts(1)[1]") == top
    # ---- face-c: one button guesses its head's start from face-a
    _act(page, IMPORT, lambda: panel.locator("[data-testid='sfw-import-match']").click())
    assert k.value("panel.session.report().ok") is True
    assert k.value("[i.text for d in panel.session.report().drawings for i in d if i.level == 'note']") == []
    starts = k.value("[panel.session.arranged(i).curves[0][0].tolist() for i in range(3)]")
    assert all(abs(a - b) < 1e-9 for s, w in zip(starts, [[60, 10], [60, 10], [60, 5]]) for a, b in zip(s, w))
    assert make.is_enabled()

    # ---- 4) anchors by clicks in the editor: the heads' rightmost vertices, then a point halfway
    # along the first stroke of each nose (not a vertex: an arc-length fraction)
    editor = lab.widget("sfw-correspond")
    right = k.value("[int(np.argmax(panel.session.arranged(i).curves[0][:, 0])) for i in range(3)]")
    heads = k.value(f"[panel.session.arranged(i).curves[0][j].tolist() for i, j in enumerate({right})]")
    noses = k.value(
        "[((panel.session.arranged(i).curves[3][0] + panel.session.arranged(i).curves[3][1]) / 2).tolist()"
        " for i in range(3)]"
    )
    for n_anchor, targets in enumerate([heads, noses], start=1):
        for i, xy in enumerate(targets):
            stage = editor.locator(f"[data-testid='sfw-correspond-stage'][data-uid='{uids[i]}']")
            stage.scroll_into_view_if_needed()
            if i < 2:
                page.mouse.click(*_screen(page, EDITOR, uids[i], xy))
                assert editor.get_attribute("data-pending") == str(i + 1)
            else:
                _act(page, EDITOR, lambda: page.mouse.click(*_screen(page, EDITOR, uids[i], xy)))
        page.wait_for_function(f"() => {_root(EDITOR)}.dataset.anchors === '{n_anchor}'", timeout=30_000)
    anchors = k.value("[(a['curve'], a['points']) for a in panel.session.anchors]")
    assert anchors[0] == [HEAD, right]  # exactly the clicked vertices
    assert anchors[1][0] == NOSE and all(0.0 < f < 1.0 for f in anchors[1][1])
    # the fractions are where the clicks were (halfway along the stroke, to a pixel or so)
    got = k.value(
        "[panel.session.point_of(i, 3, e).tolist() for i, e in enumerate(panel.session.anchors[1]['points'])]"
    )
    for i, (g, want) in enumerate(zip(got, noses)):
        (gx, gy), (wx, wy) = _screen(page, EDITOR, uids[i], g), _screen(page, EDITOR, uids[i], want)
        assert abs(gx - wx) <= 1.5 and abs(gy - wy) <= 1.5, (i, g, want)
    assert editor.locator("[data-testid='sfw-preview-drawing']").count() == 3
    assert editor.locator("[data-testid='sfw-preview-blend']").count() == 1

    # ---- 5) drag face-c's head anchor along its curve to the bottom vertex; delete the nose anchor
    bottom = k.value("int(np.argmax(panel.session.arranged(2).curves[0][:, 1]))")
    bottom_xy = k.value(f"panel.session.arranged(2).curves[0][{bottom}].tolist()")
    head_id = k.value("panel.session.anchors[0]['id']")
    mark = editor.locator(f"g[data-anchor='{head_id}'][data-drawing='2']")
    mark.scroll_into_view_if_needed()
    box = mark.bounding_box()
    start = (box["x"] + box["width"] / 2, box["y"] + box["height"] / 2)
    end = _screen(page, EDITOR, uids[2], bottom_xy)

    def drag():
        page.mouse.move(*start)
        page.mouse.down()
        page.mouse.move(*end, steps=12)
        page.mouse.up()

    _act(page, EDITOR, drag)
    assert k.value("panel.session.anchors[0]['points']") == [right[0], right[1], bottom]
    nose_label = k.value("panel.session.anchors[1]['label']")
    _act(page, EDITOR, lambda: editor.get_by_role("button", name=f"Delete anchor {nose_label}", exact=True).click())
    assert k.value("len(panel.session.anchors)") == 1

    # ---- 6) 30 points per curve, then make the family with the editor's button; check the
    # registered drawings kernel-side
    ppc = editor.locator("[data-testid='sfw-ppc']")
    ppc.fill("30")
    _act(page, EDITOR, lambda: ppc.press("Enter"))
    assert k.value("panel.session.points_per_curve") == 30
    page.wait_for_function(f"() => {_root(EDITOR)}.dataset.previewPoints === '150'", timeout=30_000)
    _act(page, EDITOR, lambda: editor.locator("[data-testid='sfw-correspond-make-family']").click())
    result = k.value(f"""(lambda fam, clicked: dict(
        n=fam.n_d, counts=[d.counts for d in fam.drawings], closed=[d.closed for d in fam.drawings],
        names=fam.names, index=editor.anchor_points[{head_id}],
        at_index=[d.points[editor.anchor_points[{head_id}]].tolist() for d in fam.drawings],
        clicked=[c.tolist() for c in clicked],
        where=[np.flatnonzero(np.all(d.points == c, axis=1)).tolist() for d, c in zip(fam.drawings, clicked)]))(
        editor.family,
        [panel.session.arranged(i).curves[0][j] for i, j in enumerate({[right[0], right[1], bottom]})])""")
    assert result["n"] == 3 and result["names"] == ["face-a", "face-b", "face-c"]
    assert result["counts"] == [[30] * 5] * 3  # same topology
    assert result["closed"][0] == result["closed"][1] == result["closed"][2] == [True, True, True, False, False]
    # the anchor: the same point index in every drawing, exactly the clicked / dragged-to vertex
    assert result["at_index"] == result["clicked"]
    assert result["where"] == [[result["index"]]] * 3
    assert result["index"] == 0  # a closed curve's first anchor is its start
    assert editor.locator("[data-testid='sfw-status']").inner_text().startswith("Made a family of 3 drawings")
    if os.environ.get("SFW_SCREENSHOTS"):  # pictures of both views, to look at after a change
        shots = Path(os.environ["SFW_SCREENSHOTS"])
        shots.mkdir(parents=True, exist_ok=True)
        panel.screenshot(path=str(shots / "import-panel.png"))
        editor.screenshot(path=str(shots / "correspondence-editor.png"))
