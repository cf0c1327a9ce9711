"""Contact features (`authoring/contacts.py`) against shapely on random blends, and as a surrogate basis."""

import numpy as np
import pytest
from shapely.geometry import LinearRing, LineString, Point, Polygon

from sfwidgets.authoring import contacts
from sfwidgets.authoring.contacts import ContactEmbedding, ContactFeatures, signed_segment_distance
from sfwidgets.authoring.surrogate import Surrogate, embed


def random_family(rng, n=4, counts=(9, 7, 6), closed=(True, False, True)):
    """n drawings of wobbly curves near each other, so that blends often cross."""
    drawings = []
    for _ in range(n):
        curves = []
        for c, (m, ring) in enumerate(zip(counts, closed)):
            t = np.linspace(0.0, 2 * np.pi, m, endpoint=not ring)
            r = 1.0 + 0.6 * rng.random(m)
            centre = np.array([1.2 * c, 0.0]) + 0.8 * rng.normal(size=2)
            pts = centre + np.c_[r * np.cos(t), r * np.sin(t)] if ring else centre + np.c_[t / 2.0, r * np.sin(2 * t)]
            curves.append(pts)
        drawings.append(np.concatenate(curves))
    return np.stack(drawings), list(counts), list(closed)


def shapely_curves(points, counts, closed):
    out, start = [], 0
    for m, ring in zip(counts, closed):
        c = points[start : start + m]
        out.append((c, LinearRing(c) if ring else LineString(c)))
        start += m
    return out


def test_segment_distance_signs():
    a0, a1 = np.array([0.0, 0.0]), np.array([2.0, 0.0])
    assert signed_segment_distance(a0, a1, np.array([1.0, 0.5]), np.array([1.0, 2.0])) == pytest.approx(0.5)
    assert signed_segment_distance(a0, a1, np.array([1.0, 0.0]), np.array([1.0, 2.0])) == 0.0  # touching
    crossing = signed_segment_distance(a0, a1, np.array([1.0, -0.25]), np.array([1.0, 2.0]))
    assert crossing == pytest.approx(-0.25)  # the nearest end is 0.25 past the other segment
    # apart and not facing: the distance between the nearest ends
    assert signed_segment_distance(a0, a1, np.array([3.0, 1.0]), np.array([4.0, 1.0])) == pytest.approx(np.sqrt(2))
    # the lines cross but the segments do not (each end pair on one side of the other's line): apart
    b0, b1 = np.array([3.0, -1.0]), np.array([3.5, 1.0])
    assert signed_segment_distance(a0, a1, b0, b1) == pytest.approx(LineString([b0, b1]).distance(Point(a1)))
    assert signed_segment_distance(a0, a1, np.array([1.0, -3.0]), np.array([1.5, -1.0])) > 0.0
    # far from the origin, so a sum of ends where a difference belongs would show
    shift = np.array([100.0, 50.0])
    assert signed_segment_distance(a0 + shift, a1 + shift, [101.0, 49.75], [101.0, 52.0]) == pytest.approx(-0.25)


def self_distance(c, ring):
    """Least shapely distance between segments of one polyline at least NEAR_FRACTION of it apart."""
    m = len(c) if ring else len(c) - 1
    segs = [LineString([c[a], c[(a + 1) % len(c)]]) for a in range(m)]
    near = max(2, int(np.ceil(contacts.NEAR_FRACTION * m)))
    gaps = [(a, b) for a in range(m) for b in range(a + 1, m)]
    return min(
        (segs[a].distance(segs[b]) for a, b in gaps if min(b - a, m - (b - a) if ring else b - a) >= near),
        default=np.inf,
    )


def compare_with_shapely(cf, counts, closed, w):
    """Check every feature's sign and distance against shapely at weights w; (meets, apart) counts."""
    clear = cf.clearances(w)
    names = {pair: f for f, pair in enumerate(cf.names)}
    meets = apart = 0
    for k, blend in enumerate(cf.polylines(w)):
        curves = shapely_curves(blend, counts, closed)
        for i in range(len(counts)):
            for j in range(i, len(counts)):
                value = clear[k, names[(i, j)]] if (i, j) in names else cf.clip
                if i == j:
                    assert (value <= 0.0) == (not curves[i][1].is_simple), (k, i)
                    if value > 0.0:  # the least distance of segments not near along the curve
                        assert value == pytest.approx(min(self_distance(curves[i][0], closed[i]), cf.clip), abs=1e-9)
                    continue
                (ci, gi), (cj, gj) = curves[i], curves[j]
                hit = gi.intersects(gj)
                hit |= closed[j] and Polygon(cj).intersects(Point(ci[0]))
                hit |= closed[i] and Polygon(ci).intersects(Point(cj[0]))
                assert (value <= 0.0) == hit, (k, i, j)
                if not hit:
                    assert value == pytest.approx(min(gi.distance(gj), cf.clip), abs=1e-9)
                    apart += 1
                else:
                    meets += 1
    return clear, meets, apart


