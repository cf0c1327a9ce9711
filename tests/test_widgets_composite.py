"""Kernel-side tests of the widgets on composite families (no browser): the member selectors of
the carousel and the 3-D view, re-targeting, the shared current point, the tug canvas on the
whole drawing of a union and of a product, the Studio, and the errors.

Messages from the browser go through ipywidgets' own comm entry points (`_handle_custom_msg`,
`set_state`), as in test_widgets_kernel.py.
"""

from __future__ import annotations

import logging

import numpy as np
import pytest

import sfwidgets as sf
from sfwidgets.composite import ProductFamily, UnionFamily
from sfwidgets.widgets import ClassifyCarousel, ComplexView, Studio, TugCanvas
from sfwidgets.widgets.complex_view import T
from sfwidgets.widgets.serialize import array_from_json, array_to_json
from test_product import EYE_RULE, EYES, MOUTH_RULE, MOUTHS, N_EYES
from test_union import DRAWINGS, RULE, SUBSETS

E = np.eye(9)


def send(widget, content):
    widget._handle_custom_msg(content, [])


def js_weights(w, seq, **extra):
    enc = array_to_json(np.asarray(w, dtype=np.float64))
    return {"weights": {**enc, "buffer": bytes(enc["buffer"])}, "seq": seq, **extra}


def click(view, trace, i):
    view.figure._js2py_pointsCallback = {
        "event_type": "plotly_click",
        "points": {"xs": [0.0], "ys": [0.0], "point_indexes": [i], "trace_indexes": [T[trace]]},
    }


def new_union(**kwargs):
    return UnionFamily(DRAWINGS, subsets=SUBSETS, oracle=RULE.check, max_level=3, **kwargs)


def new_face():
    eyes = sf.Family(EYES, oracle=EYE_RULE.check, max_level=3)
    mouth = sf.Family(MOUTHS, oracle=MOUTH_RULE.check, max_level=3)
    return ProductFamily([eyes, mouth], names=["eyes", "mouth"])


@pytest.fixture(scope="module")
def built_union():
    u = new_union()
    u.classify_with(budget=90)
    u.build()
    return u


@pytest.fixture(scope="module")
def built_face():
    p = new_face()
    p.classify_with(budget=120)
    p.build()
    return p


# ---------------------------------------------------------------------------- the composites' member API


def test_member_labels_weights_and_errors():
    u = new_union()
    assert u.member_word == "subset"
    assert u.member_labels() == [
        "Subset 1: drawings 0, 1, 2, 3",
        "Subset 2: drawings 2, 3, 4, 5",
        "Subset 3: drawings 4, 5, 6, 7",
        "Subset 4: drawings 0, 6, 7, 8",
    ]
    w = 0.25 * E[2] + 0.75 * E[3]  # on the edge subsets 0 and 1 share
    np.testing.assert_array_equal(u.member_weights(0, w), [0, 0, 0.25, 0.75])
    np.testing.assert_array_equal(u.member_weights(1, w), [0.25, 0.75, 0, 0])
    assert u.member_weights(2, w) is None and u.member_weights(3, w) is None
    np.testing.assert_array_equal(u.with_member(1, [0, 0, 0.5, 0.5]), 0.5 * E[4] + 0.5 * E[5])
    assert u.question_id(2, 5) == u.member_question(u.question_id(2, 5))[1] + u.question_id(2, 0)
    with pytest.raises(IndexError, match="subset 4 does not exist: there are 4"):
        u.check_member(4)
    with pytest.raises(TypeError, match="must be an int"):
        u.check_member("1")
    with pytest.raises(ValueError, match="weights of subset 1 must have 4 weights"):
        u.with_member(1, [1.0, 0.0])

    p = new_face()
    assert p.member_labels() == ["Part: eyes", "Part: mouth"] and p.member_word == "part"
    w = p.join([[0.5, 0.5, 0, 0], [0, 0, 1.0, 0]])
    np.testing.assert_array_equal(p.member_weights(1, w), [0, 0, 1, 0])
    np.testing.assert_array_equal(p.with_member(0, [0, 1.0, 0, 0], w), p.join([[0, 1, 0, 0], [0, 0, 1, 0]]))
    np.testing.assert_array_equal(p.example_configurations(), np.c_[np.eye(4), np.eye(4)])
    assert p.owners(N_EYES + 2) == [(1, 2)] and p.owner_counts.tolist() == [1] * p.template.n_points
    np.testing.assert_array_equal(p.part_point_indices(1), N_EYES + np.arange(12))
    with pytest.raises(ValueError, match=r"weights of part 1 \(mouth\) must have 4 weights"):
        p.with_member(1, [1.0])


