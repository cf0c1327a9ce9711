"""Bad arguments at the public boundary (issue #20, items 6, 7, 8 and 14): every one is refused
with a message naming the argument and the value, the same way on Family, UnionFamily and
ProductFamily, and nothing the user already did is lost. Each test below failed before
`sfwidgets/checks.py` (a value was truncated, coerced, silently ignored, or failed later with
an unrelated error); the hypothesis tests at the end draw from both sides of every boundary."""

from __future__ import annotations

import functools
import math
import time

import numpy as np
import pytest
import traitlets
from hypothesis import assume, given, settings
from hypothesis import strategies as st

import sfwidgets as sf
from strategies import bad_labels, bad_weights, good_labels, good_weights, huge_coordinates, non_finite, not_integers

SQUARE = np.array([[0, 0], [1, 0], [1, 1], [0, 1]], dtype=float)
STICK = np.array([[0, 2], [0.5, 2.5], [1, 2]], dtype=float)


def drawing(shift, scale=1.0) -> sf.Drawing:
    s = np.asarray(shift, dtype=float)
    return sf.Drawing([SQUARE * scale + s, STICK * scale + s], closed=[True, False])


def drawings():
    return [drawing((0, 0)), drawing((4, 0)), drawing((0, 4), scale=1.5)]


def fresh(kind: str):
    """A small family of each kind (3 drawings, paper order, level 3), not yet answered."""
    kw = dict(strategy="paper", max_level=3, seed=1)
    if kind == "family":
        return sf.Family(drawings(), **kw)
    if kind == "union":
        return sf.UnionFamily(drawings(), subsets=[(0, 1), (1, 2)], **kw)
    return sf.ProductFamily.from_drawings(drawings(), curve_groups=[[0], [1]], **kw)


@functools.cache
def built(kind: str):
    """The family of `fresh(kind)` with every point answered legal and the complex built."""
    fam = fresh(kind)
    fam.classify_with((lambda d: True) if kind != "product" else [lambda d: True] * 2, budget=100_000)
    fam.build()
    return fam


KINDS = ["family", "union", "product"]


def two_points(fam):
    """Two configurations inside the complex."""
    return fam.sample(1, seed=1)[0], fam.sample(1, seed=3)[0]


# ---------------------------------------------------------------------- 6: labels are booleans
@pytest.mark.parametrize("kind", KINDS)
@pytest.mark.parametrize("label", ["no", "yes", None, 2, float("nan"), [], 1.0])
def test_answer_refuses_labels_that_are_not_booleans(kind, label):
    fam = fresh(kind)
    q = fam.next_question()
    with pytest.raises(ValueError, match="legal must be True or False") as err:
        fam.answer(q.id, label)
    assert repr(label) in str(err.value)
    assert fam.answers == [] and fam.next_question().id == q.id  # nothing recorded


@pytest.mark.parametrize("kind", KINDS)
def test_answer_accepts_bools_numpy_bools_and_zero_one(kind):
    fam = fresh(kind)
    for label, want in [(True, True), (np.False_, False), (1, True), (np.int64(0), False)]:
        q = fam.next_question()
        fam.answer(q.id, label)
        assert fam.answers[-1] == (q.id, want) and type(fam.answers[-1][1]) is bool


@pytest.mark.parametrize("kind", KINDS)
@pytest.mark.parametrize("reply", ["no", None, 2, float("nan"), []])
def test_classify_with_refuses_oracle_answers_that_are_not_booleans(kind, reply):
    fam = fresh(kind)
    fam.classify_with(lambda d: True, budget=2)  # work already done: kept
    before = list(fam.answers)
    with pytest.raises(ValueError, match="the oracle's answer to question") as err:
        fam.classify_with(lambda d: reply, budget=5)
    assert repr(reply) in str(err.value)
    assert fam.answers == before