def test_features_agree_with_shapely_on_random_blends():
    rng = np.random.default_rng(3)
    points, counts, closed = random_family(rng)
    cf = ContactFeatures(points, counts, closed)
    assert len(cf.kept) == sum(counts)  # small curves are not subsampled
    w = rng.dirichlet(np.ones(len(points)), 300)
    clear, meets, apart = compare_with_shapely(cf, counts, closed, w)
    assert meets > 100 and apart > 100  # both cases were tested
    # one long wobbly ring: its own segments near along it count only when they cross
    t = np.linspace(0.0, 2 * np.pi, 40, endpoint=False)
    ring = np.stack([np.c_[np.cos(t), np.sin(t) * (beta + np.cos(t))] for beta in (0.6, 1.5, 1.1, 2.0)])
    ring_counts, ring_closed = [40], [True]  # a bean, or a figure eight when the waist's beta < 1
    ring_cf = ContactFeatures(ring, ring_counts, ring_closed)
    ring_clear = compare_with_shapely(ring_cf, ring_counts, ring_closed, w)[0]
    assert 20 < (ring_clear <= 0).sum() < 280 and ((0 < ring_clear) & (ring_clear < ring_cf.clip)).sum() > 20
    # the squashed features, through the cache or not
    again = cf(w)
    assert np.allclose(again, np.tanh(clear / cf.scale)) and np.array_equal(cf(w[::-1]), again[::-1])


def square(centre, half, m=8):
    t = np.linspace(0.0, 2 * np.pi, m, endpoint=False) + np.pi / m
    return np.asarray(centre) + half * np.sqrt(2) * np.c_[np.cos(t), np.sin(t)]


def test_containment_and_pairs_that_never_touch():
    """A small ring inside, across and outside a big one (inside counts as meeting, as the
    oracles' region rule has it), and a stroke that never comes within the clip distance but
    within half of it: measured all the same."""
    big = square((0.0, 0.0), 5.0)
    probe = ContactFeatures(np.stack([np.r_[big, square((0, 0), 1.0), [[-7, -1], [-7, 1]]]] * 2), [8, 8, 2], [1, 1, 0])
    gaps = (0.6 * probe.clip, 0.9 * probe.clip)
    left = -5.0 * np.cos(np.pi / 8) * np.sqrt(2)  # the big ring's leftmost x
    examples = [
        np.r_[big, square(centre, 1.0), [[left - gap, -1.0], [left - gap, 1.0]]]
        for centre, gap in (((0.0, 0.0), gaps[0]), ((8.0, 0.0), gaps[1]), ((6.0, 1.0), gaps[0]))
    ]
    counts, closed = [8, 8, 2], [True, True, False]
    cf = ContactFeatures(np.stack(examples), counts, closed)
    assert abs(cf.clip - probe.clip) < 0.1 * probe.clip  # the same drawing size, near enough
    w = np.random.default_rng(2).dirichlet(np.ones(3), 200)
    clear, meets, apart = compare_with_shapely(cf, counts, closed, w)
    f_in, f_far = cf.names.index((0, 1)), cf.names.index((0, 2))
    inside = np.array(
        [
            Polygon(b[:8]).contains(Point(b[8])) and LinearRing(b[:8]).distance(LinearRing(b[8:16])) > 0
            for b in cf.polylines(w)
        ]
    )
    assert inside.sum() > 20 and (clear[inside, f_in] < 0.0).all()  # contained: the clearance negated
    assert (clear[:, f_far] < cf.clip).all()  # the far stroke: always measured


