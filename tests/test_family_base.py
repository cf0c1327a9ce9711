"""The same call means the same on Family, UnionFamily and ProductFamily (one FamilyBase).

Defaults (sample's density), rendering, the argument errors (type and message), the scores'
signature and what they count, tugging and the build's snapping are asserted on all three.
"""

from __future__ import annotations

import inspect

import numpy as np
import pytest

import sfwidgets as sf
from sfwidgets.checks import ArgumentError, ArgumentTypeError
from sfwidgets.composite import ProductFamily, UnionFamily
from sfwidgets.family_base import DEFAULT_DENSITY_SCALE, FamilyBase
from sfwidgets.ops import sample as sample_complex
from test_product import EYE_RULE, EYES, MOUTH_RULE, MOUTHS
from test_union import DRAWINGS, RULE

KINDS = ("family", "union", "product")


def make(kind: str):
    if kind == "family":
        fam = sf.Family(DRAWINGS[:3], oracle=RULE.check, max_level=3, strategy="paper")
    elif kind == "union":
        fam = UnionFamily(
            DRAWINGS[:5], subsets=[(0, 1, 2), (2, 3, 4)], oracle=RULE.check, max_level=3, strategy="paper"
        )
    else:
        fam = ProductFamily(
            [
                sf.Family(EYES[:3], oracle=EYE_RULE.check, max_level=3, strategy="paper"),
                sf.Family(MOUTHS[:3], oracle=MOUTH_RULE.check, max_level=3, strategy="paper"),
            ],
            names=["eyes", "mouth"],
        )
    fam.classify_with(budget=40)
    fam.build()
    return fam


@pytest.fixture(scope="module", params=KINDS)
def fam(request):
    return FAMS[request.param]


def test_every_family_is_a_family_base(fam):
    assert isinstance(fam, FamilyBase)
    assert fam.ready and fam.n_weights == len(fam.current)


@pytest.mark.parametrize(
    "method",
    [
        "sample",
        "sample_drawings",
        "morph",
        "morph_drawings",
        "morph_svg",
        "morph_strip",
        "scores",
        "agreement",
        "balanced_accuracy",
        "render",
        "render_batch",
        "render_drawings",
        "check_config",
        "convex_configuration",
    ],
)
def test_the_shared_methods_have_one_signature(method):
    sigs = {
        k: inspect.signature(getattr(cls, method))
        for k, cls in (("family", sf.Family), ("union", UnionFamily), ("product", ProductFamily))
    }
    assert sigs["family"] == sigs["union"] == sigs["product"], sigs


def test_sample_defaults_to_the_scaled_density_everywhere(fam):
    """density=None (the default) means rho = 1000 / h on every family; a product passes it to
    every part, which applies its own h (it used to pass 1.0)."""
    for cls in (sf.Family, UnionFamily, ProductFamily):
        assert inspect.signature(cls.sample).parameters["density"].default is None
    np.testing.assert_array_equal(fam.sample(60, seed=4), fam.sample(60, seed=4, density=None))
    if isinstance(fam, ProductFamily):
        seeds = [int(c.generate_state(1)[0]) for c in np.random.SeedSequence(4).spawn(2)]
        for density in (None, 1.0):
            got = fam.split(fam.sample(60, seed=4, density=density))
            for part, s, block in zip(fam.parts, seeds, got):
                np.testing.assert_array_equal(block, part.sample(60, seed=s, density=density))
        return
    level = fam.level if isinstance(fam, UnionFamily) else fam.complex.hierarchy.level
    want = sample_complex(fam.complex, 60, np.random.default_rng(4), density=DEFAULT_DENSITY_SCALE * 2.0**level)
    np.testing.assert_array_equal(fam.sample(60, seed=4), want)
    want1 = sample_complex(fam.complex, 60, np.random.default_rng(4), density=1.0)
    np.testing.assert_array_equal(fam.sample(60, seed=4, density=1.0), want1)


def test_render_render_batch_and_render_drawings_agree(fam):
    W = fam.sample(5, seed=2)
    P = fam.render_batch(W)
    assert P.shape == (5, fam.template.n_points, 2)
    for w, p, d in zip(W, P, fam.render_drawings(W)):
        np.testing.assert_allclose(fam.render(w).points, p, rtol=0, atol=1e-12)
        np.testing.assert_array_equal(d.points, p)
        assert d.style == fam.template.style
    np.testing.assert_allclose(fam.render_batch(W[0]), P[:1], rtol=0, atol=1e-12)  # one row: a batch of one