# ---------------------------------------------------------------------- 7: current is never None
@pytest.mark.parametrize("kind", KINDS)
def test_current_none_is_refused(kind):
    fam = fresh(kind)
    before = np.array(fam.current)
    with pytest.raises(traitlets.TraitError, match="current must (have|be)"):
        fam.current = None
    np.testing.assert_array_equal(fam.current, before)


# ---------------------------------------------------------------------- 8: no silent truncation
def _calls(kind):
    fam = built(kind)
    a, b = two_points(fam)
    target = fam.render(b).points[1]
    return {
        "sample(2.5)": (lambda: fam.sample(2.5), "k must be an integer"),
        "sample(k=True)": (lambda: fam.sample(True), "k must be an integer"),
        "morph(steps=2.5)": (lambda: fam.morph(a, b, steps=2.5), "steps must be an integer"),
        "tug(point_index=1.7)": (lambda: fam.tug(a, 1.7, target), "point_index must be an integer"),
        "tug(pinned=1.5)": (lambda: fam.tug(a, 1, target, pinned=1.5), "pinned point must be an integer"),
        "tug(max_iter=3.5)": (lambda: fam.tug(a, 1, target, max_iter=3.5), "max_iter must be an integer"),
        "question(1.7)": (lambda: fam.question(1.7), "question id must be an integer"),
        "upcoming(2.5)": (lambda: fam.upcoming(2.5), "k must be an integer"),
        "classify_with(budget=2.5)": (
            lambda: fam.classify_with(lambda d: True, budget=2.5),
            "budget must be an integer",
        ),
    }


CALLS = [
    "sample(2.5)",
    "sample(k=True)",
    "morph(steps=2.5)",
    "tug(point_index=1.7)",
    "tug(pinned=1.5)",
    "tug(max_iter=3.5)",
    "question(1.7)",
    "upcoming(2.5)",
    "classify_with(budget=2.5)",
]


@pytest.mark.parametrize("kind", KINDS)
@pytest.mark.parametrize("call", CALLS)
def test_floats_are_refused_where_integers_are_meant(kind, call):
    fn, message = _calls(kind)[call]
    fam = built(kind)
    n_answers = len(fam.answers)
    with pytest.raises(ValueError, match=message):
        fn()
    assert len(fam.answers) == n_answers


@pytest.mark.parametrize("kind", ["family", "union"])
@pytest.mark.parametrize("arg, message", [("seed", "seed must be an integer"), ("max_level", "max_level must be")])
def test_constructor_seed_and_max_level_are_not_truncated(kind, arg, message):
    kw = dict(strategy="paper", max_level=3, seed=1)
    kw[arg] = 2.5
    cls = sf.Family if kind == "family" else sf.UnionFamily
    extra = {} if kind == "family" else {"subsets": [(0, 1), (1, 2)]}
    with pytest.raises(ValueError, match=message):
        cls(drawings(), **extra, **kw)


def test_answer_and_sample_points_ids_are_not_truncated():
    fam = fresh("family")
    q = fam.next_question()
    with pytest.raises(ValueError, match="question id must be an integer"):
        fam.answer(q.id + 0.5, True)
    with pytest.raises(ValueError, match="level must be an integer"):
        fam.sample_points(level=1.5)
    assert fam.answers == []


@pytest.mark.parametrize("kind", KINDS)
def test_upcoming_negative_is_refused(kind):
    fam = fresh(kind)
    with pytest.raises(ValueError, match="k must be an integer >= 0, got -1"):
        fam.upcoming(-1)
    assert len(fam.upcoming(0)) == 0 and 1 <= len(fam.upcoming(3)) <= 3


@pytest.mark.parametrize("kind", KINDS)
def test_tug_of_no_point_is_refused(kind):
    fam = built(kind)
    with pytest.raises(ValueError, match="point_index must name at least one point"):
        fam.tug(two_points(fam)[0], [], np.zeros((0, 2)))


