"""ClassifyCarousel in a real JupyterLab: answers by clicks and by keys reach the kernel's Family."""

from __future__ import annotations

import re

ROOT = "[data-testid='sfw-carousel']"


def _wait_answered(page, n: int, nth: int = 0) -> None:
    page.wait_for_function(
        f'() => {{ const r = document.querySelectorAll("{ROOT}")[{nth}];'
        f" return r && r.dataset.answered === '{n}'; }}",
        polling="raf",
        timeout=20_000,
    )


def _big_qid(w) -> int:
    return int(w.locator("[data-testid='sfw-big-card']").get_attribute("data-qid"))


def test_answers_by_clicks_and_keys_undo_and_build(lab, setup_code):
    page, k = lab.run_notebook(
        "carousel.ipynb",
        [
            setup_code("hands"),
            "from sfwidgets.widgets import ClassifyCarousel\nc = ClassifyCarousel(fam, cards=4)\nc",
            "c",  # a second view of the same widget
        ],
    )
    w = lab.widget("sfw-carousel", 0)
    lab.widget("sfw-carousel", 1)
    assert page.locator(ROOT).count() == 2
    # exact accessible names
    for name in ("Legal", "Illegal", "Undo", "Build"):
        assert w.get_by_role("button", name=name, exact=True).count() == 1
    assert k.value("[q.id for q in fam.upcoming(4)]") == [int(x) for x in w.get_attribute("data-cards").split(",")]

    # the big card draws the pending question's curves (svg_render.js from the binary points)
    d = w.locator("[data-testid='sfw-big-card'] path[data-curve='0']").get_attribute("d")
    assert d.startswith("M") and d.endswith("Z")  # the hands' outlines are closed
    drawn = [float(v) for v in re.findall(r"-?\d+(?:\.\d+)?(?:e-?\d+)?", d)]
    want = k.value("fam.pending.drawing.curves[0].ravel().tolist()")
    assert len(drawn) == len(want)
    assert max(abs(a - b) for a, b in zip(drawn, want)) < 1e-3 * max(map(abs, want))

    expected: list[list] = []
    # 1) clicks, alternating answers
    for i in range(6):
        qid = _big_qid(w)
        legal = i % 3 != 1
        w.get_by_role("button", name="Legal" if legal else "Illegal", exact=True).click()
        expected.append([qid, legal])
        _wait_answered(page, len(expected))
    # 2) answer a card that is not the first one: click it in the strip, then Illegal
    strip_cards = w.locator("[data-testid='sfw-strip'] button[data-qid]")
    assert strip_cards.count() >= 2
    target = strip_cards.nth(1)
    qid = int(target.get_attribute("data-qid"))
    target.click()
    assert _big_qid(w) == qid
    w.get_by_role("button", name="Illegal", exact=True).click()
    expected.append([qid, False])
    _wait_answered(page, len(expected))
    # 3) keys on the focused widget (JupyterLab's own 'y'/'n' shortcuts must not fire)
    w.focus()
    for key, legal in [("y", True), ("n", False), ("ArrowRight", True), ("ArrowLeft", False), ("y", True), ("y", True)]:
        qid = _big_qid(w)
        page.keyboard.press(key)
        expected.append([qid, legal])
        _wait_answered(page, len(expected))
    assert len(expected) >= 13
    assert k.value("[[int(a), bool(b)] for a, b in fam.answers]") == expected
    # the second view of the shared model followed every answer
    _wait_answered(page, len(expected), nth=1)
    # the notebook's cells are unchanged (no cell-type shortcut ran)
    assert page.locator(".jp-Notebook .jp-MarkdownCell").count() == 0

    # 4) undo: button, then 'u' and Backspace
    w.get_by_role("button", name="Undo", exact=True).click()
    expected.pop()
    _wait_answered(page, len(expected))
    w.focus()
    page.keyboard.press("u")
    expected.pop()
    _wait_answered(page, len(expected))
    page.keyboard.press("Backspace")
    expected.pop()
    _wait_answered(page, len(expected))
    assert k.value("[[int(a), bool(b)] for a, b in fam.answers]") == expected
    # the undone question is pending again
    assert _big_qid(w) == k.value("fam.pending.id")

    # 5) a click in the second view on the card the first view just answered never counts twice
    v2 = page.locator(ROOT).nth(1)
    qid = _big_qid(w)
    assert _big_qid(v2) == qid
    w.get_by_role("button", name="Legal", exact=True).click()
    expected.append([qid, True])
    _wait_answered(page, len(expected), nth=1)
    assert qid not in [int(x) for x in v2.get_attribute("data-cards").split(",") if x]
    assert k.value("len(fam.answers)") == len(expected)

    # 6) build: the complex appears in the kernel, the view shows agreement with the oracle
    k.run("fam.classify_with(budget=60)")
    before = int(w.get_attribute("data-complex-version") or 0)
    w.get_by_role("button", name="Build", exact=True).click()
    page.wait_for_function(
        f'() => Number(document.querySelector("{ROOT}").dataset.complexVersion) > {before}'
        f' && document.querySelector("{ROOT}").dataset.agreement !== undefined',
        polling="raf",
        timeout=60_000,
    )
    assert k.value("fam.complex is not None and len(fam.complex) > 0") is True
    agreement = float(w.get_attribute("data-agreement"))
    assert 0.0 <= agreement <= 1.0
    assert (
        f"agrees with the oracle on {round(100 * agreement)} %"
        in w.locator("[data-testid='sfw-progress']").inner_text()
    )