def test_the_members_current_follows_the_composites():
    u = new_union()
    u.current = 0.5 * E[2] + 0.5 * E[3]
    np.testing.assert_array_equal(u.families[0].current, [0, 0, 0.5, 0.5])
    np.testing.assert_array_equal(u.families[1].current, [0.5, 0.5, 0, 0])
    before = np.array(u.families[2].current)
    u.current = E[8]  # only subset 3 has drawing 8: the others keep their current point
    np.testing.assert_array_equal(u.families[3].current, [0, 0, 0, 1])
    np.testing.assert_array_equal(u.families[2].current, before)

    p = new_face()
    p.current = p.join([[0.2, 0.8, 0, 0], [0, 0, 0, 1.0]])
    np.testing.assert_array_equal(p.parts[0].current, [0.2, 0.8, 0, 0])
    np.testing.assert_array_equal(p.parts[1].current, [0, 0, 0, 1])


# ---------------------------------------------------------------------------- carousel


def test_carousel_authors_one_subset_at_a_time():
    u = new_union()
    c = ClassifyCarousel(u, cards=3)
    assert c.member_word == "Subset" and c.member_labels == u.member_labels()
    assert c.member == u.member_question(u.pending.id)[0]  # the subset the union asks next
    c.member = 2
    fam = u.families[2]
    assert c.target is fam
    assert [x["id"] for x in c.cards] == [u.question_id(2, q.id) for q in fam.upcoming(3)]
    assert len(c.examples) == 4 and c.progress["member"] == 2
    np.testing.assert_array_equal(array_from_json(c.examples[3]), DRAWINGS[7].points)
    # answers by message land in subset 2, through the union (its undo history and shared copies)
    for legal in (True, False, True):
        qid = c.cards[0]["id"]
        send(c, {"type": "answer", "id": qid, "legal": legal})
        assert (qid, legal) in u.answers
    assert len(fam.answers) >= 3 and all(len(u.families[s].answers) <= 1 for s in (0, 3))
    assert c.progress["answered"] == len(fam.answers)
    # switch to subset 0: its cards, its examples; answer there
    c.member = 0
    assert [x["id"] for x in c.cards] == [u.question_id(0, q.id) for q in u.families[0].upcoming(3)]
    np.testing.assert_array_equal(array_from_json(c.examples[1]), DRAWINGS[1].points)
    qid = c.cards[0]["id"]
    send(c, {"type": "answer", "id": qid, "legal": True})
    assert u.member_question(qid)[0] == 0 and (u.member_question(qid)[1], True) in u.families[0].answers
    # a card of subset 2 (no longer shown) is stale now
    stale = u.question_id(2, u.families[2].pending.id)
    assert c.apply_answer(stale, True) is False


def test_a_shared_question_answered_in_one_subset_reaches_the_other():
    u = new_union()
    c = ClassifyCarousel(u, member=1, cards=170)  # every open point of its level-3 grid (165 points)
    shared = [x for x in c.cards if len(u.subsets_of(u.question(x["id"]).weights)) > 1]
    assert shared, "subset 1 asks about a point on a face another subset has"
    qid = shared[0]["id"]
    w = u.question(qid).weights
    send(c, {"type": "answer", "id": qid, "legal": False})
    other = [s for s in u.subsets_of(w) if s != 1][0]
    ids, W, _ = u.families[other].sample_points(u.max_level)
    local = int(ids[np.flatnonzero(np.all(u.embed(other, W) == w, axis=1))[0]])
    assert (local, False) in u.families[other].answers


