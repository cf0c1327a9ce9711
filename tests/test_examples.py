"""Bundled example sets: files, registration, oracles (scalar and batch), non-triviality, font labels."""

import csv
import importlib.util
import math
import warnings
from pathlib import Path

import numpy as np
import pytest
import shapely
from shapely.geometry import LinearRing, LineString

import sfwidgets as sf
from sfwidgets import Drawing
from sfwidgets.examples import CurveRule, load, names
from sfwidgets.fonts import FONT_DATA, load_glyph_family
from sfwidgets.geometry.drawing import stack_points
from sfwidgets.geometry.simplex import uniform_simplex_weights

ROOT = Path(__file__).resolve().parents[1]
NAMES = [
    "hands",
    "islands",
    "palm",
    "flowers",
    "figure",
    "glyph_y",
    "glyph_guillemotright",
    "figure5",
    "figure6",
    "glyph_s5",
    "glyph_guillemotright6",
]
DRAWN = ["hands", "islands", "palm", "flowers", "figure", "figure5", "figure6"]
COUNTS = {
    "hands": 3,
    "islands": 3,
    "palm": 4,
    "flowers": 4,
    "figure": 4,
    "glyph_y": 3,
    "glyph_guillemotright": 3,
    "figure5": 5,
    "figure6": 6,
    "glyph_s5": 5,
    "glyph_guillemotright6": 6,
}
# Blends checked by hand (pictures) and numerically (a neighbourhood of them is illegal too).
TANGLED = {
    "hands": [0.5, 0.5, 0.0],  # the hands pass through each other
    "islands": [1 / 3, 1 / 3, 1 / 3],  # island A's coastline folds over itself
    "palm": [0.55, 0.45, 0.0, 0.0],  # opposite curls: frond 5 scribbles over itself
    "flowers": [0.0, 0.0, 0.5, 0.5],  # petals pulled onto the centre
    "figure": [0.2, 0.0, 0.8, 0.0],  # the right arm sweeps through the head
    "glyph_y": [0.0, 0.35, 0.65],  # the y's outline crosses itself
    "glyph_guillemotright": [0.5, 0.0, 0.5],  # the two chevrons touch
    "figure5": [0.5, 0.0, 0.0, 0.0, 0.5],  # the right arm swings through the head
    "figure6": [0.0, 0.0, 0.5, 0.0, 0.0, 0.5],  # the left arm sweeps through the head
    "glyph_s5": [0.0, 0.0, 0.0, 0.3, 0.7],  # the s's outline crosses itself
    "glyph_guillemotright6": [0.0, 0.5, 0.0, 0.0, 0.0, 0.5],  # the two chevrons touch
}
GLYPH_FILES = {
    "glyph_y": "robotoflex_y_3masters",
    "glyph_guillemotright": "robotoflex_guillemotright_3masters",
    "glyph_s5": "robotoflex_s_5masters",
    "glyph_guillemotright6": "robotoflex_guillemotright_6masters",
}
# the sets with more drawings than one complex of the paper's method handles easily (issue #15)
MANY = [name for name in NAMES if COUNTS[name] >= 5]


@pytest.fixture(scope="module")
def sets():
    return {name: load(name) for name in NAMES}


def samples(ex, k, seed):
    return uniform_simplex_weights(k, len(ex.drawings), np.random.default_rng(seed))


# ---------------------------------------------------------------------- catalogue
def test_names_and_lazy_attribute():
    assert names() == NAMES
    assert sf.examples.names() == NAMES


def test_unknown_name_lists_the_sets():
    with pytest.raises(KeyError) as info:
        load("hand")
    for name in NAMES:
        assert name in str(info.value)


@pytest.mark.parametrize("name", NAMES)
def test_set_shape_and_metadata(sets, name):
    ex = sets[name]
    assert ex.name == name and ex.rendering == "linear"
    assert len(ex.drawings) == COUNTS[name]
    assert ex.description.endswith(".") and ex.description.count(". ") == 0 and "legal" in ex.description
    d0 = ex.drawings[0]
    for d in ex.drawings:
        assert d.counts == d0.counts and d.closed == d0.closed
    assert stack_points(ex.drawings).shape == (COUNTS[name], d0.n_points, 2)
    assert len(ex.curve_names) == len(d0.curves)
    for d in ex.drawings:
        for style, closed in zip(d.style, d.closed):
            if closed:
                assert style["fill"] not in (None, "none")
            assert style["stroke"] not in (None, "none") or closed


