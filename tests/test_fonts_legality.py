"""The glyph rule on real type design: designed overlaps taken as given, changes ruled on; and the
scan for glyphs worth authoring."""

from pathlib import Path

import numpy as np
import pytest

import sfwidgets as sf
from sfwidgets.fonts import glyph_masters, glyph_rule, load_glyph_family, scan_glyphs

DATA = Path(__file__).parent / "data" / "fonts"
INTER = DATA / "Inter-subset.woff2"
RECURSIVE = DATA / "Recursive-subset.woff2"
MATERIAL = DATA / "MaterialSymbolsOutlined-subset.woff2"
INTER_LOCS = [{"wght": 100}, {"wght": 900}, {"opsz": 32}]
RECURSIVE_LOCS = [{"wght": 300}, {"wght": 1000}, {"CASL": 1}]


def moved(drawing, contour, f):
    """``drawing`` with contour ``contour``'s points replaced by f(points)."""
    pts = drawing.points.copy()
    a, b = drawing.offsets[contour], drawing.offsets[contour + 1]
    pts[a:b] = f(pts[a:b])
    return drawing.with_points(pts)


@pytest.mark.parametrize(
    ("path", "glyph", "locations"),
    [(INTER, g, INTER_LOCS) for g in "eR&y"] + [(RECURSIVE, g, RECURSIVE_LOCS) for g in "egS8"],
)
def test_designed_self_overlaps_are_given(path, glyph, locations):
    masters = glyph_masters(path, glyph, locations)
    designed, strict = glyph_rule(masters), glyph_rule(masters, designed=False)
    assert 0 in designed.self_overlapping  # the glyph is drawn as a self-crossing contour
    stack = np.stack([d.points for d in masters])
    assert designed.check_batch(stack).all()
    assert not strict.check_batch(stack).any()  # the strict rule calls every master illegal
    w = np.random.default_rng(0).dirichlet(np.ones(len(masters)), 16)
    assert designed.check_batch(np.einsum("km,mnd->knd", w, stack)).all()