def test_carousel_undo_is_the_composites_and_stale_undos_are_ignored():
    u = new_union()
    c = ClassifyCarousel(u, member=3)
    q0 = c.cards[0]["id"]
    send(c, {"type": "answer", "id": q0, "legal": True})
    q1 = c.cards[0]["id"]
    send(c, {"type": "answer", "id": q1, "legal": False})
    v = c.progress["answers_version"]
    assert v == u.answers_version
    send(c, {"type": "undo", "version": v - 1})  # the view had not seen the second answer
    assert (q1, False) in u.answers
    send(c, {"type": "undo", "version": True})  # not an int
    assert (q1, False) in u.answers
    send(c, {"type": "undo", "version": v})
    assert (q1, False) not in u.answers and (q0, True) in u.answers
    assert c.cards[0]["id"] == q1  # asked again


def test_carousel_on_a_product_shows_the_part_drawings():
    p = new_face()
    c = ClassifyCarousel(p, member=1)
    assert c.member_labels == ["Part: eyes", "Part: mouth"] and c.member_word == "Part"
    assert c.topology["counts"] == [12] and len(array_from_json(c.cards[0]["points"])) == 12
    c.member = 0
    assert c.topology["counts"] == [20, 8, 8] and len(array_from_json(c.cards[0]["points"])) == 36
    send(c, {"type": "answer", "id": c.cards[0]["id"], "legal": True})
    assert len(p.parts[0].answers) == 1 and len(p.parts[1].answers) == 0
    # build through the carousel: the part's agreement with its oracle shows
    p.classify_with(budget=80)
    send(c, {"type": "build"})
    assert p.parts[0].complex is not None and 0.0 <= c.progress["agreement"] <= 1.0


def test_carousel_done_text_names_the_subsets_still_open():
    u = UnionFamily(DRAWINGS[:5], subsets=[(0, 1, 2), (2, 3, 4)], max_level=1)
    c = ClassifyCarousel(u, member=0)
    while u.families[0].pending is not None:
        send(c, {"type": "answer", "id": c.cards[0]["id"], "legal": True})
    assert c.cards == []
    assert c.status == "No more questions in this subset. Still open: Subset 2: drawings 2, 3, 4."


def test_carousel_member_errors():
    u = new_union()
    with pytest.raises(IndexError, match="subset 7 does not exist"):
        ClassifyCarousel(u, member=7)
    fam = sf.Family(DRAWINGS[:3])
    with pytest.raises(ValueError, match="member=1 is for a UnionFamily or ProductFamily"):
        ClassifyCarousel(fam, member=1)
    c = ClassifyCarousel(u, member=1)
    with pytest.raises(Exception, match="subset 9 does not exist"):
        c.member = 9
    assert c.member == 1
    # a bad member from the browser is rejected and the view keeps the old one
    c.set_state({"member": 12})
    assert c.member == 1 and c.target is u.families[1]
    plain = ClassifyCarousel(fam)
    assert plain.member_labels == [] and plain.member == 0
    with pytest.raises(Exception, match="has no members"):
        plain.member = 1


# ---------------------------------------------------------------------------- 3-D view