@pytest.mark.parametrize("name", DRAWN)
def test_drawn_sets_are_real_drawings(sets, name):
    d = sets[name].drawings[0]
    assert len(d.curves) >= 2
    assert min(d.counts) >= 12 and d.n_points >= 140
    closed_fills = {s["fill"] for s, c in zip(d.style, d.closed) if c}
    assert closed_fills and "none" not in closed_fills


@pytest.mark.parametrize("name", DRAWN)
def test_bundled_svg_files_are_what_the_generator_draws(name):
    generator = ROOT / "tools" / "make_examples.py"
    if not generator.is_file():
        pytest.skip("tools/make_examples.py is not shipped with this copy")
    spec = importlib.util.spec_from_file_location("make_examples", generator)
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    fresh = module.SETS[name]()
    files = sorted((ROOT / "sfwidgets" / "examples" / "data").glob(f"{name}_*.svg"))
    assert [p.name for p in files] == [f"{name}_{i + 1}.svg" for i in range(len(fresh))]
    for path, d in zip(files, fresh):
        read = Drawing.from_svg(path)
        assert read.counts == d.counts and read.closed == d.closed
        # exact here; the slack allows a last-bit difference elsewhere to flip a 2-decimal rounding
        assert max(np.abs(a - b).max() for a, b in zip(read.curves, d.curves)) <= 0.0101
        assert read.style == d.style


@pytest.mark.parametrize("set_id", ["robotoflex_s_5masters", "robotoflex_guillemotright_6masters"])
def test_packaged_many_master_families_are_what_the_generator_writes(set_id):
    generator = ROOT / "tools" / "make_glyph_families.py"
    if not generator.is_file():
        pytest.skip("tools/make_glyph_families.py is not shipped with this copy")
    pytest.importorskip("fontTools")
    spec = importlib.util.spec_from_file_location("make_glyph_families", generator)
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    for file_name, text in module.build(set_id).items():
        assert (FONT_DATA / file_name).read_text(encoding="utf-8") == text, file_name


# ---------------------------------------------------------------------- oracles on the sets
@pytest.mark.parametrize("name", NAMES)
def test_originals_are_legal(sets, name):
    ex = sets[name]
    assert all(ex.oracle(d) for d in ex.drawings)
    assert ex.oracle_batch(ex.points).all()


@pytest.mark.parametrize("name", NAMES)
def test_known_tangled_blend_is_illegal(sets, name):
    ex = sets[name]
    w = np.array(TANGLED[name])
    blend = ex.drawings[0].with_points(ex.blend(w)[0])
    assert not ex.oracle(blend)
    assert not ex.oracle_batch(ex.blend(w))[0]


def test_tangled_blends_fail_for_the_stated_reason(sets):
    def simple(ex, w):
        d = ex.drawings[0].with_points(ex.blend(w)[0])
        return [(LinearRing(c) if cl else LineString(c)).is_simple for c, cl in zip(d.curves, d.closed)]

    assert simple(sets["palm"], TANGLED["palm"]) == [True] * 5 + [False] + [True] * 3
    assert simple(sets["islands"], TANGLED["islands"])[0] is False
    hands = sets["hands"].drawings[0].with_points(sets["hands"].blend(TANGLED["hands"])[0])
    assert LinearRing(hands.curves[0]).intersects(LinearRing(hands.curves[1]))


@pytest.mark.parametrize("name", NAMES)
def test_non_trivial_under_linear_blending(sets, name):
    ex = sets[name]
    legal = ex.oracle_batch(ex.blend(samples(ex, 4000, seed=0)))
    assert legal.shape == (4000,) and legal.dtype == bool
    assert 0.10 <= 1.0 - legal.mean() <= 0.90


@pytest.mark.parametrize("name", MANY)
def test_many_drawing_sets_illegal_share_on_more_samples(sets, name):
    # 20,000 fresh samples: the share's standard error is under 0.004, so 10-90 % is not luck
    ex = sets[name]
    legal = ex.oracle_batch(ex.blend(samples(ex, 20_000, seed=7)))
    assert 0.12 <= 1.0 - legal.mean() <= 0.88


