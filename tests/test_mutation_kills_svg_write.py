"""Tests that kill the surviving mutants of svg_write.py (scripts/mutation.sh svg_write): each names
the mutants it kills; each was seen to fail with those mutants planted. They read the written SVG
back with an XML parser and check what a viewer would see: text, sizes, attributes, layout."""

from __future__ import annotations

import defusedxml.ElementTree as ET
import numpy as np
import pytest

from sfwidgets.geometry.drawing import Drawing
from sfwidgets.geometry.svg_write import animated_svg, drawing_to_svg, fitted_viewbox, strip_elements, strip_svg

NS = "{http://www.w3.org/2000/svg}"


def square(shift: float = 0.0, style: dict | None = None) -> Drawing:
    """A closed unit-ish square (4 points) and an open 3-point stroke, 30 wide and 10 high."""
    box = np.array([[0, 0], [30, 0], [30, 10], [0, 10]], float) + shift
    stroke = np.array([[5, 5], [15, 8], [25, 5]], float) + shift
    return Drawing([box, stroke], closed=[True, False], style=[style or {}, {"stroke": "red"}])


def points_of(text: str) -> np.ndarray:
    return np.array([[float(v) for v in xy.split(",")] for xy in text.split()])


def test_titles_and_labels_keep_ampersands_and_angle_brackets():
    """A title or strip label with `&`, `<` and `>` reads back as the same text (escaped, not
    dropped or mangled). Kills _escape__mutmut_10 (`&` replaced by None: a TypeError) and
    _escape__mutmut_20 (`>` written as `XX&gt;XX`)."""
    text = "a & b <c> d"
    root = ET.fromstring(drawing_to_svg(square(), title=text))
    assert root.find(NS + "title").text == text
    strip = ET.fromstring(strip_svg([square(), square(1.0)], labels=[text, "x>y"]))
    assert [t.text for t in strip.iter(NS + "text")] == [text, "x>y"]


def test_extra_style_keys_are_written_with_their_values():
    """A style key outside STYLE_ATTRS (a plain attribute name) is written with its value, in
    the still and the animated SVG. Kills _style_attrs__mutmut_20 (its value replaced by None)."""
    style = {"stroke-miterlimit": 7, "vector-effect": "non-scaling-stroke", "stroke": "blue"}
    root = ET.fromstring(drawing_to_svg(square(style=style)))
    poly = root.find(NS + "polygon")
    assert poly.get("stroke-miterlimit") == "7"
    assert poly.get("vector-effect") == "non-scaling-stroke"
    assert poly.get("stroke") == "blue"
    anim = ET.fromstring(animated_svg([square(style=style), square(2.0)]))
    assert anim.find(NS + "polygon").get("vector-effect") == "non-scaling-stroke"


def test_a_width_alone_sets_the_height_by_the_aspect_and_rounds_to_hundredths():
    """`width` alone gives the height that keeps the viewBox's aspect (and `height` alone the
    width), both rounded to 0.01 px; without a title or size nothing but elements is written.
    Kills drawing_to_svg__mutmut_10 (width alone writes no size), _15 (neither given: a TypeError),
    _30 (height None: a TypeError), _35 (height rounded to 0.001) and _45 (`XXXX` text written
    when there is no title)."""
    d = square()
    vx, vy, vw, vh = fitted_viewbox([d])
    root = ET.fromstring(drawing_to_svg(d, width=100.0))
    assert root.get("width") == "100"
    assert float(root.get("height")) == round(100.0 * vh / vw, 2)
    root = ET.fromstring(drawing_to_svg(d, height=50.0))
    assert float(root.get("width")) == round(50.0 * vw / vh, 2) and root.get("height") == "50"
    root = ET.fromstring(drawing_to_svg(d))
    assert root.get("width") is None and root.get("height") is None
    assert all(not (el.text or "").strip() and not (el.tail or "").strip() for el in root.iter())


def test_the_fitted_viewbox_pads_every_side_by_the_margin():
    """The viewBox starts `margin * largest side` left of and above the drawing and is that much
    larger on each side, also for drawings smaller than 1 unit; a side of length 0 counts as 1e-9.
    Kills fitted_viewbox__mutmut_20 (x padded to the right instead) and _15 (sides floored at 1
    instead of 1e-9: a 0.2 x 0.1 drawing got a 1 x 1 box)."""
    d = square(shift=3.0)  # x in 3..33, y in 3..13: largest side 30
    assert fitted_viewbox([d], margin=0.1) == pytest.approx((0.0, 0.0, 36.0, 16.0))
    tiny = Drawing([np.array([[0.1, 0.2], [0.3, 0.2], [0.3, 0.3]])])  # 0.2 x 0.1
    assert fitted_viewbox([tiny], margin=0.1) == pytest.approx((0.08, 0.18, 0.24, 0.14))
    flat = Drawing([np.array([[0.0, 5.0], [2.0, 5.0]])])  # no height: a floor of 1e-9, not 0
    assert fitted_viewbox([flat], margin=0.0) == pytest.approx((0.0, 5.0, 2.0, 1e-9), rel=1e-12, abs=1e-15)
    root = ET.fromstring(drawing_to_svg(d))
    assert [float(v) for v in root.get("viewBox").split()] == pytest.approx([1.5, 1.5, 33.0, 13.0])


