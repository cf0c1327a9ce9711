"""What a front end may set, and what the 3-D view shows first (issues #16 and #20, item 9).

A browser can send any synced trait; these tests send them the way a comm update does
(``Widget.set_state``) and check the kernel keeps a state Python would accept.
"""

from __future__ import annotations

import numpy as np
import pytest
import traitlets
from plotly.callbacks import Points

import sfwidgets as sf
from sfwidgets.family import Family


@pytest.fixture(scope="module")
def hands():
    return sf.examples.load("hands")


@pytest.fixture
def built(hands):
    f = Family(hands.drawings, oracle=hands.oracle)
    f.classify_with(budget=60)
    f.build()
    return f


def from_browser(widget, **state):
    """Apply a state update as the comm delivers one from the front end."""
    widget.set_state(state)


# ---------------------------------------------------------------------------- front-end values
def test_carousel_n_cards_from_the_view_is_bounded(built):
    from sfwidgets.widgets import ClassifyCarousel

    c = ClassifyCarousel(built, cards=4)
    for bad in (-1, 0, 10**6):
        from_browser(c, n_cards=bad)
        assert c.n_cards == 4 and len(c.cards) == 4, bad
    assert "settled" not in c.status
    from_browser(c, n_cards=6)
    assert c.n_cards == 6
    with pytest.raises(traitlets.TraitError, match="n_cards.*from 1 to"):
        c.n_cards = -1


def test_tug_canvas_size_from_the_view_is_bounded(built):
    from sfwidgets.widgets import TugCanvas

    t = TugCanvas(built, size=300)
    for bad in (-5, 0, 99, 10**7):
        from_browser(t, size=bad)
        assert t.size == 300, bad
    with pytest.raises(traitlets.TraitError, match="size.*from 100 to"):
        t.size = -5
    with pytest.raises(ValueError, match="size .*from 100 to"):
        TugCanvas(built, size=-5)


def test_python_only_traits_are_not_taken_from_the_view(built):
    from sfwidgets.widgets import ClassifyCarousel, TugCanvas

    c = ClassifyCarousel(built, cards=3)
    cards, progress = list(c.cards), dict(c.progress)
    from_browser(c, cards=[], progress={"answered": -3}, status="hacked")
    assert c.cards == cards and c.progress == progress and c.status != "hacked"
    t = TugCanvas(built)
    geometry = t.geometry
    from_browser(t, geometry=None, morph_path={"steps": 10**9})
    assert t.geometry is geometry and t.morph_path is None


def test_complex_view_negative_point_index_selects_nothing(built):
    from sfwidgets.widgets import ComplexView
    from sfwidgets.widgets.complex_view import T

    v = ComplexView(built)
    before = np.array(built.current)
    legal = v.figure.data[T["legal"]]
    assert len(legal.x) > 1
    v._on_click(legal, Points(point_inds=[-1], xs=[], ys=[], trace_name=legal.name, trace_index=T["legal"]), None)
    np.testing.assert_array_equal(built.current, before)
    v._on_click(
        legal, Points(point_inds=[len(legal.x)], xs=[], ys=[], trace_name=legal.name, trace_index=T["legal"]), None
    )
    np.testing.assert_array_equal(built.current, before)


# ---------------------------------------------------------------------------- the 3-D view
def test_view_legend_lists_only_what_is_present_and_markers_wait(built):
    from sfwidgets.widgets import ComplexView
    from sfwidgets.widgets.complex_view import T

    v = ComplexView(built)
    data = v.figure.data
    listed = {n for n in T if data[T[n]].showlegend}
    assert "tetrahedra" not in listed and "triangles" in listed  # 3 drawings: no tetrahedra
    assert ("points" in listed) == bool((built.complex.sizes == 1).any())
    # thousands of vertex markers and not-asked rings would hide the fill: shown on demand
    assert data[T["vertices"]].visible == "legendonly" and data[T["unclassified"]].visible == "legendonly"
    tri = data[T["triangles"]]
    assert tri.opacity >= 0.99 and tri.lighting.diffuse == 0 and tri.lighting.ambient == 1


def test_view_and_static_figures_share_one_orientation():
    from sfwidgets.figures import corner_positions
    from sfwidgets.widgets.complex_view import embedding, first_camera

    E = embedding(3)
    cam = first_camera(3)
    up = np.array([cam["up"][k] for k in "xyz"])
    # drawing 1 on top, drawing 2 bottom left, drawing 3 bottom right, as simplex_figure draws them
    assert np.argmax(E @ up) == 0
    right = np.cross(-np.array([cam["eye"][k] for k in "xyz"]), up)
    assert E[1] @ right < 0 < E[2] @ right
    E4 = embedding(4)
    np.testing.assert_allclose(E4, corner_positions(4))
    assert np.argmax(E4[:, 2]) == 0 and first_camera(4)["up"] == dict(x=0.0, y=0.0, z=1.0)
    for n in (3, 4):
        np.testing.assert_allclose(np.linalg.norm(embedding(n)[0] - embedding(n)[1]), 1.0)