@pytest.mark.parametrize("name", NAMES)
def test_masters_are_distinct_and_span_the_simplex(sets, name):
    ex = sets[name]
    flat = ex.points.reshape(len(ex.drawings), -1)
    gaps = [np.abs(flat[i] - flat[j]).max() for i in range(len(flat)) for j in range(i + 1, len(flat))]
    assert min(gaps) > 1.0  # no two masters the same (units: SVG pixels or font units)
    # none is a blend of the others: the differences to master 0 are linearly independent
    sv = np.linalg.svd(flat[1:] - flat[0], compute_uv=False)
    assert sv.min() > 1e-3 * sv.max()


@pytest.mark.parametrize("name", NAMES)
def test_family_of_a_set_raises_no_degenerate_warning(sets, name):
    ex = sets[name]
    with warnings.catch_warnings():
        warnings.simplefilter("error", sf.DegenerateSimplexWarning)
        fam = sf.Family(ex.drawings, rendering=ex.rendering)
    assert fam.n_d == COUNTS[name]


def test_the_degenerate_warning_would_be_caught():
    # the check above can fail: a master that is a blend of two others warns
    ex = load("figure5")
    blend = ex.drawings[0].with_points(ex.blend([0.5, 0.5, 0.0, 0.0, 0.0])[0])
    with pytest.warns(sf.DegenerateSimplexWarning):
        sf.Family(ex.drawings[:4] + [blend], rendering=ex.rendering)


@pytest.mark.parametrize("name", NAMES)
def test_batch_oracle_equals_scalar_oracle(sets, name):
    ex = sets[name]
    points = ex.blend(samples(ex, 300, seed=1))
    batch = ex.oracle_batch(points)
    scalar = np.array([ex.oracle(ex.drawings[0].with_points(p)) for p in points])
    assert 0 < batch.sum() < len(batch)  # both answers occur, so the comparison means something
    np.testing.assert_array_equal(batch, scalar)


def test_oracle_rejects_other_topologies(sets):
    ex = sets["hands"]
    with pytest.raises(ValueError, match="point counts"):
        ex.oracle(sets["islands"].drawings[0])
    with pytest.raises(ValueError, match=r"\(k, 150, 2\)"):
        ex.oracle_batch(np.zeros((4, 149, 2)))
    with pytest.raises(ValueError, match="weights"):
        ex.blend([0.5, 0.5])


# ---------------------------------------------------------------------- glyph sets and their labels
@pytest.mark.parametrize("name", list(GLYPH_FILES))
def test_glyph_set_is_the_packaged_family_flipped(sets, name):
    masters, meta = load_glyph_family(GLYPH_FILES[name])
    ex = sets[name]
    for m, d in zip(masters, ex.drawings):
        np.testing.assert_array_equal(d.points, m.points * np.array([1.0, -1.0]))
    assert ex.rule.apart == tuple(tuple(p) for p in meta["labels"]["contour_pairs_checked"])


@pytest.mark.parametrize("name", list(GLYPH_FILES))
def test_glyph_oracle_agrees_with_every_labelled_grid_point(sets, name):
    ex = sets[name]
    meta = load_glyph_family(GLYPH_FILES[name])[1]["labels"]
    with open(FONT_DATA / f"{GLYPH_FILES[name]}_labels.csv", newline="") as fh:
        rows = list(csv.DictReader(fh))
    n, res = COUNTS[name], meta["grid_resolution"]
    assert len(rows) == meta["num_grid_points"] == math.comb(res + n - 1, n - 1)
    w = np.array([[float(r[f"w{k}"]) for k in range(n)] for r in rows])
    assert len({tuple(np.round(row * res).astype(int)) for row in w}) == len(rows)  # the whole grid, once each
    labels = np.array([r["legal"] == "1" for r in rows])
    assert 0 < labels.sum() < len(labels)
    batch = ex.oracle_batch(ex.blend(w))
    scalar = np.array([ex.oracle(ex.drawings[0].with_points(p)) for p in ex.blend(w)])
    assert int((batch == labels).sum()) == len(rows)
    assert int((scalar == labels).sum()) == len(rows)