def test_animated_svg_refuses_fewer_than_two_drawings_and_mixed_topologies():
    """One drawing is no animation, and drawings with other point counts cannot blend: both are
    refused with a message naming the drawing and its counts; drawings of one topology pass.
    Kills animated_svg__mutmut_10 (message changed) and animated_svg__mutmut_20 (the topology
    test inverted: every good morph refused)."""
    with pytest.raises(ValueError, match="^animated_svg needs at least two drawings$"):
        animated_svg([square()])
    other = Drawing([np.array([[0, 0], [1, 0], [1, 1]], float), np.zeros((3, 2)) + [[0, 0], [1, 1], [2, 0]]])
    with pytest.raises(ValueError, match=r"^drawing 1 has point counts \[3, 3\], drawing 0 has \[4, 3\]$"):
        animated_svg([square(), other])
    assert len(list(ET.fromstring(animated_svg([square(), square(1.0)])).iter(NS + "animate"))) == 2


@pytest.mark.parametrize("duration", [0.0, -1.0])
def test_animated_svg_refuses_a_duration_that_is_not_positive(duration):
    """The duration must be > 0 s. Kills animated_svg__mutmut_30 (no lower bound)."""
    with pytest.raises(ValueError, match="duration must be a finite number > 0"):
        animated_svg([square(), square(1.0)], duration=duration)


def test_animated_svg_frames_play_in_order_and_bounce_back():
    """Each curve's `values` are its points in every frame, `;`-separated, in order; `bounce`
    adds the inner frames backwards (A B C B, so the loop returns to A). Kills
    animated_svg__mutmut_40 (bounce adds C B: A B C C B) and animated_svg__mutmut_90 (frames
    joined by `XX;XX`)."""
    frames = [square(0.0), square(1.0), square(2.0)]
    for bounce, order in ((False, [0, 1, 2]), (True, [0, 1, 2, 1])):
        root = ET.fromstring(animated_svg(frames, bounce=bounce))
        for c, el in enumerate(root.find(NS + tag) for tag in ("polygon", "polyline")):
            values = el.find(NS + "animate").get("values").split(";")
            assert len(values) == len(order)
            for text, k in zip(values, order):
                np.testing.assert_array_equal(points_of(text), frames[k].curves[c])


def test_animated_svg_size_repeat_and_per_curve_style():
    """The animated SVG: width as given and the height by the aspect, both rounded to 0.01 px;
    `loop=False` plays once (repeatCount 1), the default for ever; each curve keeps its own style
    and nothing but whitespace lies between the elements. Kills animated_svg__mutmut_50 (width
    None), _55 (width rounded to 0.001), _60 (height rounded to whole px), _70 (repeatCount
    "XX1XX"), _80 (styles not zipped: an unpacking error) and _100 (elements joined by `XX\\nXX`)."""
    frames = [square(0.0), square(1.0)]
    vx, vy, vw, vh = fitted_viewbox(frames)
    text = animated_svg(frames, width=100.126, loop=False)
    root = ET.fromstring(text)
    assert root.get("width") == "100.13"
    height = float(root.get("height"))
    assert height == round(100.126 * vh / vw, 2) and height != round(height)
    assert [a.get("repeatCount") for a in root.iter(NS + "animate")] == ["1", "1"]
    assert {a.get("repeatCount") for a in ET.fromstring(animated_svg(frames)).iter(NS + "animate")} == {"indefinite"}
    assert root.find(NS + "polygon").get("stroke") == "currentColor"
    assert root.find(NS + "polyline").get("stroke") == "red"
    assert all(not (el.text or "").strip() and not (el.tail or "").strip() for el in root.iter())
    assert ET.fromstring(animated_svg(frames, width=None)).get("width") is None


@pytest.mark.parametrize("cell", [0.0, -1.0])
def test_strip_refuses_a_cell_that_is_not_positive(cell):
    """The cell size must be > 0 px. Kills strip_elements__mutmut_20 (a cell of 0 accepted)."""
    with pytest.raises(ValueError, match="cell must be a finite number > 0"):
        strip_elements([square()], cell=cell)


def test_strip_refuses_no_drawings_and_zero_columns_naming_the_argument():
    """An empty strip and 0 columns are refused with messages that say what is wrong. Kills
    strip_elements__mutmut_5 (the empty-strip message None), _30 (the error names None instead
    of `columns`) and _35 (no lower bound: 0 columns divided by zero)."""
    with pytest.raises(ValueError, match=r"^strip_svg needs at least one drawing$"):
        strip_svg([])
    with pytest.raises(ValueError, match=r"^columns must be an integer >= 1, got 0$"):
        strip_elements([square()], columns=0)


def test_strip_lays_drawings_out_in_rows_with_a_label_band():
    """Five drawings in 2 columns take 3 rows; labels add a 16 px band under each row, the label
    centred in its cell 12 px below it. strip_svg passes its `columns` and `labels` on and closes
    the document. Kills strip_elements__mutmut_40 (rows negative), _50 (no label band),
    _90 (label 13 px below), strip_svg__mutmut_10 (columns dropped, labels taken as columns) and
    strip_svg__mutmut_20 (closing tag `</SVG>`: not XML)."""
    drawings = [square(float(k)) for k in range(5)]
    width, height, _ = strip_elements(drawings, cell=100.0, columns=2)
    assert (width, height) == (200.0, 300.0)
    labels = [f"d{k}" for k in range(5)]
    root = ET.fromstring(strip_svg(drawings, cell=100.0, columns=2, labels=labels))
    assert (root.get("width"), root.get("height")) == ("200", "348")
    assert [(t.text, t.get("x"), t.get("y")) for t in root.iter(NS + "text")] == [
        ("d0", "50", "112"),
        ("d1", "150", "112"),
        ("d2", "50", "228"),
        ("d3", "150", "228"),
        ("d4", "50", "344"),
    ]
    groups = list(root.iter(NS + "g"))
    assert len(groups) == 5
    assert groups[3].get("transform").startswith("translate(100,116) ")