# ---------------------------------------------------------------------------- words
def test_progress_in_plain_words():
    from sfwidgets.widgets.progress_words import progress_words

    w = progress_words({"answered": 0, "settled": 0.2, "built": False}, has_oracle=True)
    assert w["answered"] == "0 questions answered." and "20 %" in w["sure"] and "Build" in w["next"]
    assert "oracle checks" in w["how"]
    w = progress_words({"answered": 1, "settled": 0.97, "built": True})
    assert w["answered"] == "1 question answered." and w["next"].startswith("You can stop now")
    assert "no oracle" in w["how"]
    w = progress_words({"answered": 60, "built": True, "agreement": 0.96, "balanced_accuracy": 0.8}, samples=500)
    assert "96 %" in w["sure"] and "80 % balanced accuracy" in w["sure"] and "500 random blends" in w["how"]
    assert w["next"].startswith("Keep answering")  # balanced accuracy still low
    w = progress_words({"answered": 60, "built": True, "agreement": 0.97})
    assert w["next"].startswith("You can stop now")
    assert progress_words({"answered": 5, "done": True})["next"].startswith("No more questions")


def test_carousel_sends_words_and_names(built):
    from sfwidgets.widgets import ClassifyCarousel

    c = ClassifyCarousel(built)
    assert c.names == list(built.names)
    words = c.progress["words"]
    assert words["answered"] == f"{len(built.answers)} questions answered."
    assert "agrees with the oracle" in words["sure"]


# ---------------------------------------------------------------------------- parts
def test_parts_of_the_complex(built):
    cx = built.complex
    labels = cx.component_of
    assert labels.shape == (len(cx),) and labels.min() == 0
    sizes = cx.part_sizes()
    assert len(sizes) == cx.n_components() and (np.diff(sizes[:, 0]) <= 0).all()  # biggest part first
    # a legal morph joins two points exactly when they are in one part
    W = built.sample(12, seed=4)
    parts = cx.parts_of(W)
    for i in range(1, len(W)):
        try:
            built.morph(W[0], W[i], steps=3)
            joined = True
        except ValueError:
            joined = False
        assert joined == (parts[0] == parts[i])
    assert (cx.parts_of(np.array([[2.0, -1.0, 0.0]])) == -1).all()


def test_morph_between_parts_says_which_examples_are_where(built):
    from sfwidgets.widgets import TugCanvas
    from sfwidgets.widgets.parts_words import Parts

    t = TugCanvas(built)
    parts = t.parts()
    assert isinstance(parts, Parts) and parts.n_regions >= 2, "the hands family at 60 answers has 2 parts"
    here = t._part_of(built.current)
    away = [i for i, p in enumerate(parts.of_example) if p != here]
    assert away and t.reachable == [bool(p == here) for p in parts.of_example]
    t._handle_custom_msg({"type": "morph", "to": away[0]}, [])
    msg = t.status
    assert msg.startswith(f"Could not play that morph. No legal morph reaches {t.names[away[0]]}")
    assert "simplices" not in msg and "component" not in msg and "Reset to" in msg
    assert "separate parts" in t.parts_text and t.names[away[0]] in t.parts_text
    t._handle_custom_msg({"type": "morph", "to": "sample"}, [])
    assert t.morph_path is not None and t.status == ""


def test_view_names_and_colours_the_parts(built):
    from sfwidgets.widgets import ComplexView
    from sfwidgets.widgets.complex_view import PART_COLORS, T

    v = ComplexView(built)
    assert "2 separate parts" in v.parts_note.value and "stray point" in v.parts_note.value
    assert v.color_parts.layout.display == ""  # offered: the region has several parts
    tri = v.figure.data[T["triangles"]]
    assert tri.facecolor is None
    v.color_parts.value = True
    colours = set(v.figure.data[T["triangles"]].facecolor)
    assert colours == set(PART_COLORS[:2])
    v.color_parts.value = False
    assert v.figure.data[T["triangles"]].facecolor is None


def test_view_colours_the_parts_of_a_solid():
    """4 drawings: the tetrahedra's outer faces take the colour of their tetrahedron's part."""
    from sfwidgets.complex import SimplicialComplex
    from sfwidgets.widgets import ComplexView
    from sfwidgets.widgets.complex_view import PART_COLORS, T

    t = np.linspace(0, 2 * np.pi, 16, endpoint=False)
    fam = Family(
        [
            sf.Drawing([np.c_[np.cos(t) * (1 + a), np.sin(t) * (1 + b)]], closed=[True])
            for a, b in [(0, 0), (0.5, 0), (0, 0.5), (0.4, 0.4)]
        ]
    )
    eye = np.eye(4)
    # two tetrahedra at corners 0 and 1 (the one at corner 0 split in two): two parts, 2 + 1 simplices

    def near(c):
        return [eye[c]] + [0.7 * eye[c] + 0.3 * eye[o] for o in range(4) if o != c]

    pts = np.array(near(0) + near(1) + [0.7 * eye[0] + 0.15 * (eye[1] + eye[2])])
    fam.complex = SimplicialComplex(pts, [(0, 1, 2, 8), (0, 2, 3, 8), (4, 5, 6, 7)])
    v = ComplexView(fam)
    assert "2 separate parts" in v.parts_note.value and v.color_parts.layout.display == ""
    tet = v.figure.data[T["tetrahedra"]]
    assert tet.facecolor is None and len(tet.i) == 6 + 4  # the outer faces: the split one has 6
    v.color_parts.value = True
    faces = np.c_[tet.i, tet.j, tet.k]
    colours = np.array(tet.facecolor)
    assert len(colours) == len(faces)
    in_first = (faces < 4).all(axis=1) | (faces == 8).any(axis=1)
    part_of_first = fam.complex.component_of[0]
    assert set(colours[in_first]) == {PART_COLORS[part_of_first]}
    assert set(colours[~in_first]) == {PART_COLORS[1 - part_of_first]}
    v.color_parts.value = False
    assert v.figure.data[T["tetrahedra"]].facecolor is None