def test_complex_view_shows_one_subset_and_switches(built_union):
    u = built_union
    v = ComplexView(u, member=1)
    assert [o for o, _ in v.member_select.options] == u.member_labels()
    assert v.member_select.description == "Subset" and v.member_select in v.children
    fam = u.families[1]
    ids, W, status = fam.sample_points()
    assert len(v.figure.data[T["legal"]].customdata) == int((status == 1).sum())
    assert (
        list(v.figure.data[T["vertices"]].customdata)
        == np.unique(fam.complex.simplex_array[fam.complex.simplex_array >= 0]).tolist()
    )
    assert "Subset 2: drawings 2, 3, 4, 5" in v.figure.layout.title.text
    # the dropdown re-targets the same figure (no new widget)
    fig = v.figure
    v.member_select.value = 3
    assert v.member == 3 and v.target is u.families[3] and v.figure is fig
    assert (
        list(v.figure.data[T["legal"]].customdata)
        == u.families[3].sample_points()[0][u.families[3].sample_points()[2] == 1].tolist()
    )
    assert v.figure.data[T["examples"]].text == ("drawing 1", "drawing 7", "drawing 8", "drawing 9")


def test_complex_view_current_follows_the_union_and_a_click_sets_it(built_union):
    u = built_union
    v = ComplexView(u, member=0)
    u.current = E[1]  # only subset 0 has drawing 1
    x, y, z = v._xyz([0, 1.0, 0, 0])
    assert v.figure.data[T["current"]].x == pytest.approx(tuple(x))
    v.member = 2
    assert v.figure.data[T["current"]].x == ()
    assert "not in this subset" in v.status.value
    # a click on a vertex of subset 2's complex makes that drawing the union's current one
    vid = v.figure.data[T["vertices"]].customdata[5]
    click(v, "vertices", 5)
    np.testing.assert_allclose(u.current, u.embed(2, u.families[2].complex.points[vid]), atol=1e-12)
    np.testing.assert_allclose(u.families[2].current, u.families[2].complex.points[vid], atol=1e-12)
    assert v.figure.data[T["current"]].x != () and v.status.value == ""


def test_complex_view_on_a_product_changes_only_the_shown_part(built_face, caplog):
    p = built_face
    v = ComplexView(p, member=1)
    assert v.member_select.description == "Part"
    start = p.join([p.parts[0].complex.points[0], p.parts[1].complex.points[0]])
    p.current = start
    vid = v.figure.data[T["vertices"]].customdata[7]
    click(v, "vertices", 7)
    np.testing.assert_array_equal(p.split(p.current)[0], p.split(start)[0])
    np.testing.assert_allclose(p.split(p.current)[1], p.parts[1].complex.points[vid], atol=1e-12)
    # an illegal mouth sample is not selected
    ids, W, status = p.parts[1].sample_points()
    illegal = W[status == -1]
    k = int(np.flatnonzero(~p.parts[1].complex.contains(illegal))[0])
    before = np.array(p.current)
    with caplog.at_level(logging.WARNING, logger="sfwidgets.widgets"):
        click(v, "illegal", k)
    np.testing.assert_array_equal(p.current, before)
    assert "not selected" in v.status.value


def test_complex_view_member_errors(built_union):
    with pytest.raises(IndexError, match="subset 4 does not exist"):
        ComplexView(built_union, member=4)
    with pytest.raises(ValueError, match="is for a UnionFamily or ProductFamily"):
        ComplexView(sf.Family(DRAWINGS[:3]), member=0)
    v = ComplexView(built_union)
    with pytest.raises(Exception, match="subset -1 does not exist"):
        v.member = -1


def test_complex_view_on_a_six_drawing_subset_has_corners():
    u = UnionFamily(DRAWINGS[:8], subsets=[(0, 1, 2), (2, 3, 4, 5, 6, 7)], max_level=1)
    v = ComplexView(u, member=0)
    assert v.corner_select is None
    v.member = 1
    assert v.corner_select is not None and len(v.corner_select.options) == 6
    assert v._corner_box in v.children
    v.member = 0
    assert v.corner_select is None and v._corner_box not in v.children


# ---------------------------------------------------------------------------- tug canvas on the whole drawing