def error_of(call, *args):
    try:
        call(*args)
    except Exception as exc:  # noqa: BLE001 - the point is comparing what each family raises
        return type(exc), str(exc)
    raise AssertionError("no error raised")


def test_bad_shapes_raise_the_same_error_everywhere():
    for kind in KINDS:
        f, n = FAMS[kind], FAMS[kind].n_weights
        assert error_of(f.render, np.ones(1)) == (ValueError, f"render() needs {n} weights, got shape (1,)")
        assert error_of(f.render_batch, np.ones((2, 1))) == (
            ValueError,
            f"render_batch() needs weights of shape (k, {n}), got (2, 1)",
        )


BAD_CALLS = {
    "sample k float": lambda f: f.sample(1.5),
    "sample k negative": lambda f: f.sample(-1),
    "sample k bool": lambda f: f.sample(True),
    "sample seed": lambda f: f.sample(2, seed=-3),
    "sample_drawings k": lambda f: f.sample_drawings(2.0),
    "scores n": lambda f: f.scores(batch=len, n=0),
    "agreement seed": lambda f: f.agreement(batch=len, seed=1.5),
    "morph_drawings steps": lambda f: f.morph_drawings(f.current, f.current, steps=1),
    "morph_svg duration": lambda f: f.morph_svg(f.current, f.current, duration=0.0),
    "morph_strip cell": lambda f: f.morph_strip(f.current, f.current, cell=-1.0),
    "upcoming k": lambda f: f.upcoming(-1),
    "classify_with budget": lambda f: f.classify_with(lambda d: True, budget=1.5),
}


@pytest.mark.parametrize("what", sorted(BAD_CALLS))
def test_bad_arguments_raise_the_same_error_everywhere(what):
    got = {kind: error_of(BAD_CALLS[what], FAMS[kind]) for kind in KINDS}
    assert got["family"] == got["union"] == got["product"], got
    assert issubclass(got["family"][0], (ArgumentError, ArgumentTypeError))


@pytest.mark.parametrize("bad", [[0.5, 0.5], "x", None])
def test_bad_weights_raise_argument_errors_everywhere(bad):
    for kind in KINDS:
        f = FAMS[kind]
        for call, args in (
            (f.tug_result, (bad, 0, (0.0, 0.0))),
            (f.morph, (bad, f.current)),
            (f.check_config, ("w", bad)),
        ):
            with pytest.raises(ArgumentError):
                call(*args)
    for kind in KINDS:  # not convex: the same message form, naming the piece for a product
        f = FAMS[kind]
        w = np.array(f.current, dtype=np.float64)
        w[0] += 0.5
        t, m = error_of(f.convex_configuration, w)
        assert t is ArgumentError and "are not convex (>= 0, sum 1)" in m
        assert ("of part 0 (eyes)" in m) == (kind == "product")


def test_scores_count_the_same_way(fam):
    s = fam.scores(batch=lambda P: np.ones(len(P), dtype=bool), n=400, seed=1)
    assert s.n_legal == 400 and s.n_illegal == 0
    assert s.agreement == pytest.approx(fam.agreement(batch=lambda P: np.ones(len(P), dtype=bool), n=400, seed=1))
    assert 0.0 < s.agreement <= 1.0 and s.agreement == s.legal_recall


def test_tug_result_and_tug_agree(fam):
    w = fam.sample(1, seed=3)[0]
    target = fam.render(w).points[0] + [5.0, -3.0]
    res = fam.tug_result(w, 0, target)
    assert np.asarray(res.weights).shape == (fam.n_weights,)
    np.testing.assert_array_equal(fam.tug(w, 0, target), res.weights)
    assert fam.contains(np.asarray(res.weights)[None], tol=1e-7)[0]
    assert fam.outside_parts(res.weights, 1e-7) == []


def test_build_snaps_current_into_the_complex():
    for kind in KINDS:
        f = make(kind)
        W = np.eye(f.n_weights) if kind != "product" else f.example_configurations()
        outside = [w for w in W if not f.contains(w[None])[0]]
        if not outside:
            continue
        f.current = outside[0]
        f.answer(f.answers[0][0], f.answers[0][1])  # stale, so that build runs again
        f.build()
        assert f.contains(np.asarray(f.current)[None])[0], kind


FAMS = {kind: make(kind) for kind in KINDS}