def test_a_contour_that_becomes_self_intersecting_is_illegal():
    (m,) = glyph_masters(RECURSIVE, "l", [{}])
    rule = glyph_rule([m])
    assert rule.self_overlapping == () and rule.check(m)
    n = m.counts[0]
    tangled = moved(m, 0, lambda p: np.roll(p, 0, axis=0)[np.r_[0 : n // 2, n - 1 : n // 2 - 1 : -1]])
    assert not rule.check(tangled)
    assert not glyph_rule([m], designed=False).check(tangled)


def test_an_overlap_that_disappears_or_appears_is_illegal():
    (a,) = glyph_masters(RECURSIVE, "a", [{}])  # bowl and stem drawn overlapping
    rule = glyph_rule([a])
    assert rule.together == ((0, 1),) and rule.check(a)
    apart = moved(a, 1, lambda p: p + [5000.0, 0.0])
    assert not rule.check(apart)  # the designed overlap disappeared
    assert glyph_rule([a], designed=False).check(apart)  # the strict rule does not see it
    (o,) = glyph_masters(INTER, "o", [{}])  # outer contour and counter, apart
    rule = glyph_rule([o])
    assert rule.together == () and rule.check(o)
    inner = 1 if np.ptp(o.curves[1][:, 0]) < np.ptp(o.curves[0][:, 0]) else 0
    shifted = moved(o, inner, lambda p: p + [np.ptp(o.curves[1 - inner][:, 0]) / 2, 0.0])
    assert not rule.check(shifted)  # an overlap appeared


def test_collapsed_contours_are_given_but_collapsing_is_illegal():
    masters = glyph_masters(MATERIAL, "home", [{"FILL": 0, "wght": 100}, {"FILL": 0, "wght": 700}, {"FILL": 0.9}])
    rule = glyph_rule(masters)
    assert rule.collapsed == (2,)  # the fill part, zero area at FILL = 0
    stack = np.stack([d.points for d in masters])
    assert rule.check_batch(stack).all() and not glyph_rule(masters, designed=False).check_batch(stack[:2]).any()
    flat = moved(masters[0], 0, lambda p: np.repeat(p[:1], len(p), axis=0))
    assert not rule.check(flat)


def test_both_readings_agree_with_the_bundled_glyph_sets():
    rng = np.random.default_rng(1)
    for name, set_id in [("glyph_y", "robotoflex_y_3masters"), ("glyph_s5", "robotoflex_s_5masters")]:
        ex = sf.examples.load(name)
        masters, _ = load_glyph_family(set_id)
        w = rng.dirichlet(np.ones(len(masters)), 200)
        expected = ex.oracle_batch(ex.blend(w))
        blends = np.einsum("km,mnd->knd", w, np.stack([d.points for d in masters]))
        assert 0 < expected.sum() < len(w)  # both legal and illegal blends are compared
        for designed in (True, False):
            np.testing.assert_array_equal(glyph_rule(masters, designed=designed).check_batch(blends), expected)


def test_scan_ranks_the_glyphs_worth_authoring():
    hits = scan_glyphs(RECURSIVE, [{"wght": 300}, {"wght": 1000}, {"CASL": 1}], progress=False)
    assert hits, "expected some glyph of the subset to have a non-trivial legal region"
    shares = [h.illegal_share for h in hits]
    assert all(0.1 <= s <= 0.9 for s in shares)
    assert [abs(s - 0.5) for s in shares] == sorted(abs(s - 0.5) for s in shares)
    for h in hits:
        rule = glyph_rule(h.masters)
        assert rule.check_batch(np.stack([d.points for d in h.masters])).all()
        assert [rule.check(b) for b in h.blends] == list(h.blends_legal)
        assert h.preview().startswith("<svg") and "illegal" in h.preview()
    drawings, labels, legal = hits[0].preview_drawings()
    assert len(drawings) == len(labels) == len(legal) == 3 + len(hits[0].blends)
    # a glyph whose blends are all legal, or whose masters are illegal, is no hit
    assert [h.glyph for h in hits] == ["percent"]
    assert scan_glyphs(RECURSIVE, [{"wght": 300}, {"wght": 1000}], glyphs=["l", "i"], progress=False) == []


def test_scan_arguments_are_checked():
    with pytest.raises(sf.ArgumentError, match="at least 2 masters"):
        scan_glyphs(RECURSIVE, [{}], progress=False)
    with pytest.raises(sf.ArgumentError, match=r"high must be a finite number >= 0.5"):
        scan_glyphs(RECURSIVE, [{}, {"wght": 1000}], low=0.5, high=0.2, progress=False)
    with pytest.raises(KeyError, match=r"glyphs\[0\] 'Q'"):
        scan_glyphs(RECURSIVE, [{}, {"wght": 1000}], glyphs=["Q"], progress=False)


def test_sampling_refuses_illegal_masters_and_trivial_regions():
    from sfwidgets.fonts.scan import sample_legality

    square = np.array([[0, 0], [1, 0], [1, 1], [0, 1.0]])
    bowtie = np.array([[0, 0], [1, 1], [1, 0], [0, 1.0]])
    masters = [sf.Drawing([c], closed=True) for c in (square, square * 2, bowtie)]
    stack = np.stack([d.points for d in masters])
    rule = glyph_rule(masters)
    rng = np.random.default_rng(0)
    assert sample_legality(rule, stack, rng, 12, 24) is None  # the bow-tie master is illegal
    assert sample_legality(rule, stack[:2], rng, 12, 24) is None  # every blend of two squares is legal
    percent = glyph_masters(RECURSIVE, "%", RECURSIVE_LOCS, samples_per_segment=2)
    found = sample_legality(glyph_rule(percent), np.stack([d.points for d in percent]), rng, 12, 24)
    assert found is not None
    blends, legal = found
    assert blends.shape == (36, percent[0].n_points, 2) and 0 < legal.sum() < 36
