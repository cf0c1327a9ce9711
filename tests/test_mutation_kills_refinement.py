"""Tests that kill the surviving mutants of authoring/refinement.py (scripts/mutation.sh
refinement): each names the mutant it kills; each was seen to fail with that mutant planted."""

from __future__ import annotations

import dataclasses
import math

import numpy as np
import pytest

from sfwidgets.authoring.refinement import ID_BITS, RefinedMesh, decode_points, point_codes, refine_boundary


@pytest.mark.parametrize("d", [1, 2, 3, 4, 5])
def test_decode_points_inverts_point_codes(d):
    """Codes are the first d numerators in mixed radix 2**bits + 1; decoding gives every
    numerator back (the last from the sum). Kills decode_points__mutmut_20 (`range(n - 2, -1)`:
    no digit decoded, every point read as the last drawing)."""
    bits, n = ID_BITS[d], d + 1
    rng = np.random.default_rng(d)
    cuts = np.sort(rng.integers(0, (1 << bits) + 1, size=(50, d)), axis=1)
    num = np.diff(cuts, axis=1, prepend=0, append=1 << bits)
    np.testing.assert_array_equal(decode_points(point_codes(num, bits), n, bits), num)


@pytest.mark.parametrize("d, level", [(1, 3), (2, 2), (3, 1)])
def test_leaf_volumes_fill_the_simplex(d, level):
    """A uniform level's 2**(d*level) leaves are equal and fill the simplex (volume 1/d! in
    staircase coordinates). Kills volumes__mutmut_10 (`[::-2]` for the reversal)."""
    vol = RefinedMesh.uniform(d, level).volumes()
    assert len(vol) == 2 ** (d * level)
    np.testing.assert_allclose(vol, 1.0 / math.factorial(d) / 2 ** (d * level), rtol=1e-12)


@pytest.mark.parametrize("max_generation", [0, 1, 3])
def test_refinement_stops_at_max_generation(max_generation):
    """No leaf is bisected more than max_generation times below its base leaf, and the boundary's
    leaves do reach that depth when the budget allows. Kills refine_boundary__mutmut_20 (`<=`: one
    generation past the limit)."""
    mesh = RefinedMesh.uniform(2, 2)
    out = refine_boundary(mesh, lambda idx: mesh.weights[idx, 0] > 0.3, 10**6, max_generation)
    assert out.generation.max() == max_generation


def test_a_round_that_reaches_the_leaf_budget_exactly_is_taken():
    """The budget is a bound the mesh may reach: a round is skipped only when its estimate
    (leaves + 2 per bisected leaf) would pass max_leaves. Kills refine_boundary__mutmut_30 (`>=`:
    a round landing exactly on the budget was skipped)."""
    mesh = RefinedMesh.uniform(2, 2)
    labels = mesh.weights[:, 0] > 0.3
    lab = labels[mesh.leaves]
    mixed = int((lab.any(axis=1) & ~lab.all(axis=1)).sum())
    budget = len(mesh.leaves) + 2 * mixed
    out = refine_boundary(mesh, lambda idx: mesh.weights[idx, 0] > 0.3, budget, 1)
    assert out.generation.max() == 1 and 16 < len(out.leaves) <= budget


def test_edge_midpoints_after_refinement_are_the_midpoints_codes():
    """Each leaf edge's midpoint code is the code of the mean of its ends' numerators, -1 where
    that mean is not an integer point, also for the points later bisections add (the parity
    cache grows with them). Parities differ only at the finest resolution, so the mesh here has
    2 bits (the real ones 10 to 24) and is bisected down to them. Kills _parity__mutmut_10 (the
    cache extended with every point's parity again: points added after the first call got the
    parities of the first ones)."""
    uniform = RefinedMesh.uniform(2, 1)
    num = uniform.numerators >> (uniform.bits - 2)
    mesh = dataclasses.replace(uniform, bits=2, numerators=num, codes=point_codes(num, 2))
    mesh.edge_midpoints()  # fills the parity cache
    for _ in range(3):
        lab = mesh.weights[mesh.leaves][:, :, 0] > 0.3
        mesh.bisect(np.flatnonzero(lab.any(axis=1) & ~lab.all(axis=1) & (mesh.generation < 2)))
        got = mesh.edge_midpoints()
        pairs = [(i, j) for i in range(3) for j in range(i + 1, 3)]
        for leaf, codes in zip(mesh.leaves, got):
            for (i, j), code in zip(pairs, codes):
                s = mesh.numerators[leaf[i]] + mesh.numerators[leaf[j]]
                want = -1 if (s & 1).any() else int(point_codes((s >> 1)[None, :], mesh.bits)[0])
                assert code == want


def test_hanging_near_looks_only_at_the_leaves_holding_those_vertices():
    """`hanging(near=...)` looks only at the leaves with one of the `near` vertices: a leaf with a
    hanging vertex and none of them is not reported, one that holds one is. Kills
    _hanging__mutmut_10 (`rows = None`: every leaf looked at whatever `near` says)."""
    mesh = RefinedMesh.uniform(2, 2)
    mesh.bisect([1])  # its edge x_0 x_2 is shared with leaf 2, whose face now has a hanging vertex
    np.testing.assert_array_equal(mesh.hanging(), [2])
    others = np.setdiff1d(np.arange(len(mesh.codes)), mesh.leaves[2])
    assert len(mesh.hanging(near=others)) == 0
    for v in mesh.leaves[2]:
        np.testing.assert_array_equal(mesh.hanging(near=[v]), [2])


def test_hanging_with_no_suspects_is_an_empty_index_array():
    """No suspect points: nothing hangs, and the answer is still an integer index array (it picks
    leaves: `leaves[hanging(...)]`). Kills _hanging__mutmut_35 (an empty float array, which numpy
    refuses as an index)."""
    mesh = RefinedMesh.uniform(2, 2)
    found = mesh.hanging(suspects=np.zeros(0, dtype=np.int64))
    assert found.shape == (0,) and found.dtype.kind == "i"
    assert mesh.leaves[found].shape == (0, 3)


def test_bisecting_no_leaf_changes_nothing():
    """`bisect([])` bisects nothing and returns an empty integer array of vertices, so `refine([])`
    (a round with nothing to refine) leaves the mesh as it was. Kills bisect__mutmut_15 (an empty
    float array: the closure's `mark[near]` refused it as an index)."""
    mesh = RefinedMesh.uniform(2, 2)
    leaves = mesh.leaves.copy()
    near = mesh.bisect(np.zeros(0, dtype=np.int64))
    assert near.shape == (0,) and near.dtype.kind == "i"
    mesh.refine(np.zeros(0, dtype=np.int64))
    np.testing.assert_array_equal(mesh.leaves, leaves)