# ---------------------------------------------------------------------- CurveRule on small cases
def square(x, y, s=1.0):
    return np.array([[x, y], [x + s, y], [x + s, y + s], [x, y + s]])


def two(a, b, closed=(True, True)):
    return Drawing([a, b], closed=list(closed))


def rule_for(d, **kw):
    return CurveRule(tuple(d.counts), tuple(d.closed), **kw)


@pytest.mark.parametrize(
    "b, region, boundary",
    [
        (square(3, 0), True, True),  # apart
        (square(0.5, 0.5), False, False),  # outlines cross
        (square(1, 1), False, False),  # touch at a corner
        (square(1, 0), False, False),  # share an edge
        (square(0.25, 0.25, 0.5), False, True),  # nested: regions overlap, outlines do not
    ],
)
def test_rule_apart_modes(b, region, boundary):
    d = two(square(0, 0), b)
    for mode, expected in (("region", region), ("boundary", boundary)):
        r = rule_for(d, apart=((0, 1),), mode=mode)
        assert r.check(d) is expected
        assert r.check_batch(d.points[None])[0] == expected


def test_rule_simple_closed_and_open():
    bowtie = np.array([[0, 0], [1, 1], [1, 0], [0, 1.0]])
    zigzag = np.array([[0, 0], [2, 0], [1, 1], [1, -1.0]])
    d = two(bowtie, zigzag, closed=(True, False))
    for i in (0, 1):
        r = rule_for(d, simple=(i,))
        assert not r.check(d) and not r.check_batch(d.points[None])[0]
    ok = two(square(0, 0), np.array([[0, 3], [1, 3], [2, 4.0]]), closed=(True, False))
    assert rule_for(ok, simple=(0, 1)).check(ok)


def test_rule_line_inside_region_meets_it():
    d = two(square(0, 0, 4), np.array([[1, 1], [2, 2], [3, 1.0]]), closed=(True, False))
    assert not rule_for(d, apart=((0, 1),)).check(d)
    assert rule_for(d, apart=((0, 1),), mode="boundary").check(d)


def test_rule_min_area_and_mirroring():
    flat = np.array([[0, 0], [1, 0], [2, 0.0]])
    d = Drawing([flat, square(5, 5)], closed=True)
    r = rule_for(d, min_abs_area=1e-6)
    assert not r.check(d) and not r.check_batch(d.points[None])[0]
    crossing = two(square(0, 0), square(0.5, 0.5))
    mirrored = crossing.with_points(crossing.points * np.array([1.0, -1.0]))
    r = rule_for(mirrored, apart=((0, 1),), y_sign=-1.0)
    assert not r.check(mirrored) and not r.check_batch(mirrored.points[None])[0]


def test_rule_batch_mixes_samples_correctly():
    apart = two(square(0, 0), square(3, 0)).points
    crossing = two(square(0, 0), square(0.5, 0.5)).points
    touching = two(square(0, 0), square(1, 0)).points
    d = two(square(0, 0), square(3, 0))
    r = rule_for(d, apart=((0, 1),))
    np.testing.assert_array_equal(
        r.check_batch(np.stack([apart, crossing, apart, touching])), [True, False, True, False]
    )
    assert r.check_batch(np.zeros((0, 8, 2))).shape == (0,)


def test_rule_validates_its_arguments():
    with pytest.raises(ValueError, match="curve 5"):
        CurveRule((4, 4), (True, True), apart=((0, 5),))
    with pytest.raises(ValueError, match="mode"):
        CurveRule((4, 4), (True, True), mode="edges")
    with pytest.raises(ValueError, match="twice"):
        CurveRule((4, 4), (True, True), apart=((1, 1),))


def test_batch_builds_one_geometry_per_sample():
    # The vectorised path must not mix points of different samples into one ring.
    d = two(square(0, 0), square(3, 0))
    r = rule_for(d, simple=(0, 1))
    pts = np.stack([d.points + k for k in range(5)])
    rings = r._geoms(pts, 1)
    assert len(rings) == 5
    np.testing.assert_allclose(shapely.get_coordinates(rings[2])[:4], square(3, 0) + 2)