def test_tug_canvas_on_a_union_sends_the_merged_complex(built_union):
    u = built_union
    t = TugCanvas(u)
    arr = u.space.tug_arrays()
    g = t.geometry
    assert "factors" not in g and g["nD"] == 9 and g["nSimplices"] == len(u.complex)
    np.testing.assert_array_equal(array_from_json(g["points"]), arr["points"])
    np.testing.assert_array_equal(array_from_json(g["basis"]), arr["basis"])
    # a tug across subsets, sent as the browser would: becomes the union's current point
    start = 0.5 * E[1] + 0.5 * E[2]
    w = u.tug(start, 14, DRAWINGS[4].points[14], max_iter=200)
    t.set_state({"weights": js_weights(w, 3)})
    np.testing.assert_array_equal(u.current, w / w.sum())
    assert t.current["seq"] == 3 and 1 in u.subsets_of(u.current)
    assert t.names == [f"drawing {i + 1}" for i in range(9)]


def test_tug_canvas_on_a_product_sends_one_geometry_per_factor(built_face):
    p = built_face
    t = TugCanvas(p)
    g = t.geometry
    assert g["nD"] == 8 and g["nPoints"] == p.template.n_points and len(g["factors"]) == 2
    for i, (f, part) in enumerate(zip(g["factors"], p.parts)):
        arr = part.space.tug_arrays()
        assert f["offset"] == 4 * i and f["nD"] == 4 and f["nPoints"] == part.template.n_points
        np.testing.assert_array_equal(array_from_json(f["simplices"]), arr["simplices"])
        np.testing.assert_array_equal(array_from_json(f["basis"]), arr["basis"])
        np.testing.assert_array_equal(array_from_json(f["wholeOf"]), p.part_point_indices(i))
    np.testing.assert_array_equal(array_from_json(g["nOwners"]), np.ones(p.template.n_points))
    assert len(t.examples) == 4 and t.topology["counts"] == [20, 8, 8, 12]
    np.testing.assert_array_equal(array_from_json(t.examples[2]), p.render(p.example_configurations()[2]).points)


def test_product_weights_from_the_browser_are_checked_part_by_part(built_face, caplog):
    p = built_face
    t = TugCanvas(p)
    start = p.join([p.parts[0].complex.points[0], p.parts[1].complex.points[0]])
    p.current = start
    lip = N_EYES + 3
    w = p.tug(start, lip, p.render(start).points[lip] + [0.0, 30.0])
    t.set_state({"weights": js_weights(w, 4)})
    np.testing.assert_array_equal(p.current, w)
    np.testing.assert_array_equal(p.split(p.current)[0], p.split(start)[0])
    np.testing.assert_array_equal(array_from_json(t.current["points"]), p.render(w).points)
    # the mouth outside its complex: only the mouth is projected, the eyes stay
    _, W, status = p.parts[1].sample_points()
    bad = W[status == -1][np.flatnonzero(~p.parts[1].complex.contains(W[status == -1]))[0]]
    with caplog.at_level(logging.WARNING, logger="sfwidgets.widgets"):
        t.set_state({"weights": js_weights(p.with_member(1, bad, w), 5)})
    assert "outside part(s) ['mouth']" in caplog.text
    assert bool(p.contains(p.current[None])[0]) and t.current["seq"] == 5
    np.testing.assert_array_equal(p.split(p.current)[0], p.split(w)[0])
    # not convex per part, or the wrong length: dropped with a warning, seq still echoed
    before = np.array(p.current)
    caplog.clear()
    with caplog.at_level(logging.WARNING, logger="sfwidgets.widgets"):
        t.set_state({"weights": js_weights(np.r_[np.full(4, 0.5), np.eye(4)[0]], 6)})
        t.set_state({"weights": js_weights(np.ones(4) / 4, 7)})
    assert "part 0 (eyes) are not convex" in caplog.text and "must have 8 entries" in caplog.text
    np.testing.assert_array_equal(p.current, before)
    assert t.current["seq"] == 7