def test_subsampled_curves_are_blends_of_subsampled_examples(monkeypatch):
    monkeypatch.setattr(contacts, "SEGMENT_BUDGET", 9)  # 4 segments a curve (9 // 2)
    monkeypatch.setattr(contacts, "MIN_SEGMENTS", 4)
    rng = np.random.default_rng(0)
    points, counts, closed = random_family(rng, counts=(20, 14), closed=(True, False))
    cf = ContactFeatures(points, counts, closed)
    assert cf.kept[0] == 0 and cf.kept[-1] == sum(counts) - 1  # the open curve's ends are kept
    ring, stroke = cf.kept[cf.kept < 20], cf.kept[cf.kept >= 20]
    assert list(ring) == [0, 5, 10, 15] and list(stroke - 20) == [0, 4, 8, 12, 13]  # at most 4 segments each
    w = rng.dirichlet(np.ones(len(points)), 5)
    assert np.allclose(cf.polylines(w), np.einsum("kn,nmc->kmc", w, points)[:, cf.kept])


def test_embedding_is_simplex_coordinates_beside_scaled_features():
    rng = np.random.default_rng(1)
    points, counts, closed = random_family(rng)
    cf = ContactFeatures(points, counts, closed)
    basis = ContactEmbedding(cf, 4.0)
    w = rng.dirichlet(np.ones(len(points)), 7)
    x = embed(w, basis)
    assert np.allclose(x[:, : len(points) - 1], embed(w))
    assert np.allclose(x[:, len(points) - 1 :], 4.0 / np.sqrt(cf.n_features) * cf(w))
    labels = rng.random(len(w)) > 0.5
    sur = Surrogate(w, labels, 0.3, 0.01, basis)
    assert np.allclose(sur.x, x)
    with pytest.raises(ValueError, match="amplitude must be > 0, got 0"):
        ContactEmbedding(cf, 0.0)
    with pytest.raises(ValueError, match=r"points must be \(n, 22, 2\)"):
        ContactFeatures(points[:, :5], counts, closed)
    with pytest.raises(ValueError, match=r"weights must be \(k, 4\)"):
        cf(np.ones((2, 3)) / 3)


def test_an_open_curve_contains_nothing():
    """A ring inside the hollow of an open U is apart from it (only closed curves bound a region)."""
    u = np.array([[0.0, 2.0], [0.0, 0.0], [2.0, 0.0], [2.0, 2.0]])
    examples = np.stack([np.r_[u, square((1.0 + dx, 1.0), 0.6)] for dx in (-0.15, 0.0, 0.15)])
    counts, closed = [4, 8], [False, True]
    cf = ContactFeatures(examples, counts, closed)
    w = np.random.default_rng(4).dirichlet(np.ones(3), 20)
    clear, meets, apart = compare_with_shapely(cf, counts, closed, w)
    assert apart == 20 and (clear[:, cf.names.index((0, 1))] > 0.0).all()


def test_a_star_shaped_ring_and_no_features():
    """Containment in a concave ring (rays cross its outline 1, 3 or 5 times); curves that no blend
    brings near give no features, and the embedding is the simplex's coordinates alone."""
    t = np.linspace(0.0, 2 * np.pi, 12, endpoint=False)
    star = np.c_[np.cos(t), np.sin(t)] * np.where(np.arange(12) % 2, 3.0, 6.0)[:, None]
    # a small ring in the arm at 120 degrees, whose ray to +x leaves it and crosses the arm at 60 degrees
    centres = ((-2.25, 3.9), (-2.1, 3.7), (-2.4, 4.1), (0.0, 0.0))
    examples = np.stack([np.r_[star, square(centre, 0.3)] for centre in centres])
    counts, closed = [12, 8], [True, True]
    cf = ContactFeatures(examples, counts, closed)
    w = np.random.default_rng(5).dirichlet(np.ones(4), 200)
    clear, meets, apart = compare_with_shapely(cf, counts, closed, w)
    assert meets > 50
    with pytest.raises(ValueError, match="^the example drawings have no extent: no scale for contact features$"):
        ContactFeatures(np.zeros((3, 4, 2)), [2, 2], [False, False])
    # two single-segment strokes (no pairs with themselves) far apart in every example
    far = np.stack([[[0.0, 0.0], [1.0, k], [50.0 + 5 * k, 0.0], [51.0 + 5 * k, 1.0]] for k in range(3)])
    none = ContactFeatures(far, [2, 2], [False, False])
    assert none.n_features == 0 and none(np.eye(3)).shape == (3, 0)
    assert np.allclose(embed(np.eye(3), ContactEmbedding(none, 2.0)), embed(np.eye(3)))
