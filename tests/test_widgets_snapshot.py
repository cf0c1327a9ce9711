"""Every widget output carries a static SVG snapshot and a reproducible text (for GitHub,
nbconvert without widget state, and strict nbval)."""

from __future__ import annotations

import logging
import re

import pytest

import sfwidgets as sf

WIDGET_VIEW = "application/vnd.jupyter.widget-view+json"


def bundle_of(widget) -> dict:
    b = widget._repr_mimebundle_()
    return b[0] if isinstance(b, tuple) else b


@pytest.fixture(scope="module")
def family():
    ex = sf.examples.load("hands")
    fam = sf.Family(ex.drawings, oracle=ex.oracle, strategy="paper")
    fam.classify_with(budget=30)
    fam.build()
    return fam


def test_each_widget_adds_a_snapshot_and_a_stable_text(family):
    studio = sf.Studio(family)
    for w in (studio, studio.carousel, studio.view, studio.canvas):
        b = bundle_of(w)
        assert WIDGET_VIEW in b  # the live widget still comes first in a notebook
        assert b["image/svg+xml"].startswith("<svg") and b["image/svg+xml"].rstrip().endswith("</svg>")
        text = b["text/plain"]
        assert not re.search(r"0x[0-9a-f]{6,}", text), text
        n = family.complex.n_components()  # this family's region has 2 parts, no stray point
        assert n == 2 and len(family.complex.part_sizes()) == 2
        assert (
            text == f"{type(w).__name__}(3 drawings, 30 answers, complex of {len(family.complex)} simplices in 2 parts)"
        )
    # the carousel shows the pending question, the canvas the current drawing
    q = family.pending
    assert f"question {q.id}" in bundle_of(studio.carousel)["image/svg+xml"]
    assert "current drawing" in bundle_of(studio.canvas)["image/svg+xml"]
    # the same state gives the same output (what nbval compares)
    assert bundle_of(sf.Studio(family))["image/svg+xml"] == bundle_of(studio)["image/svg+xml"]


def test_no_complex_snapshot_before_a_build_or_beyond_four_drawings():
    ex = sf.examples.load("hands")
    fam = sf.Family(ex.drawings)
    view = sf.ComplexView(fam)
    assert "image/svg+xml" not in bundle_of(view)
    assert bundle_of(view)["text/plain"] == "ComplexView(3 drawings, 0 answers, not built yet)"
    # five drawings (the hands, plus two of their blends): the 3-D view is a projection, no snapshot
    d0 = ex.drawings[0]
    with pytest.warns(sf.DegenerateSimplexWarning):
        five = sf.Family(
            list(ex.drawings)
            + [d0.with_points(ex.blend([0.5, 0.5, 0.0])[0]), d0.with_points(ex.blend([0.0, 0.5, 0.5])[0])],
            strategy="paper",
        )
    five.classify_with(lambda d: True, budget=10)
    five.build()
    assert "image/svg+xml" not in bundle_of(sf.ComplexView(five))


def test_a_failing_snapshot_keeps_the_live_widget(family, caplog):
    class Broken(sf.TugCanvas):
        def _snapshot(self):
            raise RuntimeError("no picture")

    w = Broken(family)
    with caplog.at_level(logging.WARNING, logger="sfwidgets.widgets"):
        b = bundle_of(w)
    assert WIDGET_VIEW in b and "image/svg+xml" not in b
    assert "no static snapshot (RuntimeError: no picture)" in caplog.text


def test_import_widgets_have_stable_text():
    ex = sf.examples.load("hands")
    editor = sf.CorrespondenceEditor(list(ex.drawings))
    assert bundle_of(editor)["text/plain"] == "CorrespondenceEditor(3 drawings, no family made yet)"
    editor.to_family()
    assert repr(editor) == "CorrespondenceEditor(3 drawings, family made)"