@pytest.mark.parametrize("kind", KINDS)
def test_tug_targets_are_checked_by_one_rule_for_every_kind(kind):
    """checks.check_tug_handles: a NaN target or one target for two points is refused by name,
    and nothing moves (a product's tug once passed a NaN on to its parts)."""
    fam = built(kind)
    w = two_points(fam)[0]
    fam.current = w
    before = np.array(fam.current)
    with pytest.raises(ValueError, match=r"target_xy .*nan|target_xy.*finite"):
        fam.tug(w, 1, [np.nan, 0.0])
    with pytest.raises(ValueError, match=r"target_xy must be \(2, 2\) finite coordinates, one \(x, y\) per handle"):
        fam.tug(w, [1, 2], [0.0, 0.0])
    np.testing.assert_array_equal(fam.current, before)


@pytest.mark.parametrize("kind", KINDS)
def test_tug_tolerance_nan_and_a_huge_pin_weight_are_refused(kind):
    fam = built(kind)
    a, b = two_points(fam)
    target = fam.render(b).points[1]
    with pytest.raises(ValueError, match="tol must be a finite number >= 0, got nan"):
        fam.tug(a, 1, target, tol=float("nan"))
    with pytest.raises(ValueError, match=r"pin_weight must be a finite number >= 0 and <= 1e\+06, got 1e\+300"):
        fam.tug(a, 1, target, pinned=[0], pin_weight=1e300)
    fam.tug(a, 1, target, pinned=[0], pin_weight=1e6)  # the bound itself works


@pytest.mark.parametrize("kind", ["family", "union"])
def test_agreement_of_no_samples_is_refused(kind):
    fam = built(kind)
    with pytest.raises(ValueError, match="n must be an integer >= 1, got 0"):
        fam.agreement(lambda d: True, n=0)


def test_morph_strip_cell_nan_is_refused():
    fam = built("family")
    a, b = two_points(fam)
    for cell in (float("nan"), float("inf"), 0.0, -5.0):
        with pytest.raises(ValueError, match="cell must be a finite number > 0"):
            fam.morph_strip(a, b, cell=cell)
    with pytest.raises(ValueError, match="cell must be"):
        sf.strip_svg(drawings(), cell=float("nan"))
    assert "nan" not in fam.morph_strip(a, b, cell=100.0)


def test_every_refusal_is_an_argument_error_a_value_error():
    fam = built("family")
    for fn in (lambda: fam.sample(2.5), lambda: fam.upcoming(-1), lambda: fam.tug(fam.sample(1)[0], 10**6, [0, 0])):
        with pytest.raises(sf.ArgumentError):
            fn()
    assert issubclass(sf.ArgumentError, ValueError)


def test_drawing_without_curves_is_refused():
    with pytest.raises(ValueError, match="a drawing needs at least one curve"):
        sf.Drawing([])


def test_points_of_a_tiny_drawing_do_not_collapse():
    """A drawing a few 1e-11 units across keeps its points (an absolute 1e-10 merge tolerance
    used to collapse it to one point)."""
    svg = '<svg xmlns="http://www.w3.org/2000/svg"><polyline points="0,0 3e-11,0 3e-11,3e-11 0,3e-11 0,6e-11"/></svg>'
    d = sf.read_svg(svg)
    assert d.n_points == 5
    np.testing.assert_allclose(d.points[2], [3e-11, 3e-11], rtol=1e-9)


@pytest.mark.parametrize("value", [1e16, 1e77, 1e155, -1e300])
def test_huge_coordinates_are_refused_by_name(value):
    with pytest.raises(ValueError, match=r"curve 1: point 2 = .* has a coordinate beyond \+-1e\+15"):
        sf.Drawing([SQUARE, np.array([[0, 0], [1, 1], [value, 0]])])


@pytest.mark.parametrize("kind", KINDS)
def test_huge_targets_of_tug_and_project_are_refused_by_name(kind):
    fam = built(kind)
    a, _ = two_points(fam)
    with pytest.raises(ValueError, match=r"target_xy: point 0 .* beyond \+-1e\+15"):
        fam.tug(a, 1, [1e77, 0.0])
    pts = np.array(fam.render(a).points)
    pts[3] = [0.0, 1e77]
    with pytest.raises(ValueError, match=r"point 3 .* beyond \+-1e\+15"):
        fam.project(pts)