def test_product_canvas_buttons(built_face):
    p = built_face
    t = TugCanvas(p, morph_steps=9)
    send(t, {"type": "sample"})
    assert bool(p.contains(p.current[None])[0])
    send(t, {"type": "reset", "index": 3})
    np.testing.assert_array_equal(p.current, t._example_weights(3))
    assert bool(p.contains(p.current[None])[0])
    send(t, {"type": "reset", "index": 4})  # no example 4: ignored
    np.testing.assert_array_equal(p.current, t._example_weights(3))
    send(t, {"type": "morph", "to": "sample"})
    W = array_from_json(t.morph_path["weights"])
    assert W.shape == (9, 8) and bool(p.contains(W).all())
    np.testing.assert_allclose(W[0], t._example_weights(3), atol=1e-9)
    np.testing.assert_allclose(array_from_json(t.morph_path["points"]), p.render_batch(W), atol=1e-4)


def test_product_canvas_before_a_build_and_after_a_part_build():
    p = new_face()
    t = TugCanvas(p)
    assert t.geometry is None and "Build" in t.status
    p.classify_with(budget=60)
    p.parts[0].build()
    assert t.geometry is None  # the mouth has no complex yet
    p.parts[1].build()  # built on its own, not through the product: the canvas still follows
    assert t.geometry is not None and len(t.geometry["factors"]) == 2


def test_product_rebuild_sends_the_canvas_geometry_once():
    p = new_face()
    p.classify_with(budget=60)
    p.build()
    t = TugCanvas(p)
    sent = []
    t.observe(lambda change: sent.append(change["new"]["version"]), names="geometry")
    p.classify_with(budget=20)
    p.build()
    assert sent == [p.complex_version]  # not once per part and again for the product
    p.parts[1].classify_with(budget=15)
    p.parts[1].build()  # a part built on its own with new answers still reaches the canvas
    assert len(sent) == 2


# ---------------------------------------------------------------------------- studio


def test_studio_on_a_union_shares_the_member_and_the_current_point(built_union):
    u = built_union
    s = Studio(u, member=1)
    assert s.member == 1 and s.carousel.member == 1 and s.view.member == 1
    s.view.member_select.value = 2
    assert s.carousel.member == 2 and s.carousel.target is u.families[2]
    s.carousel.set_state({"member": 0})  # the carousel's own selector, from the browser
    assert s.view.member == 0 and s.member == 0
    # a tug in the canvas moves the union's current point; the view of subset 0 follows
    w = u.embed(0, u.families[0].complex.points[3])
    s.canvas.set_state({"weights": js_weights(w, 1)})
    x, _, _ = s.view._xyz(u.families[0].complex.points[3])
    assert s.view.figure.data[T["current"]].x == pytest.approx(tuple(x))
    with pytest.raises(ValueError, match="has no members"):
        Studio(sf.Family(DRAWINGS[:3])).member = 1
    s.close()
    assert s._member_link is None


def test_studio_on_a_product(built_face):
    s = Studio(built_face)
    s.member = 1
    assert s.view.target is built_face.parts[1] and s.carousel.topology["counts"] == [12]
    assert s.canvas.geometry is not None and len(s.canvas.geometry["factors"]) == 2


def test_composite_widgets_have_snapshots_and_stable_text(built_union, built_face):
    def bundle(w):
        b = w._repr_mimebundle_()
        return b[0] if isinstance(b, tuple) else b

    assert (
        repr(ClassifyCarousel(new_face())) == "ClassifyCarousel(2 parts, 0 answers, not built yet; showing Part: eyes)"
    )
    sizes = " x ".join(str(len(p.complex)) for p in built_face.parts)
    canvas = bundle(TugCanvas(built_face))
    assert (
        canvas["text/plain"] == f"TugCanvas(2 parts, {len(built_face.answers)} answers, complexes of {sizes} simplices)"
    )
    assert "current drawing" in canvas["image/svg+xml"]
    union_view = bundle(ComplexView(built_union, member=1))
    assert union_view["text/plain"].startswith(f"ComplexView({built_union.families[1].n_d} drawings")
