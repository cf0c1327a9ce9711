"""Variable-font glyph families: flattening rule, point compatibility, the packaged data."""

import json
import sys

import numpy as np
import pytest

from sfwidgets.fonts import (
    FONT_DATA,
    flatten_contour,
    glyph_control_points,
    glyph_families,
    glyph_masters,
    load_glyph_family,
)

FONT = FONT_DATA / "RobotoFlex-latin-full.woff2"
SETS = [
    "robotoflex_guillemotright_3masters",
    "robotoflex_guillemotright_6masters",
    "robotoflex_s_5masters",
    "robotoflex_y_3masters",
]


def meta_of(set_id):
    return json.loads((FONT_DATA / f"{set_id}.json").read_text())


# ---------------------------------------------------------------------- flattening rule
def test_flatten_lines_and_implied_midpoint():
    # on (0,0), off (1,0), off (1,1), on (0,1): two quadratics meeting at the implied (1, 0.5),
    # then a line back to the start.
    pts = np.array([[0, 0], [1, 0], [1, 1], [0, 1.0]])
    on = [True, False, False, True]
    got = flatten_contour(pts, on, samples_per_segment=2)
    expected = [[0, 0], [0.75, 0.125], [1, 0.5], [0.75, 0.875], [0, 1]]
    np.testing.assert_allclose(got, expected)


def test_flatten_starts_at_first_on_curve_point():
    pts = np.array([[1, 0], [1, 1], [0, 1], [0, 0.0]])
    got = flatten_contour(pts, [False, True, True, True], samples_per_segment=4)
    # walked from (1, 1): two lines (their start points), then the quadratic (0,0) -> (1,0) -> (1,1)
    assert len(got) == 2 + 4
    np.testing.assert_allclose(got[:3], [[1, 1], [0, 1], [0, 0]])
    np.testing.assert_allclose(got[3], [0.4375, 0.0625])  # t = 1/4 on the quadratic


def test_flatten_all_off_curve_contour_is_closed_smoothly():
    square = np.array([[1, 0], [1, 1], [0, 1], [0, 0.0]])
    got = flatten_contour(square, [False] * 4, samples_per_segment=8)
    assert got.shape == (32, 2)
    centre = got.mean(axis=0)
    np.testing.assert_allclose(centre, [0.5, 0.5], atol=1e-12)
    assert np.ptp(np.linalg.norm(got - centre, axis=1)) < 0.2  # a rounded square, close to a circle


def test_flatten_rejects_bad_input():
    with pytest.raises(ValueError, match="on-curve flags"):
        flatten_contour(np.zeros((3, 2)), [True, True])
    with pytest.raises(ValueError, match="samples_per_segment"):
        flatten_contour(np.zeros((3, 2)), [True] * 3, samples_per_segment=0)


# ---------------------------------------------------------------------- the font against the packaged data
@pytest.mark.parametrize("set_id", SETS)
def test_glyph_masters_reproduce_packaged_contours(set_id):
    meta = meta_of(set_id)
    n = meta["flattening"]["samples_per_quadratic_segment"]
    for glyph in (meta["glyph"], meta["glyph_name"]):
        drawings = glyph_masters(FONT, glyph, meta["locations"], samples_per_segment=n)
        assert len(drawings) == meta["num_masters"]
        worst = 0.0
        for d, contours in zip(drawings, meta["contours"]):
            assert d.counts == meta["points_per_contour"] and all(d.closed)
            for curve, stored in zip(d.curves, contours):
                stored = np.asarray(stored)
                worst = max(worst, float(np.abs(curve - stored).max()))
                # The JSON keeps 4 decimals: rounding ours the same way gives the stored numbers.
                np.testing.assert_array_equal(np.round(curve, 4), stored)
        assert worst <= 5e-5 + 1e-9


@pytest.mark.parametrize("set_id", SETS)
def test_control_points_match_packaged_truetype_points(set_id):
    meta = meta_of(set_id)
    for loc, stored in zip(meta["locations"], meta["control_points"]):
        contours = glyph_control_points(FONT, meta["glyph"], loc)
        assert len(contours) == len(stored)
        for (pts, on), ref in zip(contours, stored):
            ref = np.asarray(ref)
            np.testing.assert_array_equal(pts, ref[:, :2])
            np.testing.assert_array_equal(on, ref[:, 2] == 1)


def test_more_samples_stay_point_compatible_and_refine():
    meta = meta_of("robotoflex_y_3masters")
    coarse = glyph_masters(FONT, "y", meta["locations"], samples_per_segment=8)
    fine = glyph_masters(FONT, "y", meta["locations"], samples_per_segment=16)
    assert len({tuple(d.counts) for d in fine}) == 1
    param = meta["flattening"]["polyline_param"][0]
    n_quads = len({seg for seg, t in param if t > 0})
    n_lines = len({seg for seg, _ in param}) - n_quads
    assert fine[0].counts == [n_lines + 16 * n_quads]
    # every coarse sample (t = k/8) is also a fine sample (t = 2k/16)
    for c, f in zip(coarse, fine):
        d = np.linalg.norm(c.points[:, None] - f.points[None], axis=2).min(axis=1)
        assert d.max() < 1e-9


def test_unset_axes_take_defaults_and_bad_locations_are_named():
    default = glyph_masters(FONT, "y", [{}])[0]
    explicit = glyph_masters(FONT, "y", [{"wght": 400.0}])[0]
    np.testing.assert_array_equal(default.points, explicit.points)
    with pytest.raises(ValueError, match="axis 'WGHT'"):
        glyph_masters(FONT, "y", [{"WGHT": 400}])
    with pytest.raises(
        ValueError, match=r"locations\[0\]\[.wght.\] must be a finite number >= 100 and <= 1000, got 5000"
    ):
        glyph_masters(FONT, "y", [{"wght": 5000}])
    with pytest.raises(KeyError, match="no_such_glyph"):
        glyph_masters(FONT, "no_such_glyph", [{}])


def test_missing_fonttools_names_the_extra(monkeypatch):
    monkeypatch.setitem(sys.modules, "fontTools.ttLib", None)
    with pytest.raises(ImportError, match=r"pip install sfwidgets\[fonts\]"):
        glyph_masters(FONT, "y", [{}])


# ---------------------------------------------------------------------- packaged families
def test_packaged_files():
    assert glyph_families() == SETS
    for name in ["OFL.txt", "README.md", FONT.name] + [
        f"{s}{x}" for s in SETS for x in (".json", "_labels.csv", "_labels_detail.csv")
    ]:
        assert (FONT_DATA / name).is_file(), name


@pytest.mark.parametrize("set_id", SETS)
def test_load_glyph_family(set_id):
    drawings, meta = load_glyph_family(set_id)
    assert meta["set_id"] == set_id and len(drawings) == meta["num_masters"]
    for d, contours in zip(drawings, meta["contours"]):
        assert d.counts == meta["points_per_contour"] and all(d.closed)
        for curve, stored in zip(d.curves, contours):
            np.testing.assert_array_equal(curve, np.asarray(stored))  # y up, font units, as stored


def test_unknown_family_lists_the_available_ones():
    with pytest.raises(KeyError, match="robotoflex_y_3masters"):
        load_glyph_family("robotoflex_q_3masters")