def test_svg_with_huge_coordinates_is_an_svg_error():
    with pytest.raises(sf.SVGError, match=r"polyline.*beyond \+-1e\+15"):
        sf.read_svg('<svg xmlns="http://www.w3.org/2000/svg"><polyline points="0,0 1e20,0 5,5"/></svg>')


def test_drawing_arrays_cannot_change_under_a_family(tmp_path):
    ds = drawings()
    fam = sf.Family(ds, strategy="paper", max_level=3)
    with pytest.raises(ValueError, match="read-only"):
        ds[1].curves[0][0, 0] = 99.0
    fam.save(tmp_path / "f.fam.json")
    back = sf.Family.load(tmp_path / "f.fam.json")
    np.testing.assert_array_equal(back.example_points, fam.example_points)
    assert back.drawings == fam.drawings


@pytest.mark.parametrize("kind", KINDS)
def test_one_weight_tolerance_for_every_call(kind):
    """Weights whose sum is off by 1e-7 were accepted by morph and tug (tolerance 1e-6) and
    refused by the current trait (1e-9): now one tolerance, the same answer everywhere."""
    fam = built(kind)
    a, b = two_points(fam)
    off = a.copy()
    off[0] += 1e-7
    with pytest.raises(ValueError, match="convex weights"):
        fam.morph(off, b)
    with pytest.raises(ValueError, match="convex weights"):
        fam.tug(off, 1, [0.0, 0.0])
    with pytest.raises(traitlets.TraitError, match="convex weights"):
        fam.current = off
    within = a.copy()
    within[0] += 1e-10
    assert fam.morph(within, b, steps=3).shape[0] == 3


# ---------------------------------------------------------------------- 14: bounded requests
@pytest.mark.parametrize("kind", KINDS)
def test_unbounded_requests_are_refused_at_once(kind):
    """morph(steps=10**7) took 4.5 GB and sample_drawings(10**6) 5.9 GB; now each is refused
    before any work (the time is printed, not asserted)."""
    fam = built(kind)
    a, b = two_points(fam)
    cases = [
        (lambda: fam.morph(a, b, steps=10**7), "steps must be an integer >= 2 and <= 100,000"),
        (lambda: fam.morph_drawings(a, b, steps=10**7), "steps must be an integer >= 2 and <= 100,000"),
        (lambda: fam.sample(10**7), "k must be an integer >= 0 and <= 1,000,000"),
        (lambda: fam.sample_drawings(10**6), "1,000,000 drawings are more than the 100,000"),
        (lambda: fam.upcoming(10**7), "10,000,000 drawings are more than the 100,000"),
    ]
    for fn, message in cases:
        t = time.perf_counter()
        with pytest.raises(ValueError, match=message):
            fn()
        print(f"{kind}: refused in {1e3 * (time.perf_counter() - t):.2f} ms: {message}")


def test_the_points_budget_counts_the_drawings_points():
    many = [sf.Drawing([np.random.default_rng(i).normal(size=(2000, 2))]) for i in range(3)]
    fam = sf.Family(many, strategy="paper", max_level=2)
    fam.classify_with(lambda d: True, budget=1000)
    with pytest.raises(ValueError, match="6,000 drawings of 2,000 points are 12,000,000 points"):
        fam.sample_drawings(6000)
    assert len(fam.sample_drawings(3)) == 3


# ---------------------------------------------------------------------- hypothesis: both sides
@settings(max_examples=60)
@given(st.sampled_from(["family", "union"]), bad_labels)
def test_property_bad_labels_are_refused_and_nothing_is_recorded(kind, label):
    fam = built(kind)
    n = len(fam.answers)
    with pytest.raises(ValueError, match="legal must be True or False"):
        fam.answer(fam.answers[0][0], label)
    assert len(fam.answers) == n


@settings(max_examples=30)
@given(st.sampled_from(KINDS), good_labels)
def test_property_good_labels_are_accepted(kind, label):
    fam = fresh("family") if kind == "family" else built(kind)
    qid = fam.question(fam.answers[0][0] if fam.answers else fam.next_question().id).id
    fam.answer(qid, label)
    assert dict(fam.answers)[qid] is bool(label)
    fam.answer(qid, True)  # leave the built families as they were


@settings(max_examples=60)
@given(st.sampled_from(["family", "union"]), bad_weights(3))
def test_property_bad_weights_are_refused_by_every_call(kind, w):
    fam = built(kind)
    before = np.array(fam.current)
    with pytest.raises(traitlets.TraitError, match="current"):
        fam.current = w
    np.testing.assert_array_equal(fam.current, before)
    for call, name in [
        (lambda: fam.morph(w, before), "w_from"),
        (lambda: fam.morph(before, w), "w_to"),
        (lambda: fam.tug(w, 0, [0.0, 0.0]), "w"),
        (lambda: fam.sample(2, near=w), "near"),
    ]:
        with pytest.raises(ValueError, match=rf"^{name} "):
            call()


@settings(max_examples=30)
@given(st.sampled_from(["family", "union"]), good_weights(3))
def test_property_weights_within_the_tolerance_are_accepted(kind, w):
    fam = built(kind)
    before = fam.current
    fam.current = w
    np.testing.assert_allclose(fam.current.sum(), 1.0, atol=1e-15)
    assert fam.current.min() >= 0
    fam.current = before
    assert fam.sample(2, near=w, spread=0.5).shape == (2, 3)


@settings(max_examples=80)
@given(
    st.sampled_from(KINDS),
    not_integers,
    st.sampled_from(["sample", "steps", "point_index", "upcoming", "budget", "question"]),
)
def test_property_non_integers_are_refused_where_integers_are_meant(kind, value, where):
    assume(where != "point_index" or not isinstance(value, list))  # a list of handles is allowed
    fam = built(kind)
    a = two_points(fam)[0]
    calls = {
        "sample": lambda: fam.sample(value),
        "steps": lambda: fam.morph(a, a, steps=value),
        "point_index": lambda: fam.tug(a, value, [0.0, 0.0]),
        "upcoming": lambda: fam.upcoming(value),
        "budget": lambda: fam.classify_with(lambda d: True, budget=value),
        "question": lambda: fam.question(value),
    }
    names = {"sample": "k", "upcoming": "k", "question": "question id"}
    with pytest.raises(ValueError, match=f"{names.get(where, where)} must be an integer"):
        calls[where]()


@settings(max_examples=40)
@given(st.sampled_from(KINDS), st.integers(0, 40), st.integers(2, 30))
def test_property_integers_in_range_are_accepted(kind, k, steps):
    fam = built(kind)
    a, b = two_points(fam)
    assert fam.sample(k, seed=k).shape == (k, len(a))
    assert fam.morph(a, b, steps=steps).shape == (steps, len(a))
    assert len(fam.upcoming(k)) <= k


@settings(max_examples=40)
@given(huge_coordinates, st.booleans())
def test_property_huge_coordinates_are_refused(value, negative):
    v = -value if negative else value
    with pytest.raises(ValueError, match="beyond"):
        sf.Drawing([np.array([[0.0, 0.0], [v, 1.0]])])


@settings(max_examples=30)
@given(
    st.one_of(non_finite, st.floats(max_value=-1e-300), st.just(0.0)), st.sampled_from(["cell", "density", "spread"])
)
def test_property_positive_floats_refuse_nonpositive_and_non_finite(value, where):
    fam = built("family")
    a, b = two_points(fam)
    calls = {
        "cell": lambda: fam.morph_strip(a, b, frames=2, cell=value),
        "density": lambda: fam.sample(2, density=value),
        "spread": lambda: fam.sample(2, near=a, spread=value),
    }
    with pytest.raises(ValueError, match=f"{where} must be a finite number > 0"):
        calls[where]()
    assert math.isfinite(fam.sample(1, density=2.0)[0].sum())
